# Planner benchmarks: the goal sets of issue 4 (quality on Moving AI, bound on ROS maps, speed on a
# 4-million-cell factory, side by side with the hand-written OMPL baseline).
add_executable(bench_planner_goals ${CMAKE_CURRENT_LIST_DIR}/bench_planner_goals.cpp
  ${CMAKE_CURRENT_LIST_DIR}/aligned_footprint_path.cpp)
target_link_libraries(bench_planner_goals PRIVATE holoplan::planner holoplan::maps holoplan::kinematics)
target_compile_definitions(bench_planner_goals PRIVATE HOLOPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HOLOPLAN_SHARED_DIR="${HOLOPLAN_SHARED_DIR}")
# Every registered planner on room-64-64-8 and the generated factory: solved fraction, length, time.
add_executable(bench_planner ${CMAKE_CURRENT_LIST_DIR}/bench_planner.cpp)
target_link_libraries(bench_planner PRIVATE holoplan::planner holoplan::maps holoplan::kinematics benchmark::benchmark)
target_compile_definitions(bench_planner PRIVATE HOLOPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HOLOPLAN_SHARED_DIR="${HOLOPLAN_SHARED_DIR}")
