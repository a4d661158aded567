# cmake -DCOMMAND="prog;arg;..." -DEXPECT_OUTPUT=<regex> [-DOUT=<folder>] -P expect_clean_failure.cmake
# A bad input (issue 12, item 3): the command must exit with status 1 (an error it reports,
# not a crash, which the shell sees as a signal), within the time limit (no hang), with a
# message matching the regex (the file and what was expected), and leave no file in OUT,
# which it is given empty.
if(OUT)
  file(REMOVE_RECURSE "${OUT}")
  file(MAKE_DIRECTORY "${OUT}")
endif()
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
set(all "${out}${err}")
if(NOT rc STREQUAL "1")
  message(FATAL_ERROR "expected exit 1, got '${rc}'; output:\n${all}")
endif()
if(NOT all MATCHES "${EXPECT_OUTPUT}")
  message(FATAL_ERROR "output does not match '${EXPECT_OUTPUT}':\n${all}")
endif()
if(OUT)
  file(GLOB_RECURSE written LIST_DIRECTORIES false "${OUT}/*")
  if(written)
    message(FATAL_ERROR "the failed command left files in ${OUT}: ${written}")
  endif()
endif()
message(STATUS "exit 1, output matches '${EXPECT_OUTPUT}', nothing written")
