# ctest driver (ROS builds): `coexplore replay --bag` through the real command
# line. A bag of a lockstep run replays to the live engine's map (map.bt byte
# for byte) with every output; a topic the bag lacks, a file that is no bag or
# is cut short, and images without transforms fail with one line and no output.
# Usage: cmake -DCLI=... -DWRITER=... -DCONFIG=<sim.yaml> -DSRC=<repo> -DWORK=<dir> -P check_replay_bag.cmake
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
# Full-size 32FC1 images (1.6 MB each): 2 s of frames, and 0.2 s without transforms.
foreach(run run no_tf)
  set(extra 2)
  if(run STREQUAL "no_tf")
    set(extra 0.2 no-tf)
  endif()
  execute_process(COMMAND ${WRITER} ${CONFIG} ${WORK}/${run}.bag ${WORK}/live_${run} ${extra}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "writing ${run}.bag failed (${rc}): ${err}")
  endif()
endforeach()

include(${SRC}/examples/cli_checks.cmake)
expect_replay(${WORK}/replay out --config ${CONFIG} --bag ${WORK}/run.bag)
file(SHA256 ${WORK}/replay/map.bt got)
file(SHA256 ${WORK}/live_run/map.bt want)
if(NOT got STREQUAL want)
  message(FATAL_ERROR "the replayed map differs from the live run's")
endif()
if(NOT out MATCHES "robot frames 20 fused of 20")
  message(FATAL_ERROR "replay --bag summary: ${out}")
endif()

expect_cli_failure(replay topic "run.bag: no messages on /nope/depth \\(the bag holds: /human/camera_info"
                   --config ${CONFIG} --bag ${WORK}/run.bag --robot-topic nope/depth)
expect_cli_failure(replay no_tf "no_tf.bag:/human/depth: none of its 1 frames has a transform from 'map'"
                   --config ${CONFIG} --bag ${WORK}/no_tf.bag)
file(WRITE ${WORK}/not.bag "hello")
expect_cli_failure(replay not_a_bag "not.bag: not a ROS 1 bag of format 2.0" --config ${CONFIG} --bag ${WORK}/not.bag)
file(SIZE ${WORK}/run.bag size)
math(EXPR half "${size} / 2")
execute_process(COMMAND head -c ${half} ${WORK}/run.bag OUTPUT_FILE ${WORK}/cut.bag)
expect_cli_failure(replay cut "cut.bag: " --config ${CONFIG} --bag ${WORK}/cut.bag)
expect_cli_failure(replay both "excludes" --config ${CONFIG} --bag ${WORK}/run.bag --human ${WORK})
file(REMOVE ${WORK}/run.bag ${WORK}/no_tf.bag ${WORK}/cut.bag)  # 35 MB
