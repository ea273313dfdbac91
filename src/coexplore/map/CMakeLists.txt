coexplore_layer(map
  SOURCES grid_geometry.cc occupancy_grid.cc occupancy_model.cc grid_walk.cc ray_caster.cc scan_integrator.cc
          roi_frustum.cc
  DEPS coexplore_sensor coexplore_base Eigen3::Eigen fmt::fmt)
coexplore_layer_tests(map
  SOURCES test/voxel_traversal_test.cc test/grid_walk_test.cc test/occupancy_grid_test.cc test/scan_integrator_test.cc
          test/scan_integrator_equality_test.cc
          test/roi_frustum_test.cc test/octomap_agreement_test.cc
  DEPS coexplore_octomap)
