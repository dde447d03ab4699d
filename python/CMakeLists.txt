# SPDX-License-Identifier: Apache-2.0
# The Python module `semap` (semap_module.cpp, pybind11 from Debian's
# pybind11-dev) for Debian's own interpreter, /usr/bin/python3, whose
# modules (python3-yaml, ...) the tests use; SEMAP_PYTHON overrides it. The
# module lands in <build>/python/, and its tests (tests/) run from there.
set(SEMAP_PYTHON /usr/bin/python3 CACHE FILEPATH
  "Python interpreter the module is built for and tested with")
set(Python_EXECUTABLE ${SEMAP_PYTHON})
find_package(Python 3 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(WARNING "SEMAP_BUILD_PYTHON: pybind11 (pybind11-dev) or the Python "
    "headers of ${SEMAP_PYTHON} (python3-dev) not found; the module is not "
    "built (scripts/setup.sh installs them)")
  return()
endif()

pybind11_add_module(semap_python MODULE semap_module.cpp)
set_target_properties(semap_python PROPERTIES
  OUTPUT_NAME semap
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(semap_python PRIVATE semap_cli_input semap::semantic_map
  semap::incremental semap::core)
target_compile_definitions(semap_python PRIVATE
  SEMAP_VERSION="${PROJECT_VERSION}")
semap_warnings(semap_python)

# python3-semap (packaging/): the module for Debian's python3.
set(SEMAP_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
  "Where `cmake --install` puts the Python module (relative to the prefix)")
install(TARGETS semap_python LIBRARY DESTINATION ${SEMAP_PYTHON_INSTALL_DIR}
  COMPONENT python)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
