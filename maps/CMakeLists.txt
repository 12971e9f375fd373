# holoplan::maps - map formats, stations, factory generator (maps-io) and collision/clearance.
find_package(PNG REQUIRED)
find_package(octomap REQUIRED)

holoplan_add_module(maps SOURCES
  src/file_io.cpp
  src/raster_image.cpp
  src/map_server.cpp
  src/movingai.cpp
  src/octomap_io.cpp
  src/octomap_slice.cpp
  src/map_loader.cpp
  src/unknown_space.cpp
  src/map_writer.cpp
  src/stations.cpp
  src/factory_generator.cpp
)
target_link_libraries(holoplan_maps PUBLIC holoplan::core)
target_link_libraries(holoplan_maps PRIVATE
  yaml-cpp
  PNG::PNG
  ${OCTOMAP_LIBRARIES}
)
target_include_directories(holoplan_maps PRIVATE ${OCTOMAP_INCLUDE_DIRS})

# Collision and clearance (maps-collision): distance field, footprint checkers, FCL reference.
find_package(fcl REQUIRED)
target_sources(holoplan_maps PRIVATE
  src/footprint.cpp
  src/distance_field.cpp
  src/footprint_checker.cpp
  src/motion_check.cpp
  src/fcl_checker.cpp
)
target_link_libraries(holoplan_maps PRIVATE fcl)
# sqrt without errno lets the distance transform's sqrt loop vectorise (no NaN can arise there).
set_source_files_properties(src/distance_field.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)

# libFuzzer targets for the file readers (clang only): configure with
#   -DCMAKE_CXX_COMPILER=clang++ -DHOLOPLAN_BUILD_FUZZERS=ON
# The reader sources are compiled into each target so they carry the fuzzer's coverage
# instrumentation. Seed corpora are in fuzz/corpus/<target>/.
if(HOLOPLAN_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HOLOPLAN_BUILD_FUZZERS needs clang (libFuzzer); set CMAKE_CXX_COMPILER=clang++")
  endif()
  set(holoplan_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_executable(fuzz_image fuzz/fuzz_image.cpp src/raster_image.cpp src/file_io.cpp)
  target_link_libraries(fuzz_image PRIVATE PNG::PNG)
  add_executable(fuzz_map_server_yaml fuzz/fuzz_map_server_yaml.cpp src/map_server.cpp src/raster_image.cpp src/file_io.cpp)
  target_link_libraries(fuzz_map_server_yaml PRIVATE PNG::PNG yaml-cpp)
  add_executable(fuzz_movingai fuzz/fuzz_movingai.cpp src/movingai.cpp src/file_io.cpp)
  add_executable(fuzz_movingai_scen fuzz/fuzz_movingai_scen.cpp src/movingai.cpp src/file_io.cpp)
  add_executable(fuzz_octomap fuzz/fuzz_octomap.cpp src/octomap_slice.cpp src/octomap_io.cpp src/file_io.cpp)
  target_link_libraries(fuzz_octomap PRIVATE ${OCTOMAP_LIBRARIES})
  target_include_directories(fuzz_octomap PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  add_executable(fuzz_stations_yaml fuzz/fuzz_stations_yaml.cpp src/stations.cpp src/file_io.cpp)
  target_link_libraries(fuzz_stations_yaml PRIVATE holoplan_maps yaml-cpp)
  foreach(fuzzer fuzz_image fuzz_map_server_yaml fuzz_movingai fuzz_movingai_scen fuzz_octomap fuzz_stations_yaml)
    target_include_directories(${fuzzer} PRIVATE include)
    target_link_libraries(${fuzzer} PRIVATE holoplan::core)
    target_compile_options(${fuzzer} PRIVATE ${holoplan_fuzz_flags})
    target_link_options(${fuzzer} PRIVATE ${holoplan_fuzz_flags})
  endforeach()
endif()
