// Fixture for the module_graph_catches_forbidden_includes test: no OMPL type in an installed header.
#pragma once
#include <ompl/base/State.h>
