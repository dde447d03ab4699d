# SPDX-License-Identifier: Apache-2.0
# Test driver for the office example, run by ctest with `cmake -P`. MODE
# "reproduce" regenerates the checked-in office.yaml (seed 1, 300 instances)
# and fails when it differs from the generator's output; MODE "check" writes a
# larger JSON scene, with and without --bind, and runs check_office.py on it.
# Inputs: GEN (the generator), SRC (examples/office), OUT (a scratch folder),
# PYTHON (for "check").
if(MODE STREQUAL "reproduce")
  execute_process(COMMAND ${GEN} --seed 1 --objects 300 -o ${OUT}/office.yaml
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "semap-office-gen failed: ${rc}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files
                          ${OUT}/office.yaml ${SRC}/office.yaml
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "examples/office/office.yaml is not what the "
            "generator writes; regenerate it with: semap-office-gen -o "
            "examples/office/office.yaml")
  endif()
elseif(MODE STREQUAL "check")
  foreach(bind "" "--bind")
    execute_process(COMMAND ${GEN} --seed 3 --objects 2000 ${bind}
                            -o ${OUT}/office_check.json
                    RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "semap-office-gen ${bind} failed: ${rc}")
    endif()
    execute_process(COMMAND ${PYTHON} ${SRC}/check_office.py
                            ${OUT}/office_check.json
                    RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "check_office.py ${bind} found errors")
    endif()
  endforeach()
else()
  message(FATAL_ERROR "MODE must be reproduce or check")
endif()
