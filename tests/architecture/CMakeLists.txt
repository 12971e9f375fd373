# The module graph of docs/architecture.md holds on the source tree (module_graph), and the check
# reports both violations of the fixture tree forbidden/: timing including the planner, and an
# installed header including OMPL.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(graph_check ${PROJECT_SOURCE_DIR}/scripts/check_module_graph.py)
set(graph_doc ${PROJECT_SOURCE_DIR}/docs/architecture.md)
add_test(NAME module_graph COMMAND Python3::Interpreter ${graph_check} ${graph_doc} ${PROJECT_SOURCE_DIR})
set_tests_properties(module_graph PROPERTIES PASS_REGULAR_EXPRESSION "^module graph holds")
add_test(NAME module_graph_catches_forbidden_includes
  COMMAND Python3::Interpreter ${graph_check} ${graph_doc} ${CMAKE_CURRENT_SOURCE_DIR}/forbidden)
set_tests_properties(module_graph_catches_forbidden_includes PROPERTIES PASS_REGULAR_EXPRESSION
  "exposes_ompl.hpp:3: installed header includes a third-party header.*uses_planner.cpp:2: timing may not include planner")
