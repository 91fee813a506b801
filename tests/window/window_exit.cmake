# One window exit-code test (cmake -P): runs CMD (a list), expects exit code EXPECT and the
# text MESSAGE on stderr.
execute_process(COMMAND ${CMD} RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL EXPECT)
  message(FATAL_ERROR "expected exit ${EXPECT}, got ${rc}; stderr: ${err}")
endif()
string(FIND "${err}" "${MESSAGE}" at)
if(at LESS 0)
  message(FATAL_ERROR "stderr lacks '${MESSAGE}': ${err}")
endif()
