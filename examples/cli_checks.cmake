# Shared by the examples' ctest drivers: a bad invocation must fail with exit 1
# and one line `coexplore: error: ...` naming the problem, and write nothing.
#   expect_cli_failure(SUBCOMMAND NAME NEEDLE ARGS...)  runs CLI SUBCOMMAND ARGS --out WORK/NAME
# (and, below, expect_replay for a replay that must succeed).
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

# A replay through the command line that must succeed and write every output:
#   expect_replay(OUT_DIR OUTPUT_VAR ARGS...)  runs CLI replay ARGS --out OUT_DIR; OUTPUT_VAR gets its log
function(expect_replay out_dir output_var)
  execute_process(COMMAND ${CLI} replay ${ARGN} --out ${out_dir} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "replay ${ARGN} failed (${rc}): ${out}${err}")
  endif()
  foreach(f plans.csv timeseries.csv map.bt cells.ply stats.json)
    if(NOT EXISTS ${out_dir}/${f})
      message(FATAL_ERROR "replay ${ARGN} did not write ${f}")
    endif()
  endforeach()
  set(${output_var} "${out}${err}" PARENT_SCOPE)
endfunction()
