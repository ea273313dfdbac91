# Fuzzing the readers. With COEXPLORE_FUZZ (clang): one libFuzzer binary per
# target of targets.cc, the readers compiled from their sources with
# -fsanitize=fuzzer-no-link,address,undefined (only the layers they need: the
# map's ray walks are GCC-only code). Otherwise: the replay test, which runs the
# committed regression inputs and seeds through the same targets.
# The bag target: the ROS layer's bag structure check needs only rosbag's lz4
# and libbz2 (no ROS C++), so it is fuzzed wherever those are installed.
find_library(COEXPLORE_ROSLZ4_LIBRARY roslz4)
find_path(COEXPLORE_ROSLZ4_INCLUDE roslz4/lz4s.h)
find_package(BZip2 QUIET)
set(fuzz_bag_sources)
if(COEXPLORE_ROSLZ4_LIBRARY AND COEXPLORE_ROSLZ4_INCLUDE AND BZip2_FOUND)
  set(fuzz_bag_sources ${PROJECT_SOURCE_DIR}/src/coexplore/ros/bag_check.cc)
endif()
function(coexplore_fuzz_add_bag target)
  if(fuzz_bag_sources)
    target_sources(${target} PRIVATE ${fuzz_bag_sources})
    target_compile_definitions(${target} PUBLIC COEXPLORE_FUZZ_BAG)
    target_include_directories(${target} SYSTEM PRIVATE ${COEXPLORE_ROSLZ4_INCLUDE})
    target_link_libraries(${target} PUBLIC ${COEXPLORE_ROSLZ4_LIBRARY} BZip2::BZip2)
  endif()
endfunction()

if(COEXPLORE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "COEXPLORE_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-16)")
  endif()
  set(src ${PROJECT_SOURCE_DIR}/src/coexplore)
  set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  # base and sensor whole, as every layer above them uses them: a source added
  # to either is compiled here too. Of map, io and sim only what the readers need.
  file(GLOB fuzz_whole_layers CONFIGURE_DEPENDS ${src}/base/*.cc ${src}/sensor/*.cc)
  add_library(coexplore_fuzz_readers STATIC targets.cc ${fuzz_whole_layers}
    ${src}/map/grid_geometry.cc ${src}/map/occupancy_model.cc
    ${src}/io/ply.cc ${src}/io/pcd.cc ${src}/io/depth_png.cc ${src}/io/observation.cc ${src}/io/pose_yaml.cc
    ${src}/io/config.cc ${src}/io/sequence.cc ${src}/io/pose_stream.cc
    ${src}/sim/world.cc ${src}/sim/mesh_io.cc ${src}/sim/triangle_mesh.cc ${src}/sim/builtin_worlds.cc
    ${src}/sim/cave.cc ${src}/sim/ray_scene.cc)
  target_include_directories(coexplore_fuzz_readers PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_compile_features(coexplore_fuzz_readers PUBLIC cxx_std_20)
  target_compile_options(coexplore_fuzz_readers PUBLIC -fsanitize=fuzzer-no-link ${sanitizers} -ffp-contract=off)
  target_link_libraries(coexplore_fuzz_readers PUBLIC Eigen3::Eigen yaml-cpp fmt::fmt nlohmann_json::nlohmann_json
                        coexplore::stb ZLIB::ZLIB assimp::assimp embree TBB::tbb)
  coexplore_fuzz_add_bag(coexplore_fuzz_readers)
  set(names ply pcd depth_png observation pose config world obj depth_list groundtruth camera)
  if(fuzz_bag_sources)
    list(APPEND names bag)
  endif()
  foreach(name ${names})
    add_executable(fuzz_${name} fuzz_main.cc)
    target_compile_definitions(fuzz_${name} PRIVATE COEXPLORE_FUZZ_TARGET="${name}")
    target_link_libraries(fuzz_${name} PRIVATE coexplore_fuzz_readers)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${sanitizers})
  endforeach()
elseif(COEXPLORE_BUILD_TESTS)
  add_executable(coexplore_fuzz_replay_test replay_test.cc targets.cc)
  target_compile_options(coexplore_fuzz_replay_test PRIVATE -Wall -Wextra)
  target_compile_definitions(coexplore_fuzz_replay_test PRIVATE COEXPLORE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(coexplore_fuzz_replay_test PRIVATE coexplore_sim coexplore_io GTest::gtest GTest::gtest_main)
  coexplore_fuzz_add_bag(coexplore_fuzz_replay_test)
  gtest_discover_tests(coexplore_fuzz_replay_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS fuzz)
endif()
