# Runs CMD with ARGS and checks the exit code equals EXPECT.
execute_process(COMMAND ${CMD} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL EXPECT)
  message(FATAL_ERROR "exit code ${rc}, expected ${EXPECT}\n${out}\n${err}")
endif()
message(STATUS "exit ${rc} as expected: ${err}")
