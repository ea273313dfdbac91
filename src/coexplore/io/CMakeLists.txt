# Layer io: file formats (point clouds, depth PNG, YAML poses/config/observations,
# OctoMap/PLY/JSON writers), atomic output files, and the map-fusion job.
find_library(COEXPLORE_STB_LIBRARY stb REQUIRED)  # libstb-dev ships the stb_image implementation
coexplore_layer(io
  SOURCES atomic_file.cc parse_util.cc ply.cc pcd.cc depth_png.cc yaml_util.cc pose_yaml.cc
          config.cc observation.cc map_writers.cc map_fusion.cc
  DEPS coexplore_map yaml-cpp nlohmann_json::nlohmann_json coexplore_octomap fmt::fmt)
target_include_directories(coexplore_io SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(coexplore_io PRIVATE ${COEXPLORE_STB_LIBRARY})
coexplore_layer_tests(io
  SOURCES test/atomic_file_test.cc test/point_cloud_test.cc test/depth_png_test.cc test/yaml_test.cc
          test/map_writers_test.cc test/example_test.cc)
if(TARGET coexplore_io_test)
  target_include_directories(coexplore_io_test SYSTEM PRIVATE ${STB_INCLUDE_DIR})
  target_link_libraries(coexplore_io_test PRIVATE ${COEXPLORE_STB_LIBRARY})
endif()
# The example through the real command line (the README's main job) and its bad-input paths.
if(COEXPLORE_BUILD_TESTS)
  add_test(NAME coexplore_map_example_cli
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:coexplore_cli> -DSRC=${PROJECT_SOURCE_DIR}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/example_cli -P ${PROJECT_SOURCE_DIR}/examples/simple_scene/check_cli.cmake)
  set_tests_properties(coexplore_map_example_cli PROPERTIES LABELS io)
endif()
