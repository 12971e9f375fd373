// Fixture for the module_graph_catches_forbidden_includes test: timing may not include the planner.
#include "holoplan/planner/plan.hpp"
