# holoplan::planner - SE(2) path planning (planner helper); the timing is holoplan::timing.
# One source per line; dependencies PRIVATE (they stay inside the .cpp files).
find_package(ompl REQUIRED)
# OMPL_LIBRARIES also lists boost's unversioned .so links, which Debian ships only in the -dev
# packages; libompl.so itself carries its boost dependencies, so link just it.
find_library(HOLOPLAN_OMPL_LIBRARY NAMES ompl HINTS ${OMPL_LIBRARY_DIRS} REQUIRED)

holoplan_add_module(planner SOURCES
  src/objective.cpp
  src/planner_registry.cpp
  src/any_angle.cpp
  src/path_postprocess.cpp
  src/heading_pass.cpp
  src/pinch_passage.cpp
  src/plan.cpp
  src/ompl_planning.cpp
  src/lower_bound.cpp
  src/roadmap.cpp
)
target_link_libraries(holoplan_planner PUBLIC holoplan::kinematics holoplan::maps)
target_link_libraries(holoplan_planner PRIVATE ${HOLOPLAN_OMPL_LIBRARY})
target_include_directories(holoplan_planner SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
