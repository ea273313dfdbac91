# Layer util: small pieces every other layer may use (no coexplore dependencies).
coexplore_layer(util SOURCES simd.cc)
coexplore_layer_tests(util SOURCES test/simd_test.cc)
