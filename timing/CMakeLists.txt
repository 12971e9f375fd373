# holoplan::timing - time-optimal trajectories along a path under the vehicle's limits.
# Public headers: timing.hpp (the call) and limit_check.hpp (the final check, which `holoplan execute`
# also uses); the grid, constraints, solvers and profile are src/ headers. One source per line; Ipopt
# stays PRIVATE (only src/ipopt_solver.cpp uses it).
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

holoplan_add_module(timing SOURCES
  src/path_spline.cpp
  src/constraint.cpp
  src/grid.cpp
  src/reachability.cpp
  src/profile.cpp
  src/trapezoid.cpp
  src/s_curve.cpp
  src/ipopt_solver.cpp
  src/time_path.cpp
)
target_link_libraries(holoplan_timing PUBLIC holoplan::kinematics Eigen3::Eigen)
target_link_libraries(holoplan_timing PRIVATE PkgConfig::IPOPT)
