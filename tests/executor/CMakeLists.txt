# Tests for executor are added here.
holoplan_add_test(test_executor_lockstep SOURCES test_execution_lockstep.cpp LIBS holoplan::executor)
