# Layer planning: forward-arc motion primitives, collision checking, the planner.
coexplore_layer(planning
  SOURCES motion_primitive.cc primitive_library.cc collision_checker.cc planner.cc planning_yaml.cc
  DEPS coexplore_objective coexplore_map coexplore_sensor Eigen3::Eigen fmt::fmt yaml-cpp)
coexplore_layer_tests(planning
  SOURCES test/motion_primitive_test.cc test/primitive_library_test.cc test/collision_checker_test.cc
          test/planner_test.cc test/planning_yaml_test.cc test/planner_objectives_test.cc)
