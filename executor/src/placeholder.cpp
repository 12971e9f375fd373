// Placeholder until the module lands.
namespace holoplan { void executor_placeholder() {} }
