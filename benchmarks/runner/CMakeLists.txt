# holoplan_bench: the runner behind `holoplan bench` (internal: linked into the holoplan tool and its
# tests, not installed). Headers are included as "runner/<name>.hpp".
find_package(PkgConfig REQUIRED)
pkg_check_modules(HOLOPLAN_BENCH_CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo fontconfig)

add_library(holoplan_bench STATIC
  record.cpp
  ompl_log.cpp
  config.cpp
  cases.cpp
  progress.cpp
  summary.cpp
  plots.cpp
  runner.cpp
  planner_backend.cpp)
target_include_directories(holoplan_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(holoplan_bench
  PUBLIC holoplan::kinematics holoplan::maps holoplan::planner
  PRIVATE holoplan::timing nlohmann_json::nlohmann_json PkgConfig::HOLOPLAN_BENCH_CAIRO)
set_target_properties(holoplan_bench PROPERTIES POSITION_INDEPENDENT_CODE ON)
