# ctest driver: runs `coexplore map` on the example (the README's main job) and
# on bad inputs. Usage: cmake -DCLI=... -DSRC=<repo> -DWORK=<scratch dir> -P check_cli.cmake
set(scene ${SRC}/examples/simple_scene)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

# The main job.
execute_process(COMMAND ${CLI} map --config ${scene}/config.yaml --human ${scene}/human.yaml
                        --robot ${scene}/robot.yaml --out ${WORK}/map
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "example failed (${rc}): ${out}${err}")
endif()
foreach(f map.bt cells.ply stats.json)
  if(NOT EXISTS ${WORK}/map/${f})
    message(FATAL_ERROR "example did not write ${f}")
  endif()
endforeach()
file(READ ${WORK}/map/stats.json stats)
foreach(key unknown free occupied roi map_entropy_bits roi_entropy_bits)
  string(JSON v ERROR_VARIABLE jerr GET "${stats}" ${key})
  if(jerr)
    message(FATAL_ERROR "stats.json lacks ${key}")
  endif()
endforeach()
file(GLOB leftovers ${WORK}/map/.*)
if(leftovers)
  message(FATAL_ERROR "temporaries left behind: ${leftovers}")
endif()

# Bad input: one line `coexplore: error: ...` naming the problem, exit 1, no output.
function(expect_failure name needle)
  execute_process(COMMAND ${CLI} map ${ARGN} --out ${WORK}/${name}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(STRIP "${err}" err)
  if(NOT rc EQUAL 1)
    message(FATAL_ERROR "${name}: expected exit code 1, got ${rc}")
  endif()
  if(NOT err MATCHES "^coexplore: error: [^\n]*${needle}[^\n]*$")
    message(FATAL_ERROR "${name}: expected one error line containing '${needle}', got: ${err}")
  endif()
  if(EXISTS ${WORK}/${name})
    message(FATAL_ERROR "${name}: partial output written")
  endif()
endfunction()

file(READ ${scene}/config.yaml config)
file(READ ${scene}/human.yaml human)
string(REPLACE "resolution: 0.3" "resolution: 0" zero_res "${config}")
file(WRITE ${WORK}/zero_res.yaml "${zero_res}")
string(REPLACE "max: [10.5, 6.0, 3.9]" "max: [-2.0, 6.0, 3.9]" inverted "${config}")
file(WRITE ${WORK}/inverted.yaml "${inverted}")
file(WRITE ${WORK}/unknown_key.yaml "${config}  max_rnage: 4\n")
string(REPLACE "orientation: [1.0, 0.0, 0.0, 0.0]" "orientation: [0, 0, 0, 0]" zero_q "${human}")
string(REPLACE "human_cloud.ply" "${scene}/human_cloud.ply" zero_q "${zero_q}")
file(WRITE ${WORK}/zero_q.yaml "${zero_q}")
string(REPLACE "human_cloud.ply" "broken.ply" broken "${human}")
file(WRITE ${WORK}/broken_human.yaml "${broken}")
file(WRITE ${WORK}/broken.ply "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n")

string(REPLACE "max_range: 5.0" "max_range: far" wrong_type "${config}")
file(WRITE ${WORK}/wrong_type.yaml "${wrong_type}")
string(REPLACE "camera: d455\n  min_range: 0.1\n  max_range: 5.0" "camera: [d455]\n  min_range: 0.1\n  max_range: 5.0"
       camera_list "${config}")
file(WRITE ${WORK}/camera_list.yaml "${camera_list}")
string(REPLACE "max: [10.5, 6.0, 3.9]" "max: [10.5, 6.0, 3.9" syntax "${config}")
file(WRITE ${WORK}/syntax.yaml "${syntax}")

# Every config mistake reads FILE:LINE: section.key: problem.
set(ok_config --config ${scene}/config.yaml)
set(ok_human --human ${scene}/human.yaml)
expect_failure(missing_config "nothere.yaml: no such file" --config ${WORK}/nothere.yaml ${ok_human})
expect_failure(zero_res "zero_res.yaml:6: grid.resolution: must be a positive number, got 0"
               --config ${WORK}/zero_res.yaml ${ok_human})
expect_failure(inverted "inverted.yaml:3: grid: min -1.5 must be below max -2 on axis x"
               --config ${WORK}/inverted.yaml ${ok_human})
expect_failure(unknown_key "unknown_key.yaml:22: robot.max_rnage: unknown key"
               --config ${WORK}/unknown_key.yaml ${ok_human})
expect_failure(wrong_type "wrong_type.yaml:18: robot.max_range: expected a number, got 'far'"
               --config ${WORK}/wrong_type.yaml ${ok_human})
expect_failure(camera_list "camera_list.yaml:16: robot.camera: expected a camera model"
               --config ${WORK}/camera_list.yaml ${ok_human})
expect_failure(syntax "syntax.yaml:[0-9]+: YAML syntax error: " --config ${WORK}/syntax.yaml ${ok_human})
expect_failure(zero_q "zero_q.yaml:5: pose.orientation: quaternion .* has zero norm"
               ${ok_config} --human ${WORK}/zero_q.yaml)
expect_failure(truncated "broken.ply: truncated" ${ok_config} --human ${WORK}/broken_human.yaml)
expect_failure(role "given as the human observation" ${ok_config} --human ${scene}/robot.yaml)
message(STATUS "coexplore map: example and bad-input checks passed")
