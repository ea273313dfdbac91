# Shared by the examples' ctest drivers: a bad invocation must fail with exit 1
# and one line `coexplore: error: ...` naming the problem, and write nothing.
#   expect_cli_failure(SUBCOMMAND NAME NEEDLE ARGS...)  runs CLI SUBCOMMAND ARGS --out WORK/NAME
function(expect_cli_failure subcommand name needle)
  execute_process(COMMAND ${CLI} ${subcommand} ${ARGN} --out ${WORK}/${name}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(STRIP "${err}" err)
  if(NOT rc EQUAL 1)
    message(FATAL_ERROR "${name}: expected exit 1, got ${rc}: ${err}")
  endif()
  if(NOT err MATCHES "^coexplore: error: [^\n]*${needle}[^\n]*$")
    message(FATAL_ERROR "${name}: expected one error line containing '${needle}', got: ${err}")
  endif()
  if(EXISTS ${WORK}/${name})
    message(FATAL_ERROR "${name}: partial output written")
  endif()
endfunction()
