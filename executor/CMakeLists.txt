# The executor: wire protocol, UDP link, vehicle simulator and the trajectory control loop.
holoplan_add_module(executor SOURCES
  src/protocol.cpp
  src/udp_link.cpp
  src/vehicle_plant.cpp
  src/simulator.cpp
  src/controller.cpp
  src/execution.cpp
  src/maneuvers.cpp)
find_package(Threads REQUIRED)
target_link_libraries(holoplan_executor PUBLIC holoplan::kinematics Threads::Threads)
