# Google Benchmark binaries, one .cmake fragment per module (see benchmarks/README.md).
include(${CMAKE_CURRENT_SOURCE_DIR}/kinematics.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/maps.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/maps_io.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/planner.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/timing.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/executor.cmake OPTIONAL)
include(${CMAKE_CURRENT_LIST_DIR}/python.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/fleet.cmake OPTIONAL)
