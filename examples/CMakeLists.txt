# Numbered examples, built against an installed holoplan: a newcomer runs these first.
#   cmake --install build --prefix /tmp/holoplan && cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/tmp/holoplan
# tests/install_test.sh builds and runs every one of them (one per installed component) and checks its numbers.
cmake_minimum_required(VERSION 3.22)
project(holoplan_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(holoplan REQUIRED)
add_executable(01_kinematics 01_kinematics.cpp)
target_link_libraries(01_kinematics PRIVATE holoplan::kinematics)
add_executable(02_plan_between_stations 02_plan_between_stations.cpp)
target_link_libraries(02_plan_between_stations PRIVATE holoplan::planner holoplan::maps)
add_executable(03_time_a_path 03_time_a_path.cpp)
target_link_libraries(03_time_a_path PRIVATE holoplan::planner)
add_executable(04_execute_on_the_simulator 04_execute_on_the_simulator.cpp)
target_link_libraries(04_execute_on_the_simulator PRIVATE holoplan::executor)
