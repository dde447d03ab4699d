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

# NO_EXTRAS: no link-time optimisation (it doubled the link time) and no
# stripping; symbols stay hidden.
pybind11_add_module(semap_python MODULE NO_EXTRAS semap_module.cpp)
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

# In the sanitizer build the module is instrumented but the interpreter is
# not: its tests preload clang's shared ASan runtime (which carries UBSan's
# handlers too) and leave leak checking off (the interpreter does not free
# everything at exit). Programs the tests start drop the preload (they carry
# their own runtime).
set(SEMAP_PYTHON_TEST_ENV "")
if(SEMAP_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER}
    -print-file-name=libclang_rt.asan-x86_64.so
    OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(SEMAP_PYTHON_TEST_ENV LD_PRELOAD=${asan_runtime}
    ASAN_OPTIONS=detect_leaks=0:abort_on_error=1)
endif()
set(SEMAP_PYTHON_TEST_ENV "${SEMAP_PYTHON_TEST_ENV}" PARENT_SCOPE)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
