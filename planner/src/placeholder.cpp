// Placeholder until the module lands.
namespace holoplan { void planner_placeholder() {} }
