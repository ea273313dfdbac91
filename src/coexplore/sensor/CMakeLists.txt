coexplore_layer(sensor
  SOURCES depth_camera.cc
  DEPS coexplore_base Eigen3::Eigen fmt::fmt)
coexplore_layer_tests(sensor SOURCES test/depth_camera_test.cc)
