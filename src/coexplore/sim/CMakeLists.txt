# Layer sim: ground-truth worlds (meshes), Embree ray casting, simulated cameras.
coexplore_layer(sim
  SOURCES triangle_mesh.cc ray_scene.cc simulated_camera.cc cave.cc mesh_io.cc world.cc builtin_worlds.cc
          top_down.cc human_path.cc
  DEPS coexplore_io coexplore_map embree assimp::assimp yaml-cpp coexplore::stb TBB::tbb Eigen3::Eigen fmt::fmt)
coexplore_layer_tests(sim
  SOURCES test/ray_scene_test.cc test/simulated_camera_test.cc test/world_test.cc test/world_file_test.cc
          test/human_path_test.cc)
# Ray-casting throughput (rays/s per thread for each batch mode); not a test.
add_executable(coexplore_sim_raybench tools/raybench.cc)
target_compile_options(coexplore_sim_raybench PRIVATE -Wall -Wextra)
target_link_libraries(coexplore_sim_raybench PRIVATE coexplore_sim)
