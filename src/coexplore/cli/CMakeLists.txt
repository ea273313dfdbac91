# The command-line tool: one executable, one file per subcommand.
add_executable(coexplore_cli main.cc figures.cc map_command.cc heatmap_command.cc trial_command.cc study_command.cc world_command.cc
               replay_command.cc)
set_target_properties(coexplore_cli PROPERTIES OUTPUT_NAME coexplore)
target_compile_options(coexplore_cli PRIVATE -Wall -Wextra)
target_link_libraries(coexplore_cli PRIVATE coexplore_experiments coexplore_engine coexplore_io CLI11::CLI11 spdlog::spdlog)
if(COEXPLORE_ROS)
  # `replay --bag` reads ROS 1 bags through the ROS layer (src/coexplore/ros).
  target_link_libraries(coexplore_cli PRIVATE coexplore_ros)
  target_compile_definitions(coexplore_cli PRIVATE COEXPLORE_HAVE_ROS=1)
endif()
# The example through the real command line (the README's main job) and its bad-input paths.
if(COEXPLORE_BUILD_TESTS)
  add_test(NAME coexplore_map_example_cli
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:coexplore_cli> -DSRC=${PROJECT_SOURCE_DIR}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/example_cli -P ${PROJECT_SOURCE_DIR}/examples/simple_scene/check_cli.cmake)
  set_tests_properties(coexplore_map_example_cli PROPERTIES LABELS cli)
  add_test(NAME coexplore_replay_example_cli
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:coexplore_cli> -DSRC=${PROJECT_SOURCE_DIR} -DROS=${COEXPLORE_ROS}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/replay_cli -P ${PROJECT_SOURCE_DIR}/examples/recorded_trial/check_replay.cmake)
  set_tests_properties(coexplore_replay_example_cli PROPERTIES LABELS cli)
  # Every subcommand on small inputs, the error contract, the injection, figures (test/cli_test.sh).
  foreach(section contract commands study figures)
    add_test(NAME coexplore_cli_${section}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/cli_test.sh $<TARGET_FILE:coexplore_cli> ${PROJECT_SOURCE_DIR}
                     ${CMAKE_CURRENT_BINARY_DIR}/cli_test_${section} ${section})
    set_tests_properties(coexplore_cli_${section} PROPERTIES LABELS cli)
  endforeach()
endif()
