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
  src/map_writer.cpp
  src/stations.cpp
  src/factory_generator.cpp
)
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
