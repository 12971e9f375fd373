#pragma once
/// \file planner_registry.hpp
/// The planner names plan() accepts.

#include <string>
#include <vector>

namespace holoplan::planner {

/// The default pipeline (any-angle search + heading pass + smoothing, OMPL repair).
constexpr const char* kDefaultPlanner = "holoplan";
/// What a user writes by hand: OMPL SimpleSetup + RRTConnect + FCL validity + simplifySolution.
constexpr const char* kBaselinePlanner = "ompl-baseline";

/// All accepted names: the default pipeline, the baseline, and the OMPL 1.5.2 planners
/// RRTConnect, RRT*, InformedRRT*, BIT*, ABIT*, AIT*, PRM*, LazyPRM*, FMT*, KPIECE1.
const std::vector<std::string>& planner_names();
/// The OMPL planners only (names as above).
const std::vector<std::string>& ompl_planner_names();
bool is_known_planner(const std::string& name);
/// The accepted name for OMPL's class names, which a shell does not glob: RRTstar -> RRT*,
/// InformedRRTstar -> InformedRRT*, PRMstar, LazyPRMstar, BITstar, ABITstar, AITstar, FMT -> FMT*.
/// Other names come back unchanged.
std::string canonical_planner_name(const std::string& name);
/// "a, b, c" of planner_names(), for error messages.
std::string planner_names_joined();

}  // namespace holoplan::planner
