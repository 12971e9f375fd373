# Footprint checks per second (distance field vs FCL) on real maps, and distance-transform builds.
add_executable(bench_footprint ${CMAKE_CURRENT_LIST_DIR}/bench_footprint.cpp)
find_package(octomap REQUIRED)
target_link_libraries(bench_footprint PRIVATE holoplan::maps benchmark::benchmark ${OCTOMAP_LIBRARIES})
target_include_directories(bench_footprint PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(bench_footprint PRIVATE HOLOPLAN_SHARED_DIR="${HOLOPLAN_SHARED_DIR}")
