# Executor: control-cycle compute (goal <= 100 us) and the loopback period jitter at 100 and 500 Hz.
add_executable(bench_control_cycle ${CMAKE_CURRENT_LIST_DIR}/bench_control_cycle.cpp)
target_link_libraries(bench_control_cycle PRIVATE holoplan::executor benchmark::benchmark)
target_compile_definitions(bench_control_cycle PRIVATE HOLOPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(bench_control_loopback ${CMAKE_CURRENT_LIST_DIR}/bench_control_loopback.cpp)
target_link_libraries(bench_control_loopback PRIVATE holoplan::executor benchmark::benchmark)
target_compile_definitions(bench_control_loopback PRIVATE HOLOPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
