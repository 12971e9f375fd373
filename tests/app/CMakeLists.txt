# CLI tests run the holoplan binary; each file tests one subcommand family.
holoplan_add_test(test_vehicle_cli SOURCES test_vehicle_cli.cpp LIBS nlohmann_json::nlohmann_json)
# render (pictures): scene and profiles through the library, and the CLI.
holoplan_add_test(test_render_scene SOURCES test_render_scene.cpp LIBS holoplan_render PkgConfig::CAIRO)
holoplan_add_test(test_map_cli SOURCES test_map_cli.cpp LIBS nlohmann_json::nlohmann_json)
holoplan_add_test(test_render_profiles SOURCES test_render_profiles.cpp LIBS holoplan_render PkgConfig::CAIRO)
holoplan_add_test(test_render_cli SOURCES test_render_cli.cpp LIBS holoplan_render PkgConfig::CAIRO nlohmann_json::nlohmann_json)
