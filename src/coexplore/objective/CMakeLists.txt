# Layer objective: CSQMI, ROI-CSQMI and OAVI viewpoint scoring, and the paper's
# 2D numerical example (figures 3 and 4).
coexplore_layer(objective
  SOURCES params.cc beam.cc rays.cc evaluate.cc objectives.cc heatmap2d.cc
  DEPS coexplore_map coexplore_sensor TBB::tbb yaml-cpp fmt::fmt Eigen3::Eigen)
coexplore_layer_tests(objective
  SOURCES test/beam_test.cc test/oavi_test.cc test/objective_test.cc test/params_test.cc
          test/heatmap2d_test.cc test/clamp_test.cc)
