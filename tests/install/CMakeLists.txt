# SPDX-License-Identifier: Apache-2.0
# The installed package and the Debian packages (label `install`):
# install_test.sh installs into a prefix under the build folder and builds
# consumer/ against it; deb_test.sh makes the packages with CPack and runs
# them unpacked (dpkg -x) from a tree under the build folder.
math(EXPR install_timeout "600 * ${SEMAP_TIMEOUT_FACTOR}")
set(consumer_args -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER})
if(SEMAP_SANITIZE)
  # The static libraries are instrumented: the consumer links the runtime.
  list(APPEND consumer_args
    "-DCMAKE_CXX_FLAGS=-fsanitize=address,undefined"
    "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined")
endif()
list(JOIN consumer_args " " consumer_args)
add_test(NAME install.find_package
  COMMAND ${CMAKE_COMMAND} -E env
    BUILD=${PROJECT_BINARY_DIR} SRC=${PROJECT_SOURCE_DIR}
    WORK=${CMAKE_CURRENT_BINARY_DIR}/find_package
    SEMAP=$<TARGET_FILE:semap> "CONSUMER_CMAKE_ARGS=${consumer_args}"
    bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh)
set_tests_properties(install.find_package PROPERTIES LABELS install
  TIMEOUT ${install_timeout})

# The packages are a Release artefact: the sanitizer build (CI stage 2)
# does not make them (CPack would compress the instrumented programs, and
# the unpacked module would need the ASan runtime preloaded).
if(TARGET semap_python AND NOT SEMAP_SANITIZE)
  add_test(NAME install.debian_packages
    COMMAND ${CMAKE_COMMAND} -E env
      BUILD=${PROJECT_BINARY_DIR} SRC=${PROJECT_SOURCE_DIR}
      WORK=${CMAKE_CURRENT_BINARY_DIR}/debian_packages PYTHON=${SEMAP_PYTHON}
      bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh)
  set_tests_properties(install.debian_packages PROPERTIES LABELS install
    TIMEOUT ${install_timeout})
endif()
