# cmake -DCOMMAND="prog;arg;..." -DEXPECT_RC=<0|nonzero> -DEXPECT_OUTPUT=<regex> -P expect_exit.cmake
# Runs a command and checks both its exit status and that its output matches a regex:
# ctest alone checks one or the other.
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                TIMEOUT 120)
set(all "${out}${err}")
if(EXPECT_RC STREQUAL "nonzero")
  if(rc EQUAL 0)
    message(FATAL_ERROR "expected a non-zero exit, got 0; output:\n${all}")
  endif()
elseif(NOT rc EQUAL EXPECT_RC)
  message(FATAL_ERROR "expected exit ${EXPECT_RC}, got ${rc}; output:\n${all}")
endif()
if(NOT all MATCHES "${EXPECT_OUTPUT}")
  message(FATAL_ERROR "output does not match '${EXPECT_OUTPUT}':\n${all}")
endif()
message(STATUS "exit ${rc}, output matches '${EXPECT_OUTPUT}'")
