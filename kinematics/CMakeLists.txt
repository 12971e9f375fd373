holoplan_add_module(kinematics SOURCES
  src/vehicle.cpp
  src/jacobian.cpp
  src/slip.cpp
  src/dead_reckoning.cpp
  src/feasible_twist.cpp
  src/trajectory.cpp
  src/trajectory_io.cpp)
target_link_libraries(holoplan_kinematics PUBLIC Eigen3::Eigen holoplan::core PRIVATE yaml-cpp nlohmann_json::nlohmann_json)

# libFuzzer targets for the path CSV, trajectory CSV and JSON, and vehicle YAML readers (clang only; see
# maps/CMakeLists.txt). The reader sources are compiled in for coverage; the rest comes from the library.
if(HOLOPLAN_BUILD_FUZZERS)
  foreach(fuzzer fuzz_path_csv fuzz_trajectory_csv fuzz_trajectory_json fuzz_vehicle_yaml)
    add_executable(${fuzzer} fuzz/${fuzzer}.cpp src/trajectory_io.cpp src/vehicle.cpp)
    target_link_libraries(${fuzzer} PRIVATE holoplan::kinematics yaml-cpp nlohmann_json::nlohmann_json)
    target_compile_options(${fuzzer} PRIVATE ${holoplan_fuzz_flags})
    target_link_options(${fuzzer} PRIVATE ${holoplan_fuzz_flags})
  endforeach()
endif()
