// Ray-casting throughput of the simulated robot camera (D455, 424 x 240 rays)
// in a built-in world, for each Embree batch mode, on one thread.
//   coexplore_sim_raybench [world] [frames]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "coexplore/sensor/frames.h"
#include "coexplore/sim/simulated_camera.h"
#include "coexplore/sim/world.h"

int main(int argc, char** argv) {
  using namespace coexplore;
  const std::string name = argc > 1 ? argv[1] : "two_walls";
  const int frames = argc > 2 ? std::atoi(argv[2]) : 200;
  const World world = load_world(name);
  const RayScene scene(world.mesh);
  std::printf("world %s: %zu triangles\n", name.c_str(), world.mesh.triangles.size());
  const DepthCamera cam = DepthCamera::D455(5.0, 2);
  for (auto [mode, label] : {std::pair{RayBatchMode::kSingle, "rtcIntersect1 loop"},
                             std::pair{RayBatchMode::kStream, "rtcIntersect1M"},
                             std::pair{RayBatchMode::kPacket16, "rtcIntersect16"}}) {
    for (int extra : {1, 2}) {
      SimCameraOptions opt;
      opt.batch_mode = mode;
      opt.extra_downsample = extra;
      const SimulatedCamera sim(cam, opt);
      std::vector<Eigen::Vector3f> pts;
      size_t total = 0;
      const auto t0 = std::chrono::steady_clock::now();
      for (int f = 0; f < frames; ++f) {
        // The robot turning on the spot near the human: coherent frames.
        const Eigen::Isometry3d pose = camera_pose_from_yaw(world.human_position(), 0.05 * f);
        sim.capture(scene, pose, static_cast<uint64_t>(f), pts);
        total += pts.size();
      }
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double rays = double(sim.ray_count()) * frames;
      std::printf("%-20s extra_downsample %d: %8.2f Mrays/s  %7.2f ms/frame  (%zu rays/frame, %zu pts)\n", label,
                  extra, rays / s / 1e6, 1e3 * s / frames, sim.ray_count(), total / frames);
    }
  }
  return 0;
}
