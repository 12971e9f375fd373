# CLI tests run the holoplan binary; each file tests one subcommand family.
holoplan_add_test(test_vehicle_cli SOURCES test_vehicle_cli.cpp LIBS nlohmann_json::nlohmann_json)
# render (pictures): scene and profiles through the library, and the CLI.
holoplan_add_test(test_render_scene SOURCES test_render_scene.cpp LIBS holoplan_render PkgConfig::CAIRO)
holoplan_add_test(test_render_profiles SOURCES test_render_profiles.cpp LIBS holoplan_render PkgConfig::CAIRO)
holoplan_add_test(test_map_cli SOURCES test_map_cli.cpp LIBS nlohmann_json::nlohmann_json)
holoplan_add_test(test_render_cli SOURCES test_render_cli.cpp LIBS holoplan_render PkgConfig::CAIRO nlohmann_json::nlohmann_json)
# holoplan bench (issue 7): runner formats, the runner with a synthetic planner, and the CLI.
holoplan_add_test(test_bench_formats SOURCES test_bench_formats.cpp LIBS holoplan_bench PkgConfig::HOLOPLAN_BENCH_CAIRO)
holoplan_add_test(test_bench_runner SOURCES test_bench_runner.cpp LIBS holoplan_bench)
holoplan_add_test(test_bench_cli SOURCES test_bench_cli.cpp LIBS holoplan_bench)
add_dependencies(test_bench_cli holoplan)
# bench shards on a scheduler (issue 20): GNU parallel (local and --sshlogin) and the Slurm array script.
find_program(HOLOPLAN_GNU_PARALLEL parallel)
find_program(HOLOPLAN_OMPL_STATISTICS ompl_benchmark_statistics)
if(HOLOPLAN_GNU_PARALLEL AND HOLOPLAN_OMPL_STATISTICS)
  add_test(NAME bench_scheduler_shards
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_scheduler_test.sh $<TARGET_FILE:holoplan> ${HOLOPLAN_SHARED_DIR}
      ${PROJECT_SOURCE_DIR})
  set_tests_properties(bench_scheduler_shards PROPERTIES TIMEOUT 300)
else()
  message(STATUS "holoplan: the bench_scheduler_shards test is off (no GNU parallel or ompl_benchmark_statistics)")
endif()
# end holoplan bench
holoplan_add_test(test_execute_cli SOURCES test_execute_cli.cpp LIBS holoplan::executor nlohmann_json::nlohmann_json)
holoplan_add_test(test_link_key_cli SOURCES test_link_key_cli.cpp LIBS holoplan::executor)
add_dependencies(test_link_key_cli holoplan)
# holoplan timing (issue 5).
holoplan_add_test(test_timing_cli SOURCES test_timing_cli.cpp LIBS holoplan::kinematics nlohmann_json::nlohmann_json)
add_dependencies(test_timing_cli holoplan)
holoplan_add_test(test_demo_cli SOURCES test_demo_cli.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_demo_cli holoplan)
# holoplan plan (issue 4).
holoplan_add_test(test_plan_cli SOURCES test_plan_cli.cpp LIBS nlohmann_json::nlohmann_json holoplan::planner)
add_dependencies(test_plan_cli holoplan)
holoplan_add_test(test_plan_roadmap_cli SOURCES test_plan_roadmap_cli.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_plan_roadmap_cli holoplan)
# Output folders and files (issue 22): the shared helper of the folder- and file-writing commands.
holoplan_add_test(test_output_folder SOURCES test_output_folder.cpp ${PROJECT_SOURCE_DIR}/apps/holoplan/output_folder.cpp
  LIBS CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(test_output_folder PRIVATE ${PROJECT_SOURCE_DIR}/apps/holoplan)
# Unknown space (issue 23): the --unknown switch on every command that reads a map.
find_package(octomap REQUIRED)
holoplan_add_test(test_unknown_cli SOURCES test_unknown_cli.cpp LIBS nlohmann_json::nlohmann_json ${OCTOMAP_LIBRARIES})
target_include_directories(test_unknown_cli PRIVATE ${OCTOMAP_INCLUDE_DIRS})
add_dependencies(test_unknown_cli holoplan)
# --format mcap (issue 20): the files read back by holoplan::mcap and by the reference reader (tests/mcap/check_mcap.mjs).
holoplan_add_test(test_mcap_cli SOURCES test_mcap_cli.cpp
  LIBS holoplan::mcap holoplan::executor holoplan::maps nlohmann_json::nlohmann_json)
add_dependencies(test_mcap_cli holoplan)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
holoplan_add_test(test_mcap_export SOURCES test_mcap_export.cpp ${PROJECT_SOURCE_DIR}/apps/holoplan/mcap_export.cpp
  ${PROJECT_SOURCE_DIR}/apps/holoplan/base64.cpp
  LIBS holoplan::mcap holoplan::executor holoplan::maps nlohmann_json::nlohmann_json PkgConfig::SODIUM)
target_include_directories(test_mcap_export PRIVATE ${PROJECT_SOURCE_DIR}/apps/holoplan)
# holoplan view (issue 20): the page's contents and refusals, and the page in headless Chromium.
holoplan_add_test(test_view_cli SOURCES test_view_cli.cpp LIBS holoplan_render PkgConfig::CAIRO nlohmann_json::nlohmann_json)
add_dependencies(test_view_cli holoplan)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_program(HOLOPLAN_CHROMIUM chromium)
find_program(HOLOPLAN_CHROMEDRIVER chromedriver)
if(HOLOPLAN_CHROMIUM AND HOLOPLAN_CHROMEDRIVER)
  add_test(NAME view_browser
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/view_browser_test.py --holoplan $<TARGET_FILE:holoplan>
      --source ${PROJECT_SOURCE_DIR} --chromium ${HOLOPLAN_CHROMIUM} --chromedriver ${HOLOPLAN_CHROMEDRIVER})
  # The script bounds itself (150 s) and kills chromedriver and Chromium; this is the outer bound.
  set_tests_properties(view_browser PROPERTIES TIMEOUT 200)
else()
  message(STATUS "holoplan: the view_browser test is off (no chromium or chromedriver; apt-get install chromium chromium-driver)")
endif()
# holoplan fleet (issue 19).
holoplan_add_test(test_fleet_cli SOURCES test_fleet_cli.cpp LIBS holoplan::kinematics nlohmann_json::nlohmann_json)
add_dependencies(test_fleet_cli holoplan)
