# The executor: wire protocol, UDP link, vehicle simulator and the trajectory control loop.
holoplan_add_module(executor SOURCES
  src/protocol.cpp
  src/link_key.cpp
  src/udp_link.cpp
  src/vehicle_plant.cpp
  src/simulator.cpp
  src/controller.cpp
  src/execution.cpp
  src/maneuvers.cpp
  src/obstacles.cpp
  src/reaction.cpp)
find_package(Threads REQUIRED)
# libsodium (Debian's libsodium-dev): the link's HMAC-SHA-512-256 tags and random nonces.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
target_link_libraries(holoplan_executor PUBLIC holoplan::kinematics Threads::Threads PRIVATE PkgConfig::SODIUM yaml-cpp)

# libFuzzer target for the link's decoder and gates (clang only; see maps/CMakeLists.txt). The
# protocol source is compiled into it so that it carries the fuzzer's coverage instrumentation.
if(HOLOPLAN_BUILD_FUZZERS)
  add_executable(fuzz_protocol fuzz/fuzz_protocol.cpp src/protocol.cpp)
  target_include_directories(fuzz_protocol PRIVATE include)
  target_link_libraries(fuzz_protocol PRIVATE PkgConfig::SODIUM)
  target_compile_options(fuzz_protocol PRIVATE ${holoplan_fuzz_flags})
  target_link_options(fuzz_protocol PRIVATE ${holoplan_fuzz_flags})
  # The obstacles file reader (people, boxes), its source compiled in for coverage.
  add_executable(fuzz_obstacles_yaml fuzz/fuzz_obstacles_yaml.cpp src/obstacles.cpp)
  target_include_directories(fuzz_obstacles_yaml PRIVATE include)
  target_link_libraries(fuzz_obstacles_yaml PRIVATE holoplan::core yaml-cpp)
  target_compile_options(fuzz_obstacles_yaml PRIVATE ${holoplan_fuzz_flags})
  target_link_options(fuzz_obstacles_yaml PRIVATE ${holoplan_fuzz_flags})
endif()
