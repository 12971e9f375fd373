cmake_minimum_required(VERSION 3.22)
project(holoplan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_SHARED_LIBS "Build the holoplan libraries as shared libraries" ON)
option(HOLOPLAN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HOLOPLAN_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(HOLOPLAN_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(HOLOPLAN_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
if(HOLOPLAN_BUILD_FUZZERS)
  # Every module's fuzz targets (maps/, kinematics/, executor/) build with these.
  set(holoplan_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
endif()

include(GNUInstallDirs)
# Relative to the installed file, so that `cmake --install --prefix ANY` works: the libraries find each
# other ($ORIGIN) and the CLI finds them ($ORIGIN/../lib).
set(CMAKE_INSTALL_RPATH "$ORIGIN;$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)

if(HOLOPLAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# Path to the shared data (recorded maps) used by tests and benchmarks.
set(HOLOPLAN_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH "Folder with maps/ and reference/")

include(cmake/holoplan_module.cmake)

add_subdirectory(core)
add_subdirectory(kinematics)
add_subdirectory(maps)
add_subdirectory(timing)
add_subdirectory(planner)
add_subdirectory(executor)
add_subdirectory(mcap)
add_subdirectory(fleet)
# The runner behind `holoplan bench` is part of the tool, so it builds even without the microbenchmarks.
add_subdirectory(benchmarks/runner)
add_subdirectory(apps/holoplan)
add_subdirectory(python)

if(HOLOPLAN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(HOLOPLAN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()

# Package export: find_package(holoplan) after cmake --install.
include(CMakePackageConfigHelpers)
install(EXPORT holoplanTargets NAMESPACE holoplan:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/holoplan)
configure_package_config_file(cmake/holoplanConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/holoplanConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/holoplan)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/holoplanConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/holoplanConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/holoplanConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/holoplan)
install(DIRECTORY vehicles/ DESTINATION ${CMAKE_INSTALL_DATADIR}/holoplan/vehicles)
