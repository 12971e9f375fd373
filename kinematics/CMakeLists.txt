holoplan_add_module(kinematics SOURCES
  src/vehicle.cpp
  src/jacobian.cpp
  src/slip.cpp
  src/dead_reckoning.cpp
  src/feasible_twist.cpp
  src/trajectory.cpp
  src/trajectory_io.cpp)
target_link_libraries(holoplan_kinematics PUBLIC Eigen3::Eigen holoplan::core PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
