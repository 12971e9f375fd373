# Placeholder until the executor module lands.
holoplan_add_module(executor SOURCES src/placeholder.cpp)
