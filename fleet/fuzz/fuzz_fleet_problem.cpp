// libFuzzer target: the fleet problem file parser (text only; no file it names is opened).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "holoplan/fleet/problem.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const holoplan::fleet::FleetProblem p = holoplan::fleet::parse_fleet_problem_yaml(text, "fuzz.yaml");
    if (p.vehicles.empty() || !std::isfinite(p.margin) || p.margin < 0.0) __builtin_trap();
    for (const auto& v : p.vehicles) {
      if (v.name.empty() || v.vehicle_file.empty() || v.start_station.empty() == !v.start_pose) __builtin_trap();
      for (const auto& t : v.tasks)
        if (t.station.empty() || !(t.dwell >= 0.0)) __builtin_trap();
    }
  } catch (const holoplan::fleet::ProblemFileError&) {
  }
  return 0;
}
