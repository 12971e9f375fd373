add_executable(bench_kinematics ${CMAKE_CURRENT_LIST_DIR}/bench_kinematics.cpp)
target_link_libraries(bench_kinematics PRIVATE holoplan::kinematics benchmark::benchmark)
target_compile_definitions(bench_kinematics PRIVATE HOLOPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
