#pragma once
// Point clouds from and to the common robotics formats: PLY (ASCII and binary
// little-endian) and PCD (ASCII and binary).

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <span>
#include <string_view>
#include <vector>

namespace coexplore {

/// Points as read from a file, in the file's frame. Non-finite points (NaN/inf,
/// e.g. the no-return pixels of an organised cloud) are kept, so that the
/// integrator can skip and count them, and counted here too.
struct PointCloud {
  std::vector<Eigen::Vector3f> points;
  int64_t nonfinite = 0;  ///< points with a NaN or infinite coordinate
};

/// Sets cloud.nonfinite; throws std::invalid_argument when no point is finite
/// (the shared last step of every reader).
void count_nonfinite_or_throw(PointCloud& cloud);

enum class PlyFormat { kAscii, kBinaryLittleEndian };
enum class PcdFormat { kAscii, kBinary };

/// Reads the x, y, z properties of the `vertex` element of a PLY file (any numeric
/// type; other properties and elements are skipped). Throws std::runtime_error
/// naming the file and the problem for a missing file, a bad header, a count
/// larger than the file can hold, truncated or trailing data, or a cloud
/// without any finite point.
PointCloud read_ply(const std::filesystem::path& path);

/// Reads the x, y, z fields of a PCD file (DATA ascii or binary, any SIZE/TYPE/
/// COUNT layout; other fields skipped). Errors as read_ply.
PointCloud read_pcd(const std::filesystem::path& path);

/// read_ply and read_pcd on a file's bytes in memory: the same checks, errors
/// as std::invalid_argument without a file name.
PointCloud parse_ply(std::string_view bytes);
PointCloud parse_pcd(std::string_view bytes);

/// Dispatches on the extension (.ply or .pcd, case-insensitive).
PointCloud read_point_cloud(const std::filesystem::path& path);

/// Writes points as a PLY with float x, y, z vertices.
void write_ply(std::ostream& out, std::span<const Eigen::Vector3f> points, PlyFormat format);
/// Writes points as an unorganised PCD v0.7 with float x, y, z fields.
void write_pcd(std::ostream& out, std::span<const Eigen::Vector3f> points, PcdFormat format);
/// The same, to a file, atomically (io/atomic_file.h).
void write_ply(const std::filesystem::path& path, std::span<const Eigen::Vector3f> points,
               PlyFormat format);
void write_pcd(const std::filesystem::path& path, std::span<const Eigen::Vector3f> points,
               PcdFormat format);

}  // namespace coexplore
