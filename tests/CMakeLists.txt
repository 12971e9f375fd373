# One folder of tests per module; each folder's CMakeLists.txt registers its GoogleTest binaries.
add_subdirectory(core)
add_subdirectory(kinematics)
add_subdirectory(maps)
add_subdirectory(timing)
add_subdirectory(planner)
add_subdirectory(executor)
add_subdirectory(mcap)
add_subdirectory(fleet)
add_subdirectory(app)
add_subdirectory(architecture)
# The Python bindings' pytest suites, when the bindings are built.
if(TARGET holoplan_python)
  add_subdirectory(python)
endif()

# find_package(holoplan) works after cmake --install, and every example built against it runs and prints the
# right numbers (install_test.sh; its exit code decides). Skipped under sanitizers: the examples are built plain.
if(NOT HOLOPLAN_SANITIZE)
  add_test(NAME install_and_find_package
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install_and_find_package PROPERTIES TIMEOUT 300)
endif()
