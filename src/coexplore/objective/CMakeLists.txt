# Layer objective: CSQMI, ROI-CSQMI and OAVI viewpoint scoring.
coexplore_layer(objective
  SOURCES params.cc beam.cc ray_pattern.cc evaluate.cc objectives.cc
  DEPS coexplore_map coexplore_sensor coexplore_base TBB::tbb yaml-cpp fmt::fmt Eigen3::Eigen)
coexplore_layer_tests(objective
  SOURCES test/beam_test.cc test/oavi_test.cc test/objective_test.cc test/params_test.cc test/clamp_test.cc)
