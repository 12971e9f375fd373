# holoplan::planner - SE(2) path planning (planner helper) and time parameterisation (timing helper).
# One source per line; dependencies PRIVATE (they stay inside the .cpp files).
find_package(ompl REQUIRED)
# OMPL_LIBRARIES also lists boost's unversioned .so links, which Debian ships only in the -dev
# packages; libompl.so itself carries its boost dependencies, so link just it.
find_library(HOLOPLAN_OMPL_LIBRARY NAMES ompl HINTS ${OMPL_LIBRARY_DIRS} REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

holoplan_add_module(planner SOURCES
  src/objective.cpp
  src/planner_registry.cpp
  src/any_angle.cpp
  src/path_postprocess.cpp
  src/pinch_passage.cpp
  src/plan.cpp
  src/ompl_planning.cpp
  src/lower_bound.cpp
  src/roadmap.cpp
  src/timing/path_spline.cpp
  src/timing/constraint.cpp
  src/timing/grid.cpp
  src/timing/reachability.cpp
  src/timing/profile.cpp
  src/timing/trapezoid.cpp
  src/timing/ipopt_solver.cpp
  src/timing/time_path.cpp
)
target_link_libraries(holoplan_planner PUBLIC holoplan::kinematics holoplan::maps)
target_link_libraries(holoplan_planner PRIVATE ${HOLOPLAN_OMPL_LIBRARY})
target_include_directories(holoplan_planner SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
# Timing (issue 5): Ipopt + MUMPS, only in src/timing/ipopt_solver.cpp.
target_link_libraries(holoplan_planner PRIVATE PkgConfig::IPOPT)
