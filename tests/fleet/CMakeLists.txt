# Tests for fleet are added here.
holoplan_add_test(test_shape_distance SOURCES test_shape_distance.cpp LIBS holoplan::fleet)
holoplan_add_test(test_pairwise SOURCES test_pairwise.cpp LIBS holoplan::fleet)
holoplan_add_test(test_fleet_problem SOURCES test_fleet_problem.cpp LIBS holoplan::fleet)
holoplan_add_test(test_fleet_planner SOURCES test_fleet_planner.cpp LIBS holoplan::fleet)
holoplan_add_test(test_order SOURCES test_order.cpp LIBS holoplan::fleet)
