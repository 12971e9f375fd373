holoplan_add_test(test_key_check SOURCES test_key_check.cpp LIBS holoplan::core)
holoplan_add_test(test_angles SOURCES test_angles.cpp LIBS holoplan::core)
