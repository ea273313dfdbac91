# Layer io: file formats (point clouds, depth PNG, YAML poses, map config and
# observations) and the map writers (OctoMap .bt, PLY, JSON).
coexplore_layer(io
  SOURCES ply.cc pcd.cc depth_png.cc pose_yaml.cc config.cc observation.cc map_writers.cc pose_stream.cc sequence.cc
  DEPS coexplore_map coexplore_base yaml-cpp nlohmann_json::nlohmann_json coexplore_octomap fmt::fmt)
target_link_libraries(coexplore_io PRIVATE coexplore::stb ZLIB::ZLIB)  # stb_image reads depth PNGs, zlib deflates them
coexplore_layer_tests(io
  SOURCES test/point_cloud_test.cc test/depth_png_test.cc test/yaml_test.cc test/map_writers_test.cc
          test/pose_stream_test.cc test/sequence_test.cc)
if(TARGET coexplore_io_test)
  target_link_libraries(coexplore_io_test PRIVATE coexplore::stb)
endif()
