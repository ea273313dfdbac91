#include <gtest/gtest.h>
#include <stb_image.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "coexplore/base/atomic_file.h"
#include "coexplore/sensor/frames.h"
#include "coexplore/sim/mesh_io.h"
#include "coexplore/sim/top_down.h"
#include "coexplore/sim/world.h"

namespace coexplore {
namespace {

namespace fs = std::filesystem;

class WorldFile : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    dir_ = fs::temp_directory_path() / ("coexplore_sim_test_" + std::to_string(rd()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& name, const std::string& text) { std::ofstream(dir_ / name) << text; }
  // A 10 x 8 x 3 m room with a 2 x 0.5 x 2 m block, as OBJ.
  void write_room_obj(const std::string& name) {
    TriangleMesh m;
    m.add_box(Eigen::AlignedBox3f(Eigen::Vector3f(0.1f, 0.1f, 0.1f), Eigen::Vector3f(9.9f, 7.9f, 2.9f)), true);
    m.add_box(Eigen::AlignedBox3f(Eigen::Vector3f(4, 4, 0.1f), Eigen::Vector3f(6, 4.5f, 2.1f)), false);
    std::ofstream f(dir_ / name);
    for (const auto& v : m.vertices) f << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
    for (const auto& t : m.triangles) f << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  }
  std::string yaml(const std::string& mesh, const std::string& human, const std::string& extra = "") {
    return "mesh: " + mesh + "\nbox: {min: [0, 0, 0], max: [10, 8, 3]}\nresolution: 0.2\nhuman:\n" + human +
           extra;
  }
  template <class E>
  std::string error_of(const std::string& path) {
    try {
      load_world(path);
    } catch (const std::exception& e) {
      if (std::is_same_v<E, std::exception> || dynamic_cast<const E*>(&e) != nullptr) return e.what();
      return std::string("wrong type: ") + e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

TEST_F(WorldFile, LoadsAnObjNamedByAYaml) {
  write_room_obj("room.obj");
  write("room.yaml", yaml("room.obj", "  position: [5, 2, 1.6]\n  yaw: 1.5707963267948966\n"));
  const World w = load_world((dir_ / "room.yaml").string());
  EXPECT_EQ(w.name, "room");
  EXPECT_EQ(w.mesh.triangles.size(), 24u);
  EXPECT_DOUBLE_EQ(w.resolution, 0.2);
  EXPECT_NEAR(w.human_yaw(), M_PI / 2, 1e-12);
  EXPECT_TRUE(w.human_pose.isApprox(camera_pose_from_yaw({5, 2, 1.6}, M_PI / 2)));
  EXPECT_NEAR(w.start_height, 1.6, 1e-12);
  // The block is 2 m ahead of the human: a ray along the optical axis hits it.
  const RayScene scene(w.mesh);
  EXPECT_NEAR(scene.cast(w.human_position().cast<float>(), w.human_pose.linear().col(2).cast<float>()), 2.0f,
              1e-5f);
  // A quaternion (body frame, w x y z) gives the same pose as the yaw.
  const double s = std::sin(M_PI / 4), c = std::cos(M_PI / 4);
  write("room_q.yaml", yaml("room.obj", "  position: [5, 2, 1.6]\n  quaternion: [" + std::to_string(c) +
                                            ", 0, 0, " + std::to_string(s) + "]\n"));
  EXPECT_TRUE(load_world((dir_ / "room_q.yaml").string()).human_pose.isApprox(w.human_pose, 1e-5));
}

TEST_F(WorldFile, StlAndPlyWorkToo) {
  TriangleMesh m;
  m.add_box(Eigen::AlignedBox3f(Eigen::Vector3f(0.1f, 0.1f, 0.1f), Eigen::Vector3f(9.9f, 7.9f, 2.9f)), true);
  write_file_atomic(dir_ / "room.ply", mesh_to_ply(m));
  write("ply.yaml", yaml("room.ply", "  position: [5, 2, 1.6]\n  yaw: 0\n"));
  const World w = load_world((dir_ / "ply.yaml").string());
  EXPECT_EQ(w.mesh.triangles.size(), 12u);
  EXPECT_EQ(w.mesh.bounds().min(), m.bounds().min());
  std::ofstream stl(dir_ / "tri.stl");
  stl << "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 1\nvertex 1 0 1\nvertex 0 1 1\nendloop\nendfacet\n"
         "endsolid t\n";
  stl.close();
  EXPECT_EQ(load_mesh(dir_ / "tri.stl").triangles.size(), 1u);
}

TEST_F(WorldFile, ErrorsNameTheProblem) {
  write_room_obj("room.obj");
  const std::string pose = "  position: [5, 2, 1.6]\n  yaw: 0\n";
  write("missing.yaml", yaml("nowhere.obj", pose));
  EXPECT_EQ(error_of<std::invalid_argument>((dir_ / "missing.yaml").string()),
            (dir_ / "missing.yaml").string() + ":1: mesh: mesh file '" + (dir_ / "nowhere.obj").string() +
                "' does not exist");
  write("empty.obj", "v 0 0 0\nv 1 0 0\n");
  write("empty.yaml", yaml("empty.obj", pose));
  const std::string empty = error_of<std::exception>((dir_ / "empty.yaml").string());
  EXPECT_NE(empty.find("empty.obj"), std::string::npos) << empty;
  write("garbage.obj", "this is not a mesh\x01\x02\n");
  write("garbage.yaml", yaml("garbage.obj", pose));
  EXPECT_NE(error_of<std::exception>((dir_ / "garbage.yaml").string()).find("garbage.obj"), std::string::npos);
  const std::string outside_yaml = (dir_ / "outside.yaml").string();
  write("outside.yaml", yaml("room.obj", "  position: [50, 2, 1.6]\n  yaw: 0\n"));
  EXPECT_EQ(error_of<std::invalid_argument>(outside_yaml),
            outside_yaml + ":5: human.position: (50, 2, 1.6) lies outside the map box (0, 0, 0) - (10, 8, 3)");
  write("typo.yaml", yaml("room.obj", pose, "resolutoin: 0.3\n"));
  EXPECT_EQ(error_of<std::invalid_argument>((dir_ / "typo.yaml").string()),
            (dir_ / "typo.yaml").string() + ":7: resolutoin: unknown key (allowed: name, description, mesh, mesh_scale, "
            "box, resolution, human, human_range, human_fov_fraction)");
  write("both.yaml", yaml("room.obj", pose + "  quaternion: [1, 0, 0, 0]\n"));
  EXPECT_EQ(error_of<std::invalid_argument>((dir_ / "both.yaml").string()),
            (dir_ / "both.yaml").string() + ":4: human: give yaw or quaternion, not both");
  write("nobox.yaml", "mesh: room.obj\nhuman: {position: [1, 1, 1]}\n");
  EXPECT_EQ(error_of<std::invalid_argument>((dir_ / "nobox.yaml").string()),
            (dir_ / "nobox.yaml").string() + ": box.min: missing (required)");
  // yaml-cpp's own errors come out in the same format, naming file and key.
  write("name.yaml", "name: {a: 1}\nmesh: room.obj\n");
  EXPECT_EQ(error_of<std::invalid_argument>((dir_ / "name.yaml").string()),
            (dir_ / "name.yaml").string() + ":1: name: expected a string, got a map");
  write("list.yaml", "mesh: [a, b]\n");
  EXPECT_EQ(error_of<std::invalid_argument>((dir_ / "list.yaml").string()),
            (dir_ / "list.yaml").string() + ":1: mesh: expected a string, got a list");
  // A map box too large for memory, before the mesh is read.
  write("huge.yaml", "mesh: room.obj\nbox: {min: [0, 0, 0], max: [1000000, 1000000, 10]}\nresolution: 0.01\n");
  EXPECT_EQ(error_of<std::invalid_argument>((dir_ / "huge.yaml").string()),
            (dir_ / "huge.yaml").string() + ":3: resolution: grid of 100000000 x 100000000 x 1000 cells of 0.01 m "
            "has 1e+19 cells (9e+10 GB), more than the limit of 2^31");
  write("bad.yaml", "mesh: [unclosed\n");
  EXPECT_EQ(error_of<std::invalid_argument>((dir_ / "bad.yaml").string()),
            (dir_ / "bad.yaml").string() + ":1: YAML syntax error: end of sequence flow not found");
  EXPECT_EQ(error_of<std::invalid_argument>((dir_ / "absent.yaml").string()),
            (dir_ / "absent.yaml").string() + ": no such file");
  for (const char* f : {"missing", "empty", "garbage", "outside", "typo", "both", "nobox", "name", "list", "huge", "bad"}) {
    EXPECT_EQ(error_of<std::exception>((dir_ / (std::string(f) + ".yaml")).string()).find('\n'), std::string::npos)
        << f;
  }
}

TEST_F(WorldFile, WritesPlyAndPicture) {
  const World w = load_world("single_wall");
  write_world_files(w, dir_ / "out");
  // The PLY round-trips through Assimp.
  const TriangleMesh back = load_mesh(dir_ / "out" / "world.ply");
  EXPECT_EQ(back.triangles.size(), w.mesh.triangles.size());
  int width = 0, height = 0, ch = 0;
  unsigned char* px = stbi_load((dir_ / "out" / "world.png").string().c_str(), &width, &height, &ch, 3);
  ASSERT_NE(px, nullptr);
  EXPECT_EQ(width, 800);
  EXPECT_EQ(height, 800);
  stbi_image_free(px);
  for (const auto& e : fs::directory_iterator(dir_ / "out")) {
    EXPECT_EQ(e.path().filename().string().rfind(".", 0), std::string::npos) << "temporary left behind";
  }
  // The picture's slice shows the ROI partly hidden behind the wall.
  TopDownStats st;
  const RayScene scene(w.mesh);
  render_top_down(w, scene, 10.0, &st);
  EXPECT_GT(st.roi_pixels, 0);
  EXPECT_GT(st.roi_occluded_pixels, st.roi_pixels / 2);
  EXPECT_LT(st.roi_occluded_pixels, st.roi_pixels);
}

}  // namespace
}  // namespace coexplore
