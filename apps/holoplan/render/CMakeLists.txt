# holoplan_render - pictures of maps, plans and profiles (Cairo), used by the CLI's render command and
# the --picture options. Internal to the app: not installed, not exported.
find_package(PkgConfig REQUIRED)
find_package(PNG REQUIRED)
# GLOBAL: the render tests read pictures back with Cairo too.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)

add_library(holoplan_render STATIC
  canvas.cpp
  scene.cpp
  profiles.cpp
)
set_target_properties(holoplan_render PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(holoplan_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(holoplan_render
  PUBLIC holoplan::maps holoplan::kinematics
  PRIVATE PkgConfig::CAIRO PkgConfig::FONTCONFIG PNG::PNG)
