// The planner names plan() accepts.
#include "holoplan/planner/planner_registry.hpp"

#include <algorithm>

namespace holoplan::planner {

const std::vector<std::string>& ompl_planner_names() {
  static const std::vector<std::string> names = {"RRTConnect", "RRT*",     "InformedRRT*", "BIT*", "ABIT*",
                                                 "AIT*",       "PRM*",     "LazyPRM*",     "FMT*", "KPIECE1"};
  return names;
}

const std::vector<std::string>& planner_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all = {kDefaultPlanner, kBaselinePlanner};
    for (const std::string& n : ompl_planner_names()) all.push_back(n);
    return all;
  }();
  return names;
}

bool is_known_planner(const std::string& name) {
  const auto& names = planner_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string canonical_planner_name(const std::string& name) {
  if (name == "FMT") return "FMT*";  // ompl::geometric::FMT
  const std::string star = "star";
  if (name.size() > star.size() && name.compare(name.size() - star.size(), star.size(), star) == 0) {
    const std::string starred = name.substr(0, name.size() - star.size()) + "*";
    if (is_known_planner(starred)) return starred;
  }
  return name;
}

std::string planner_names_joined() {
  std::string out;
  for (const std::string& n : planner_names()) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace holoplan::planner
