# Timing (issue 5): reachability solver at N = 100, 1000, 2000; Ipopt end to end on station paths;
# the paper's baseline against the optimum.
add_executable(bench_timing ${CMAKE_CURRENT_LIST_DIR}/bench_timing.cpp)
target_link_libraries(bench_timing PRIVATE holoplan::timing benchmark::benchmark_main)
# The solver benchmarks use timing/src/ headers; the paths are the timing tests' helpers.
target_include_directories(bench_timing PRIVATE ${PROJECT_SOURCE_DIR}/timing/src ${PROJECT_SOURCE_DIR}/tests/timing)
target_compile_definitions(bench_timing PRIVATE HOLOPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Issue 24: jerk-limited straight lines against the closed-form S-curve (a plain program printing tables).
add_executable(bench_timing_jerk ${CMAKE_CURRENT_LIST_DIR}/bench_timing_jerk.cpp)
target_link_libraries(bench_timing_jerk PRIVATE holoplan::timing)
target_compile_definitions(bench_timing_jerk PRIVATE HOLOPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
