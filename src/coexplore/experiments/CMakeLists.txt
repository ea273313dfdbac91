# Layer experiments: what drives the engine and writes results -- the simulated
# trial, the study (runner, aggregation, report), the paper's 2D example and
# the `coexplore map` job.
coexplore_layer(experiments
  SOURCES map_fusion.cc heatmap2d.cc trial_record.cc study_plan.cc study_runner.cc aggregate.cc claims.cc
          claim_rules.cc report.cc trial_metrics.cc trial.cc study_config.cc study.cc human_views.cc
          trial_recording.cc replay.cc replay_run.cc
  DEPS coexplore_engine coexplore_sim coexplore_planning coexplore_objective coexplore_io TBB::tbb spdlog::spdlog)
coexplore_layer_tests(experiments
  SOURCES test/study_runner_test.cc test/trial_test.cc test/study_config_test.cc test/heatmap2d_test.cc
          test/example_test.cc test/committed_trials_test.cc test/trial_metrics_test.cc test/report_test.cc
          test/replay_test.cc test/replay_schedule_test.cc test/recording_test.cc test/human_views_test.cc test/study_test.cc)
