# Tests for maps are added here.
# Collision and clearance (maps-collision); maps-io: this file is yours, keep these lines.
holoplan_add_test(test_footprint_checker SOURCES test_footprint_checker.cpp LIBS holoplan::maps)
