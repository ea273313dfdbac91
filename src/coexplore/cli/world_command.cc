// world subcommand: writes an environment's ground-truth mesh (world.ply) and a
// top-down picture (world.png) with the human, the ROI and the robot start box.
#include <spdlog/spdlog.h>

#include <cmath>
#include <memory>
#include <string>

#include "coexplore/cli/commands.h"
#include "coexplore/sim/ray_scene.h"
#include "coexplore/sim/top_down.h"
#include "coexplore/sim/world.h"

namespace coexplore::cli {
namespace {

struct WorldArgs {
  std::string env, out;
};

void run_world(const WorldArgs& args) {
  const World world = load_world(args.env);
  write_world_files(world, args.out);
  const Eigen::Vector3d h = world.human_position();
  const Eigen::Vector3d lo = world.box.min(), hi = world.box.max();
  spdlog::info("world {}: {} triangles, box ({:g}, {:g}, {:g}) - ({:g}, {:g}, {:g}), resolution {:g} m",
               world.name, world.mesh.triangles.size(), lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z(),
               world.resolution);
  spdlog::info("human at ({:.2f}, {:.2f}, {:.2f}) facing {:.1f} deg; ROI: central {:g}% out to {:g} m",
               h.x(), h.y(), h.z(), world.human_yaw() * 180.0 / M_PI, 100 * world.human_fov_fraction,
               world.human_range);
  spdlog::info("wrote {}/world.ply and {}/world.png", args.out, args.out);
}

}  // namespace

void register_world_command(CLI::App& app) {
  auto args = std::make_shared<WorldArgs>();
  CLI::App* cmd = app.add_subcommand("world", "write an environment's mesh (PLY) and a top-down picture (PNG)");
  cmd->add_option("--env", args->env,
                  "built-in environment (single_wall, two_walls, multiple_obstacles; room_small_single_wall, "
                  "room_small_two_walls, room_small_multiple_obstacles: the same obstacles in a 16 x 20 x 5 m room; "
                  "cave, cave:SEED, arena) "
                  "or a world YAML naming a mesh file")
      ->required();
  cmd->add_option("--out", args->out, "output folder for world.ply and world.png")->required();
  cmd->callback([args] { run_world(*args); });
}

}  // namespace coexplore::cli
