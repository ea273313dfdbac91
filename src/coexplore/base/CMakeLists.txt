# Layer base: what every other layer may use and that knows nothing of
# coexplore's concepts: the four-lane SIMD switch, strict YAML config reading
# with one error format, atomic output files, whole-file parsing helpers and
# named allocation failures.
coexplore_layer(base
  SOURCES simd.cc config_file.cc atomic_file.cc parse_util.cc allocation.cc
  DEPS Eigen3::Eigen yaml-cpp fmt::fmt)
coexplore_layer_tests(base SOURCES test/simd_test.cc test/atomic_file_test.cc test/config_file_test.cc
                            test/parse_util_test.cc test/allocation_test.cc)
