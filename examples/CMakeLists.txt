# Numbered examples, built against an installed holoplan: a newcomer runs these first.
#   cmake --install build --prefix /tmp/holoplan && cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/tmp/holoplan
cmake_minimum_required(VERSION 3.22)
project(holoplan_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(holoplan REQUIRED)
add_executable(01_kinematics 01_kinematics.cpp)
target_link_libraries(01_kinematics PRIVATE holoplan::kinematics)
