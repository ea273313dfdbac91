include(GNUInstallDirs)
# coexplore_layer(NAME SOURCES ... DEPS ...): one static library per layer,
# so that the dependency direction between layers is enforced by the linker.
# Each layer is installed and exported as coexplore::<name> (cmake/Install.cmake);
# the same name is an alias in the build tree. The headers are included as
# "coexplore/<layer>/x.h" from src/ here and from <prefix>/include once installed.
function(coexplore_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;DEPS" ${ARGN})
  add_library(coexplore_${name} STATIC ${L_SOURCES})
  add_library(coexplore::${name} ALIAS coexplore_${name})
  set_target_properties(coexplore_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(coexplore_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(coexplore_${name} PUBLIC cxx_std_20)
  # No fused multiply-add contraction: results must not depend on -march or on
  # the CPU (util/simd.h; GCC contracts by default wherever FMA is available).
  target_compile_options(coexplore_${name} PRIVATE -Wall -Wextra -ffp-contract=off)
  target_link_libraries(coexplore_${name} PUBLIC ${L_DEPS})
  install(TARGETS coexplore_${name} EXPORT coexploreTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  set_property(GLOBAL APPEND PROPERTY COEXPLORE_LAYERS coexplore_${name})
endfunction()

# coexplore_layer_tests(NAME SOURCES ... DEPS ...): one GoogleTest executable
# per layer, registered with ctest. COEXPLORE_TEST_DATA points at the repo.
function(coexplore_layer_tests name)
  if(NOT COEXPLORE_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(coexplore_${name}_test ${T_SOURCES})
  target_compile_options(coexplore_${name}_test PRIVATE -Wall -Wextra)
  target_compile_definitions(coexplore_${name}_test PRIVATE
    COEXPLORE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(coexplore_${name}_test PRIVATE coexplore_${name} ${T_DEPS}
    GTest::gtest GTest::gtest_main)
  gtest_discover_tests(coexplore_${name}_test DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS ${name})
endfunction()
