# SPDX-License-Identifier: BSD-3-Clause
# cmake -DROOT=<fixture> -DCHECKER=<check_layers.cmake> -DEXPECT=<regex> -P expect_violation.cmake
# Passes when the layer check fails on the fixture and its output matches EXPECT.
execute_process(COMMAND ${CMAKE_COMMAND} -DROOT=${ROOT} -P ${CHECKER} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "the layer check accepted ${ROOT}, which has a violation:\n${out}${err}")
endif()
if(NOT "${out}${err}" MATCHES "${EXPECT}")
  message(FATAL_ERROR "the layer check failed on ${ROOT} but did not say '${EXPECT}':\n${out}${err}")
endif()
message(STATUS "rejected as expected: ${EXPECT}")
