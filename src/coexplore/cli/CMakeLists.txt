# The command-line tool: one executable, one file per subcommand.
add_executable(coexplore_cli main.cc map_command.cc heatmap_command.cc trial_command.cc study_command.cc world_command.cc)
set_target_properties(coexplore_cli PROPERTIES OUTPUT_NAME coexplore)
target_compile_options(coexplore_cli PRIVATE -Wall -Wextra)
target_link_libraries(coexplore_cli PRIVATE coexplore_study coexplore_io CLI11::CLI11 spdlog::spdlog)
