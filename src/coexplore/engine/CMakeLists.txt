# Layer engine: the Explorer every client drives -- map, ROI, integrator,
# objective, planner and the committed motion behind one API.
coexplore_layer(engine
  SOURCES explorer_config.cc explorer.cc config_yaml.cc
  DEPS coexplore_planning coexplore_objective coexplore_io coexplore_map nlohmann_json::nlohmann_json fmt::fmt)
coexplore_layer_tests(engine SOURCES test/explorer_test.cc test/explorer_config_test.cc test/config_yaml_test.cc)
