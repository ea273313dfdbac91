# Layer io: file formats (point clouds, depth PNG, YAML poses, map config and
# observations) and the map writers (OctoMap .bt, PLY, JSON).
find_library(COEXPLORE_STB_LIBRARY stb REQUIRED)  # libstb-dev ships the stb_image implementation
coexplore_layer(io
  SOURCES ply.cc pcd.cc depth_png.cc pose_yaml.cc config.cc observation.cc map_writers.cc
  DEPS coexplore_map coexplore_base yaml-cpp nlohmann_json::nlohmann_json coexplore_octomap fmt::fmt)
target_include_directories(coexplore_io SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(coexplore_io PRIVATE ${COEXPLORE_STB_LIBRARY})
coexplore_layer_tests(io
  SOURCES test/point_cloud_test.cc test/depth_png_test.cc test/yaml_test.cc test/map_writers_test.cc)
if(TARGET coexplore_io_test)
  target_include_directories(coexplore_io_test SYSTEM PRIVATE ${STB_INCLUDE_DIR})
  target_link_libraries(coexplore_io_test PRIVATE ${COEXPLORE_STB_LIBRARY})
endif()
