# ctest driver: replays the recorded example through the real command line
# (it must choose what the trial chose) and checks the bad-input paths.
# Usage: cmake -DCLI=... -DSRC=<repo> -DWORK=<scratch dir> [-DROS=ON] -P check_replay.cmake
set(rec ${SRC}/examples/recorded_trial/recording)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

include(${SRC}/examples/cli_checks.cmake)
expect_replay(${WORK}/replay log --config ${rec}/config.yaml --human ${rec}/human --robot ${rec}/robot)
# Every column but plan_ms (wall clock) as the recorded trial's plans.csv.
function(without_plan_ms file var)
  file(READ ${file} text)
  string(REGEX REPLACE ",[^,\n]*\n" "\n" text "${text}")
  set(${var} "${text}" PARENT_SCOPE)
endfunction()
without_plan_ms(${WORK}/replay/plans.csv got)
without_plan_ms(${SRC}/examples/recorded_trial/expected_plans.csv want)
if(NOT got STREQUAL want OR NOT got MATCHES "^t,x,y,z,yaw,chosen,outcome,score\n")
  message(FATAL_ERROR "the replay chose otherwise than the recorded trial:\n${got}\nexpected:\n${want}")
endif()

# Bad input: one line `coexplore: error: ...` naming the problem, exit 1, no output.

expect_cli_failure(replay no_human "not a sequence folder" --config ${rec}/config.yaml --human ${WORK}/nowhere --robot ${rec}/robot)
expect_cli_failure(replay bad_objective "unknown objective" --config ${rec}/config.yaml --human ${rec}/human --robot ${rec}/robot
               --objective best)
file(READ ${rec}/config.yaml config)
file(WRITE ${WORK}/typo.yaml "${config}  max_pose_gp: 1\n")
expect_cli_failure(replay typo "replay.max_pose_gp: unknown key" --config ${WORK}/typo.yaml --human ${rec}/human
               --robot ${rec}/robot)
# A robot sequence whose poses go back in time on line 3.
file(COPY ${rec}/robot/ DESTINATION ${WORK}/unsorted_robot)
file(WRITE ${WORK}/unsorted_robot/groundtruth.txt "# t tx ty tz qx qy qz qw\n0.5 0 0 1 0 0 0 1\n0.2 0 0 1 0 0 0 1\n")
expect_cli_failure(replay unsorted "groundtruth.txt:3: time stamp 0.2 is not later" --config ${rec}/config.yaml --human ${rec}/human
               --robot ${WORK}/unsorted_robot)
# A build without the ROS layer says so for --bag (ROS builds test --bag in ros/test).
if(NOT ROS)
  file(WRITE ${WORK}/run.bag "x")
  expect_cli_failure(replay no_ros "--bag needs the ROS layer, and this build has none" --config ${rec}/config.yaml
                 --bag ${WORK}/run.bag)
endif()
expect_cli_failure(replay no_robot "give --human and --robot" --config ${rec}/config.yaml --human ${rec}/human)
file(WRITE ${WORK}/a_file "x")
execute_process(COMMAND ${CLI} replay --config ${rec}/config.yaml --human ${rec}/human --robot ${rec}/robot
                        --out ${WORK}/a_file RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "a_file: exists and is not a directory")
  message(FATAL_ERROR "an output path that is a file: ${rc} ${err}")
endif()

# The default trial config (robot_extra_downsample 4) records too: the trial
# then integrates every robot pixel the camera keeps, and replay repeats it.
execute_process(COMMAND ${CLI} trial --env two_walls --objective oavi --seed 3 --duration 2 --out ${WORK}/trial_default
                        --record ${WORK}/rec_default
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT "${out}${err}" MATCHES "robot_extra_downsample 4 -> 1"
   OR NOT "${out}${err}" MATCHES "the recorded run is its own run")
  message(FATAL_ERROR "trial --record with the default config (${rc}): ${out}${err}")
endif()
expect_replay(${WORK}/replay_default log --config ${WORK}/rec_default/config.yaml --human ${WORK}/rec_default/human
              --robot ${WORK}/rec_default/robot)
without_plan_ms(${WORK}/replay_default/plans.csv got)
without_plan_ms(${WORK}/trial_default/plans.csv want)
if(NOT got STREQUAL want)
  message(FATAL_ERROR "the replay chose otherwise than the default-config trial:\n${got}\nexpected:\n${want}")
endif()
