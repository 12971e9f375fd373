# The executor: wire protocol, UDP link, vehicle simulator and the trajectory control loop.
holoplan_add_module(executor SOURCES
  src/protocol.cpp
  src/link_key.cpp
  src/udp_link.cpp
  src/vehicle_plant.cpp
  src/simulator.cpp
  src/controller.cpp
  src/execution.cpp
  src/maneuvers.cpp)
find_package(Threads REQUIRED)
# libsodium (Debian's libsodium-dev): the link's HMAC-SHA-512-256 tags and random nonces.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
target_link_libraries(holoplan_executor PUBLIC holoplan::kinematics Threads::Threads PRIVATE PkgConfig::SODIUM)
