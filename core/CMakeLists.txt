# holoplan::core - header-only shared vocabulary used by every module (no third-party type in it).
add_library(holoplan_core INTERFACE)
add_library(holoplan::core ALIAS holoplan_core)
set_target_properties(holoplan_core PROPERTIES EXPORT_NAME core)
target_include_directories(holoplan_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(TARGETS holoplan_core EXPORT holoplanTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
