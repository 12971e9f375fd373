# holoplan::mcap - the MCAP container format (writer and validating reader); knows nothing of robots.
find_package(ZLIB REQUIRED)  # its crc32 is the CRC-32 MCAP specifies

holoplan_add_module(mcap SOURCES
  src/bytes.cpp
  src/writer.cpp
  src/reader.cpp
)
target_link_libraries(holoplan_mcap PUBLIC holoplan::core)
target_link_libraries(holoplan_mcap PRIVATE ZLIB::ZLIB)

# libFuzzer target for the reader (clang only; see maps/CMakeLists.txt). Seed corpus in fuzz/corpus/mcap_reader/.
if(HOLOPLAN_BUILD_FUZZERS)
  add_executable(fuzz_mcap_reader fuzz/fuzz_mcap_reader.cpp src/bytes.cpp src/writer.cpp src/reader.cpp)
  target_include_directories(fuzz_mcap_reader PRIVATE include)
  target_link_libraries(fuzz_mcap_reader PRIVATE holoplan::core ZLIB::ZLIB)
  target_compile_options(fuzz_mcap_reader PRIVATE ${holoplan_fuzz_flags})
  target_link_options(fuzz_mcap_reader PRIVATE ${holoplan_fuzz_flags})
endif()
