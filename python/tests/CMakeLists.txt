# SPDX-License-Identifier: Apache-2.0
# The module's tests (unittest), with the `semap` program they compare to.
math(EXPR python_timeout "300 * ${SEMAP_TIMEOUT_FACTOR}")
add_test(NAME python.module
  COMMAND ${CMAKE_COMMAND} -E env
    PYTHONPATH=$<TARGET_FILE_DIR:semap_python> SEMAP=$<TARGET_FILE:semap>
    SRC=${PROJECT_SOURCE_DIR} ${SEMAP_PYTHON_TEST_ENV}
    ${SEMAP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/semap_test.py)
set_tests_properties(python.module PROPERTIES LABELS "python;office"
  TIMEOUT ${python_timeout})
