# SPDX-License-Identifier: BSD-3-Clause
# Compiles SOURCE with COMPILER and FLAGS (a ;-list); passes when the compilation fails with
# exactly one error whose text matches REGEX (no cascade after the reid: message), or, for
# the control case (REGEX empty), when it compiles.
separate_arguments(flags UNIX_COMMAND "${FLAGS}")
execute_process(COMMAND ${COMPILER} ${flags} ${SOURCE} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
if(REGEX STREQUAL "")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the control case did not compile:\n${all}")
  endif()
  return()
endif()
if(rc EQUAL 0)
  message(FATAL_ERROR "compiled, but must be rejected with: ${REGEX}")
endif()
if(NOT all MATCHES "${REGEX}")
  message(FATAL_ERROR "rejected without the expected message '${REGEX}':\n${all}")
endif()
string(REGEX MATCHALL "error:" errors "${all}")
list(LENGTH errors n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "expected exactly one error (the reid: message), got ${n}:\n${all}")
endif()
