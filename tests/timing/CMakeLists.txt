# Tests for timing: they link holoplan::timing alone (no map, no planner); the tests of the internals
# (spline, grid, reachability) include timing/src/ headers.
holoplan_add_test(test_timing_path_spline SOURCES test_timing_path_spline.cpp LIBS holoplan::timing)
holoplan_add_test(test_timing_closed_form SOURCES test_timing_closed_form.cpp LIBS holoplan::timing)
holoplan_add_test(test_timing_time_path SOURCES test_timing_time_path.cpp LIBS holoplan::timing)
holoplan_add_test(test_timing_reachability SOURCES test_timing_reachability.cpp LIBS holoplan::timing)
holoplan_add_test(test_timing_constraint SOURCES test_timing_constraint.cpp LIBS holoplan::timing)
holoplan_add_test(test_timing_fallback SOURCES test_timing_fallback.cpp LIBS holoplan::timing)
holoplan_add_test(test_timing_s_curve SOURCES test_timing_s_curve.cpp LIBS holoplan::timing)
foreach(t test_timing_path_spline test_timing_closed_form test_timing_time_path test_timing_reachability
    test_timing_constraint test_timing_s_curve)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/timing/src)
endforeach()
