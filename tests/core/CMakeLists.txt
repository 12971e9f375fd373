holoplan_add_test(test_key_check SOURCES test_key_check.cpp LIBS holoplan::core)
