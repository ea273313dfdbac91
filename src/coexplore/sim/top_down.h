#pragma once
// A top-down picture of a world: floor height map, the cross-section at the
// human's height, the human and heading, the ROI (visible and occluded parts)
// and the robot start box.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "coexplore/sim/ray_scene.h"
#include "coexplore/sim/world.h"

namespace coexplore {

/// An RGB image, row-major, row 0 at the top (max y).
struct RgbImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
};

/// What the picture showed, for callers and tests.
struct TopDownStats {
  int64_t roi_pixels = 0;           ///< slice pixels inside the ROI
  int64_t roi_occluded_pixels = 0;  ///< ... of which hidden from the human
};

/// Renders the world seen from above at about `pixels_per_metre`
/// (0 = fit the longer side to 800 pixels).
RgbImage render_top_down(const World& world, const RayScene& scene, double pixels_per_metre = 0,
                         TopDownStats* stats = nullptr);

/// PNG bytes of an image (stb_image_write).
std::string encode_png(const RgbImage& image);

/// Writes DIR/world.ply (the mesh) and DIR/world.png (the top-down picture)
/// atomically, creating DIR if needed.
void write_world_files(const World& world, const std::filesystem::path& dir);

}  // namespace coexplore
