#pragma once
// 16-bit depth images as PNG (the RealSense / ROS convention: one grey channel
// of unsigned depth units, 0 = no return).

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "coexplore/sensor/depth_camera.h"

namespace coexplore {

/// Reads a 16-bit greyscale PNG and converts it to metres: depth = value * scale
/// (scale in metres per unit, e.g. 0.001 for millimetres); 0 stays 0 (no return).
/// Throws std::runtime_error naming the file for a missing, malformed, truncated,
/// non-16-bit or multi-channel image or one whose header claims more pixels than
/// the file can hold, and std::invalid_argument for a bad scale.
DepthImage read_depth_png(const std::filesystem::path& path, double scale);

/// read_depth_png on a file's bytes in memory; every error is a
/// std::invalid_argument. The header's size is checked against what the bytes
/// can hold before anything is decoded.
DepthImage decode_depth_png(std::string_view bytes, double scale);

/// Encodes a 16-bit greyscale PNG, lossless: each row with the PNG filter that
/// suits it, deflated with zlib. `values` is row-major, width * height.
std::string encode_depth_png(int width, int height, std::span<const uint16_t> values);

/// Writes encode_depth_png's bytes atomically.
void write_depth_png(const std::filesystem::path& path, int width, int height,
                     std::span<const uint16_t> values);

}  // namespace coexplore
