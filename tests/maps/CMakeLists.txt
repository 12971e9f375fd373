# Tests for maps are added here.
# Collision and clearance (maps-collision); maps-io: this file is yours, keep these lines.
holoplan_add_test(test_footprint_checker SOURCES test_footprint_checker.cpp LIBS holoplan::maps)
holoplan_add_test(test_distance_field SOURCES test_distance_field.cpp LIBS holoplan::maps)
holoplan_add_test(test_motion_check SOURCES test_motion_check.cpp LIBS holoplan::maps)
holoplan_add_test(test_agreement SOURCES test_agreement.cpp LIBS holoplan::maps)
find_package(octomap REQUIRED)
target_link_libraries(test_agreement PRIVATE ${OCTOMAP_LIBRARIES})
target_include_directories(test_agreement PRIVATE ${OCTOMAP_INCLUDE_DIRS})
holoplan_add_test(test_fcl_checker SOURCES test_fcl_checker.cpp LIBS holoplan::maps)
