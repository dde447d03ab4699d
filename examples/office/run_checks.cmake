# SPDX-License-Identifier: Apache-2.0
# Test driver for the office example, run by ctest with `cmake -P`. MODE
# "reproduce" regenerates the checked-in office.yaml (seed 1, 300 instances)
# and office_bind.yaml (the same with --bind-specs) and fails when either
# differs from the generator's output; MODE "check" writes a
# larger JSON scene, with and without --bind, and runs check_office.py on it.
# Inputs: GEN (the generator), SRC (examples/office), OUT (a scratch folder),
# PYTHON (for "check").
if(MODE STREQUAL "reproduce")
  # office.yaml, and office_bind.yaml: the same scene with the bind specs.
  foreach(pair "office.yaml=" "office_bind.yaml=--bind-specs")
    string(REPLACE "=" ";" parts "${pair}")
    list(GET parts 0 name)
    list(LENGTH parts n)
    set(flags "")
    if(n GREATER 1)
      list(GET parts 1 flags)
    endif()
    execute_process(COMMAND ${GEN} --seed 1 --objects 300 ${flags}
                            -o ${OUT}/${name}
                    RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "semap-office-gen ${flags} failed: ${rc}")
    endif()
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files
                            ${OUT}/${name} ${SRC}/${name}
                    RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "examples/office/${name} is not what the "
              "generator writes; regenerate it with: semap-office-gen "
              "${flags} -o examples/office/${name}")
    endif()
  endforeach()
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
