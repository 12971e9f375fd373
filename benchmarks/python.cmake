# The Python bindings' call overhead (issue 20): the C++ side of benchmarks/python_overhead.py.
add_executable(bench_python_overhead_baseline ${CMAKE_CURRENT_LIST_DIR}/python_overhead_baseline.cpp)
target_link_libraries(bench_python_overhead_baseline PRIVATE holoplan::planner holoplan::timing holoplan::maps
  holoplan::kinematics)
