# CLI tests run the holoplan binary; each file tests one subcommand family.
holoplan_add_test(test_vehicle_cli SOURCES test_vehicle_cli.cpp LIBS nlohmann_json::nlohmann_json)
