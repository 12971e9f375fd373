# Fleet (issue 19): the pairwise check's throughput (pairs x samples per second) and the exact
# rectangle distance alone.
add_executable(bench_fleet ${CMAKE_CURRENT_LIST_DIR}/bench_fleet.cpp)
target_link_libraries(bench_fleet PRIVATE holoplan::fleet benchmark::benchmark_main)
