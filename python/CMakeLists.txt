# Python bindings (issue 20): the package `holoplan` = python/holoplan/*.py + the extension _holoplan.
# Importable from the build tree (PYTHONPATH=build/python) and installed by `cmake --install` under
# HOLOPLAN_PYTHON_INSTALL_DIR, relative to the install prefix. Bound against Debian's interpreter, the one
# with python3-pybind11, python3-numpy and python3-pytest (a pyenv `python3` on PATH has none of them).
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the bindings are built for and tested with")
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
# Off under the sanitizers: an instrumented extension loads only with libasan preloaded into Python.
set(holoplan_python_default OFF)
if(Python3_FOUND AND pybind11_FOUND AND NOT HOLOPLAN_SANITIZE)
  set(holoplan_python_default ON)
endif()
option(HOLOPLAN_BUILD_PYTHON "Build the Python bindings (needs pybind11-dev and python3-dev)" ${holoplan_python_default})
if(NOT HOLOPLAN_BUILD_PYTHON)
  return()
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "HOLOPLAN_BUILD_PYTHON is ON but Python3 (${Python3_EXECUTABLE}) or pybind11 was not found")
endif()

# Debian's own layout: /usr/local/lib/python3.X/dist-packages is on its sys.path, so that the default
# prefix needs no PYTHONPATH; any other prefix needs PYTHONPATH=<prefix>/<this dir>.
set(HOLOPLAN_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
  CACHE STRING "Where `cmake --install` puts the holoplan package, relative to the install prefix")

set(holoplan_python_dir ${PROJECT_BINARY_DIR}/python/holoplan)
pybind11_add_module(holoplan_python MODULE NO_EXTRAS
  src/holoplan_py.cpp src/errors.cpp src/convert.cpp src/kinematics_py.cpp src/maps_py.cpp src/plan_py.cpp
  src/timing_py.cpp src/execute_py.cpp)
target_compile_definitions(holoplan_python PRIVATE HOLOPLAN_VERSION="${PROJECT_VERSION}")
target_link_libraries(holoplan_python PRIVATE holoplan::planner holoplan::timing holoplan::executor holoplan::maps
  holoplan::kinematics holoplan::core)
file(RELATIVE_PATH holoplan_python_to_lib "/prefix/${HOLOPLAN_PYTHON_INSTALL_DIR}/holoplan" "/prefix/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(holoplan_python PROPERTIES OUTPUT_NAME _holoplan
  LIBRARY_OUTPUT_DIRECTORY ${holoplan_python_dir}
  INSTALL_RPATH "$ORIGIN/${holoplan_python_to_lib}")

# The pure-Python part is copied next to the extension, so that the build tree holds the whole package.
set(holoplan_python_sources __init__.py)
foreach(f ${holoplan_python_sources})
  configure_file(holoplan/${f} ${holoplan_python_dir}/${f} COPYONLY)
endforeach()
list(TRANSFORM holoplan_python_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/holoplan/)
install(TARGETS holoplan_python LIBRARY DESTINATION ${HOLOPLAN_PYTHON_INSTALL_DIR}/holoplan)
install(FILES ${holoplan_python_sources} DESTINATION ${HOLOPLAN_PYTHON_INSTALL_DIR}/holoplan)
