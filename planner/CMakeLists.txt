# Placeholder until the planner module lands.
holoplan_add_module(planner SOURCES src/placeholder.cpp)
