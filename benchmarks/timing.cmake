# Timing (issue 5): reachability solver at N = 100, 1000, 2000; Ipopt end to end on station paths;
# the paper's baseline against the optimum.
add_executable(bench_timing ${CMAKE_CURRENT_LIST_DIR}/bench_timing.cpp)
target_link_libraries(bench_timing PRIVATE holoplan::planner benchmark::benchmark_main)
target_include_directories(bench_timing PRIVATE ${PROJECT_SOURCE_DIR}/tests/planner)
target_compile_definitions(bench_timing PRIVATE HOLOPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
