# Tests for executor are added here.
holoplan_add_test(test_executor_lockstep SOURCES test_execution_lockstep.cpp LIBS holoplan::executor)
holoplan_add_test(test_executor_friction_study SOURCES test_friction_study.cpp LIBS holoplan::executor)
holoplan_add_test(test_executor_realtime SOURCES test_execution_realtime.cpp LIBS holoplan::executor)
holoplan_add_test(test_executor_protocol SOURCES test_protocol.cpp LIBS holoplan::executor)
holoplan_add_test(test_executor_udp_link SOURCES test_udp_link.cpp LIBS holoplan::executor)
holoplan_add_test(test_executor_vehicle_plant SOURCES test_vehicle_plant.cpp LIBS holoplan::executor)
holoplan_add_test(test_executor_controller SOURCES test_controller.cpp LIBS holoplan::executor)
holoplan_add_test(test_executor_maneuvers SOURCES test_maneuvers.cpp LIBS holoplan::executor)
