add_subdirectory(render)
add_executable(holoplan
  main.cpp
  cmd_vehicle.cpp
  cmd_map.cpp
  cmd_plan.cpp
  cmd_timing.cpp
  cmd_execute.cpp
  cmd_demo.cpp
  cmd_bench.cpp
  cmd_render.cpp
  output_folder.cpp
  map_cli.cpp
  mcap_export.cpp)
target_link_libraries(holoplan PRIVATE holoplan::kinematics holoplan::maps holoplan::timing holoplan::planner holoplan::executor holoplan::mcap
  CLI11::CLI11 nlohmann_json::nlohmann_json
  holoplan_render holoplan_bench)
target_compile_definitions(holoplan PRIVATE HOLOPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(TARGETS holoplan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
