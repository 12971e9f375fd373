# Executor: control-cycle compute (goal <= 100 us) and the loopback period jitter at 100 and 500 Hz.
add_executable(bench_control_cycle ${CMAKE_CURRENT_LIST_DIR}/bench_control_cycle.cpp)
target_link_libraries(bench_control_cycle PRIVATE holoplan::executor benchmark::benchmark)
target_compile_definitions(bench_control_cycle PRIVATE HOLOPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(bench_control_loopback ${CMAKE_CURRENT_LIST_DIR}/bench_control_loopback.cpp)
target_link_libraries(bench_control_loopback PRIVATE holoplan::executor benchmark::benchmark)
target_compile_definitions(bench_control_loopback PRIVATE HOLOPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The link's soak (issue 21): bounded by --minutes, exits 1 when a check fails; run by hand.
add_executable(soak_link ${CMAKE_CURRENT_LIST_DIR}/soak_link.cpp)
target_link_libraries(soak_link PRIVATE holoplan::executor Threads::Threads)
target_compile_definitions(soak_link PRIVATE HOLOPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The moving floor's seeded loop (issue 18): collisions, separation, stops; exits 1 on a collision.
add_executable(bench_react_floor ${CMAKE_CURRENT_LIST_DIR}/bench_react_floor.cpp)
target_link_libraries(bench_react_floor PRIVATE holoplan::executor)
target_compile_definitions(bench_react_floor PRIVATE HOLOPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
