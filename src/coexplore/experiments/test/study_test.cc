// The whole study on a user's own world, from a folder outside the repository:
// keyed by the world's name in the trial folders, summaries and report alike;
// and a study that fails validation writes nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "coexplore/base/atomic_file.h"
#include "coexplore/base/test/test_util.h"
#include "coexplore/experiments/study.h"
#include "coexplore/sim/mesh_io.h"

namespace coexplore {
namespace {
namespace fs = std::filesystem;
using testing::TempDir;
using testing::read_text;
using testing::write_text;

// A 10 x 8 x 3 m room with a 2 x 0.5 x 2 m block 2 m in front of the human.
void write_room(const TempDir& dir, const std::string& yaml_name, const std::string& world_name) {
  TriangleMesh m;
  m.add_box(Eigen::AlignedBox3f(Eigen::Vector3f(0.1f, 0.1f, 0.1f), Eigen::Vector3f(9.9f, 7.9f, 2.9f)), true);
  m.add_box(Eigen::AlignedBox3f(Eigen::Vector3f(4, 4, 0.1f), Eigen::Vector3f(6, 4.5f, 2.1f)), false);
  write_file_atomic(dir / "room.ply", mesh_to_ply(m));
  write_text(dir / yaml_name, (world_name.empty() ? "" : "name: " + world_name + "\n") +
                                  "mesh: room.ply\nbox: {min: [0, 0, 0], max: [10, 8, 3]}\nresolution: 0.3\n"
                                  "human: {position: [5, 2, 1.6], yaw: 1.5707963267948966}\nhuman_range: 6\n");
}

TEST(CustomWorldStudy, RunsThroughTheReportKeyedByTheWorldsName) {
  TempDir worlds, out;
  write_room(worlds, "room.yaml", "my_room");
  // Relative to the config's folder, whatever the working directory.
  write_text(worlds / "study.yaml",
             "study: {environments: [room.yaml], objectives: [csqmi, roi_csqmi, oavi], seeds: 1, duration_s: 4}\n");
  const StudyConfig cfg = load_study_config(worlds / "study.yaml");
  ASSERT_EQ(cfg.plan.environments, std::vector<std::string>{"my_room"});
  EXPECT_EQ(cfg.world_source("my_room"), (worlds / "room.yaml").string());
  StudyRunOptions opt;
  opt.jobs = 2;
  opt.progress = false;
  const StudyRunReport r = run_study(cfg, out / "study", opt);
  EXPECT_EQ(r.ran, 3u);
  for (const char* o : {"csqmi", "roi_csqmi", "oavi"}) {
    const auto s = read_finished_trial(out / "study/trials/my_room" / o / "seed_000");
    ASSERT_TRUE(s) << o;
    EXPECT_EQ(s->env, "my_room");
    EXPECT_EQ(s->collisions, 0);
  }
  const std::string report = read_text(out / "study/report.md");
  EXPECT_NE(report.find("3 of 3 trials finished"), std::string::npos) << report.substr(0, 300);
  EXPECT_NE(report.find("### my_room"), std::string::npos);
  EXPECT_EQ(report.find("| oavi | 0 |"), std::string::npos) << "a group without trials";
  EXPECT_NE(report.find("| oavi | 1 |"), std::string::npos);
  // trials.csv: a header and one row per trial, each of the world.
  std::ifstream csv(out / "study/trials.csv");
  std::string line;
  std::getline(csv, line);
  int rows = 0;
  while (std::getline(csv, line)) rows += line.rfind("my_room,", 0) == 0;
  EXPECT_EQ(rows, 3);
  // Resumed, nothing runs again.
  EXPECT_EQ(run_study(cfg, out / "study", opt).already_done, 3u);
  // Its fingerprint covers the world's content: an edited world is another study.
  write_text(worlds / "room.yaml", read_text(worlds / "room.yaml") + "human_fov_fraction: 0.3\n");
  EXPECT_THROW(run_study(load_study_config(worlds / "study.yaml"), out / "study", opt), std::invalid_argument);
}

TEST(CustomWorldStudy, AStudyThatCannotRunWritesNothing) {
  TempDir worlds, out;
  write_text(worlds / "unknown.yaml", "study: {environments: [nowhere], objectives: [oavi], seeds: 1, duration_s: 2}\n");
  EXPECT_THROW(load_study_config(worlds / "unknown.yaml"), std::invalid_argument);
  // The world YAML exists but its mesh does not: found when the worlds are
  // built, before study.json is written; fixed, the same --out is then usable.
  write_text(worlds / "broken.yaml", "mesh: none.ply\nbox: {min: [0, 0, 0], max: [10, 8, 3]}\n"
                                     "human: {position: [5, 2, 1.6], yaw: 0}\n");
  write_text(worlds / "study.yaml", "study: {environments: [broken.yaml], objectives: [oavi], seeds: 1, duration_s: 2}\n");
  StudyRunOptions opt;
  opt.progress = false;
  testing::expect_error<std::invalid_argument>(
      [&] { run_study(load_study_config(worlds / "study.yaml"), out / "s", opt); }, "broken.yaml:1: mesh: ");
  EXPECT_FALSE(fs::exists(out / "s"));
  write_room(worlds, "broken.yaml", "");
  EXPECT_EQ(run_study(load_study_config(worlds / "study.yaml"), out / "s", opt).ran, 1u);
  EXPECT_TRUE(read_finished_trial(out / "s/trials/broken/oavi/seed_000"));
}

}  // namespace
}  // namespace coexplore
