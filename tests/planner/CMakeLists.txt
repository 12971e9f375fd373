# Tests for planner are added here.
holoplan_add_test(test_plan SOURCES test_plan.cpp LIBS holoplan::planner holoplan::maps)
holoplan_add_test(test_postprocess SOURCES test_postprocess.cpp LIBS holoplan::planner holoplan::maps)
holoplan_add_test(test_roadmap SOURCES test_roadmap.cpp LIBS holoplan::planner holoplan::maps)
holoplan_add_test(test_ompl_planners SOURCES test_ompl_planners.cpp LIBS holoplan::planner holoplan::maps)
holoplan_add_test(test_lower_bound SOURCES test_lower_bound.cpp LIBS holoplan::planner holoplan::maps)
holoplan_add_test(test_plan_search SOURCES test_plan_search.cpp LIBS holoplan::planner holoplan::maps)
holoplan_add_test(test_aligned_footprint_path
  SOURCES test_aligned_footprint_path.cpp ${PROJECT_SOURCE_DIR}/benchmarks/aligned_footprint_path.cpp
  LIBS holoplan::planner holoplan::maps)
target_include_directories(test_aligned_footprint_path PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks)
