// Writes a bag of a lockstep run (two_walls, OAVI, seed 0) and the live
// engine's saved map, for check_replay_bag.cmake:
//   coexplore_ros_write_test_bag CONFIG OUT.bag LIVE_DIR SECONDS [no-tf]
#include <rosbag/bag.h>

#include <cstdio>
#include <exception>
#include <string>

#include "coexplore/ros/test/lockstep_bag.h"

int main(int argc, char** argv) {
  using namespace coexplore;
  if (argc < 5) {
    std::fprintf(stderr, "usage: %s CONFIG OUT.bag LIVE_DIR SECONDS [no-tf]\n", argv[0]);
    return 2;
  }
  try {
    const ExplorerConfig config = load_explorer_config(argv[1]);
    LockstepSim sim(make_builtin_world("two_walls"), config, {std::stod(argv[4]), 0, 0.2, "oavi"});
    LiveExplorer live(config, "oavi");
    rosbag::Bag bag(argv[2], rosbag::bagmode::Write);
    if (!testing::record_lockstep_run(bag, sim, live, config, !(argc > 5 && std::string(argv[5]) == "no-tf"))) {
      std::fprintf(stderr, "the live engine refused a frame\n");
      return 1;
    }
    live.save(argv[3]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
