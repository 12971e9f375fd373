# The Python bindings' pytest suites (issue 20), one ctest per file, run with the interpreter the module is
# built for. pytest exits non-zero when a test fails and when it collects none, so either fails the ctest.
set(holoplan_pytest_files test_kinematics test_maps test_plan test_timing test_execute test_errors test_gil test_example)
foreach(name ${holoplan_pytest_files})
  add_test(NAME python_${name}
    COMMAND ${Python3_EXECUTABLE} -m pytest -p no:cacheprovider -q ${CMAKE_CURRENT_SOURCE_DIR}/${name}.py)
  set_tests_properties(python_${name} PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;HOLOPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR};HOLOPLAN_SHARED_DIR=${HOLOPLAN_SHARED_DIR};HOLOPLAN_CLI=$<TARGET_FILE:holoplan>")
endforeach()
