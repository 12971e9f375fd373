# Map I/O: load time of the real maps, factory generation (4 M cells), map_server writing.
add_executable(bench_maps_io ${CMAKE_CURRENT_LIST_DIR}/bench_maps_io.cpp)
target_link_libraries(bench_maps_io PRIVATE holoplan::maps benchmark::benchmark)
target_compile_definitions(bench_maps_io PRIVATE HOLOPLAN_SHARED_DIR="${HOLOPLAN_SHARED_DIR}")
