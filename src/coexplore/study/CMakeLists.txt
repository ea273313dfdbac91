coexplore_layer(study
  SOURCES trial_record.cc study_plan.cc study_runner.cc aggregate.cc report.cc trial.cc study_config.cc study.cc
  DEPS coexplore_sim coexplore_planning coexplore_objective coexplore_io TBB::tbb spdlog::spdlog)
target_compile_definitions(coexplore_study PRIVATE COEXPLORE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
coexplore_layer_tests(study
  SOURCES test/study_runner_test.cc test/trial_test.cc test/study_config_test.cc)
