# Tests for planner are added here.
