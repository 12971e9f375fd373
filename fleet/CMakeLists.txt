# holoplan::fleet - several vehicles on one floor: the problem file, the pairwise check, the
# prioritised planner and the order constraints. One source per line; yaml-cpp stays PRIVATE.
holoplan_add_module(fleet SOURCES
  src/shape.cpp
  src/pairwise.cpp
  src/problem.cpp
  src/fleet_planner.cpp
  src/order.cpp
)
target_link_libraries(holoplan_fleet PUBLIC holoplan::core holoplan::kinematics holoplan::maps holoplan::timing holoplan::planner)
target_link_libraries(holoplan_fleet PRIVATE yaml-cpp)

# libFuzzer target for the problem file parser (clang; HOLOPLAN_BUILD_FUZZERS). The parser's source
# is compiled into it for coverage; seeds are in fuzz/corpus/fleet_problem/.
if(HOLOPLAN_BUILD_FUZZERS)
  add_executable(fuzz_fleet_problem fuzz/fuzz_fleet_problem.cpp src/problem.cpp src/shape.cpp)
  target_include_directories(fuzz_fleet_problem PRIVATE include)
  target_link_libraries(fuzz_fleet_problem PRIVATE holoplan::maps holoplan::kinematics holoplan::core yaml-cpp)
  target_compile_options(fuzz_fleet_problem PRIVATE ${holoplan_fuzz_flags})
  target_link_options(fuzz_fleet_problem PRIVATE ${holoplan_fuzz_flags})
endif()
