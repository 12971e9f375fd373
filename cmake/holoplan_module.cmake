# holoplan_add_module(NAME SOURCES ... ) : a library target holoplan_NAME, alias holoplan::NAME,
# public headers in NAME/include, installed and exported.
function(holoplan_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  add_library(holoplan_${name} ${ARG_SOURCES})
  add_library(holoplan::${name} ALIAS holoplan_${name})
  set_target_properties(holoplan_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME holoplan_${name}
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  target_include_directories(holoplan_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  install(TARGETS holoplan_${name} EXPORT holoplanTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# holoplan_add_test(NAME SOURCES... LIBS ...) : one GoogleTest binary registered with CTest.
function(holoplan_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    HOLOPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HOLOPLAN_SHARED_DIR="${HOLOPLAN_SHARED_DIR}"
    HOLOPLAN_CLI="$<TARGET_FILE:holoplan>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()
