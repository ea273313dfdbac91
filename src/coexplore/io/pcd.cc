// PCD point clouds (PCL's format, v0.5-0.7): ASCII and binary bodies, x/y/z
// fields of any SIZE/TYPE/COUNT, other fields skipped.
#include <algorithm>
#include <array>
#include <fmt/format.h>
#include <ostream>
#include <stdexcept>

#include "coexplore/base/atomic_file.h"
#include "coexplore/base/parse_util.h"
#include "coexplore/io/point_cloud.h"

namespace coexplore {
using namespace io_detail;

namespace {

struct PcdField {
  std::string name;
  int size = 4;
  char type = 'F';
  int count = 1;
  Scalar scalar = Scalar::kF32;
};

Scalar pcd_scalar(char type, int size, const std::string& field) {
  if (type == 'F' && size == 4) return Scalar::kF32;
  if (type == 'F' && size == 8) return Scalar::kF64;
  if (type == 'I' || type == 'U') {
    const bool s = type == 'I';
    switch (size) {
      case 1: return s ? Scalar::kI8 : Scalar::kU8;
      case 2: return s ? Scalar::kI16 : Scalar::kU16;
      case 4: return s ? Scalar::kI32 : Scalar::kU32;
      case 8: return s ? Scalar::kI64 : Scalar::kU64;
      default: break;
    }
  }
  throw std::invalid_argument(fmt::format("field '{}' has unsupported TYPE {} SIZE {}", field, type, size));
}

int64_t parse_int(std::string_view w, std::string_view key) {
  int64_t v = -1;
  const auto [ptr, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
  if (ec != std::errc() || ptr != w.data() + w.size() || v < 0) {
    throw std::invalid_argument(fmt::format("bad {} value '{}'", key, w));
  }
  return v;
}

}  // namespace

PointCloud read_pcd(const std::filesystem::path& path) {
  const std::string text = read_whole_file(path);
  try {
    std::vector<PcdField> fields;
    std::vector<std::string_view> sizes, types, counts;
    int64_t width = -1, height = -1, npoints = -1;
    std::string data_kind;
    size_t pos = 0;
    bool first_keyword = true;
    while (data_kind.empty()) {
      auto line = next_line(text, pos);
      if (!line) throw std::invalid_argument("PCD header has no DATA line");
      const auto w = split_words(*line);
      if (w.empty() || w[0][0] == '#') continue;
      const std::string key = std::string(w[0]);
      static const std::array<std::string_view, 10> known{"VERSION", "FIELDS", "COLUMNS", "SIZE", "TYPE",
                                                          "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS"};
      if (key != "DATA" && std::find(known.begin(), known.end(), key) == known.end()) {
        if (first_keyword) throw std::invalid_argument("not a PCD file (no PCD header keywords)");
        throw std::invalid_argument(fmt::format("unknown PCD header keyword '{}'", key));
      }
      first_keyword = false;
      const std::vector<std::string_view> args(w.begin() + 1, w.end());
      if (key == "FIELDS" || key == "COLUMNS") {
        fields.clear();
        for (auto a : args) fields.push_back({std::string(a)});
      } else if (key == "SIZE") {
        sizes = args;
      } else if (key == "TYPE") {
        types = args;
      } else if (key == "COUNT") {
        counts = args;
      } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
        if (args.size() != 1) throw std::invalid_argument(fmt::format("{} needs one value", key));
        (key == "WIDTH" ? width : key == "HEIGHT" ? height : npoints) = parse_int(args[0], key);
      } else if (key == "DATA") {
        if (args.size() != 1) throw std::invalid_argument("DATA needs one value");
        data_kind = lower(args[0]);
      }
    }
    if (data_kind != "ascii" && data_kind != "binary") {
      throw std::invalid_argument(fmt::format("unsupported PCD DATA '{}' (ascii or binary)", data_kind));
    }
    if (fields.empty()) throw std::invalid_argument("PCD header has no FIELDS");
    if (sizes.size() != fields.size() || types.size() != fields.size()) {
      throw std::invalid_argument(fmt::format("PCD header has {} FIELDS but {} SIZE and {} TYPE entries",
                                              fields.size(), sizes.size(), types.size()));
    }
    if (!counts.empty() && counts.size() != fields.size()) {
      throw std::invalid_argument(fmt::format("PCD header has {} FIELDS but {} COUNT entries", fields.size(), counts.size()));
    }
    int record = 0;
    std::array<int, 3> offset{-1, -1, -1}, token{-1, -1, -1};
    std::array<Scalar, 3> scalar{};
    int tokens_per_point = 0;
    for (size_t i = 0; i < fields.size(); ++i) {
      PcdField& f = fields[i];
      f.size = int(parse_int(sizes[i], "SIZE"));
      if (types[i].size() != 1) throw std::invalid_argument(fmt::format("bad TYPE '{}'", types[i]));
      f.type = types[i][0];
      f.count = counts.empty() ? 1 : int(parse_int(counts[i], "COUNT"));
      f.scalar = pcd_scalar(f.type, f.size, f.name);
      for (int a = 0; a < 3; ++a) {
        if (f.name == std::string(1, char('x' + a)) && f.count >= 1) {
          offset[a] = record;
          token[a] = tokens_per_point;
          scalar[a] = f.scalar;
        }
      }
      record += f.size * f.count;
      tokens_per_point += f.count;
    }
    for (int a = 0; a < 3; ++a) {
      if (offset[a] < 0) throw std::invalid_argument(fmt::format("PCD has no '{}' field", char('x' + a)));
    }
    if (npoints < 0) {
      if (width < 0) throw std::invalid_argument("PCD header has neither POINTS nor WIDTH");
      npoints = width * (height < 0 ? 1 : height);
    }
    if (npoints == 0) throw std::invalid_argument("point cloud is empty (0 points)");

    PointCloud cloud;
    cloud.points.reserve(static_cast<size_t>(std::min<int64_t>(npoints, 1 << 26)));
    if (data_kind == "binary") {
      const size_t need = static_cast<size_t>(npoints) * record;
      if (text.size() - pos < need) {
        throw std::invalid_argument(fmt::format("truncated data: {} points of {} bytes need {} bytes, file has {}",
                                                npoints, record, need, text.size() - pos));
      }
      for (int64_t k = 0; k < npoints; ++k) {
        const char* rec = text.data() + pos + k * record;
        cloud.points.emplace_back(float(decode_scalar(rec + offset[0], scalar[0])),
                                  float(decode_scalar(rec + offset[1], scalar[1])),
                                  float(decode_scalar(rec + offset[2], scalar[2])));
      }
    } else {
      TokenReader tokens(text, pos);
      std::array<double, 3> xyz{};
      for (int64_t k = 0; k < npoints; ++k) {
        for (int t = 0; t < tokens_per_point; ++t) {
          auto v = tokens.next();
          if (!v) throw std::invalid_argument(fmt::format("truncated data: {} points declared, file ends in point {}", npoints, k));
          for (int a = 0; a < 3; ++a) {
            if (token[a] == t) xyz[a] = *v;
          }
        }
        cloud.points.emplace_back(float(xyz[0]), float(xyz[1]), float(xyz[2]));
      }
    }
    count_nonfinite_or_throw(cloud);
    return cloud;
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(fmt::format("{}: {}", path.string(), e.what()));
  }
}

PointCloud read_point_cloud(const std::filesystem::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".ply") return read_ply(path);
  if (ext == ".pcd") return read_pcd(path);
  throw std::runtime_error(fmt::format("{}: unknown point cloud extension '{}' (.ply or .pcd)", path.string(), ext));
}

void write_pcd(std::ostream& out, std::span<const Eigen::Vector3f> points, PcdFormat format) {
  out << "# .PCD v0.7 - Point Cloud Data file format (written by coexplore)\nVERSION 0.7\n"
         "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
      << "WIDTH " << points.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << points.size()
      << "\nDATA " << (format == PcdFormat::kAscii ? "ascii" : "binary") << "\n";
  io_detail::write_xyz_body(out, points, format == PcdFormat::kAscii);
}

void write_pcd(const std::filesystem::path& path, std::span<const Eigen::Vector3f> points, PcdFormat format) {
  write_file_atomic(path, [&](std::ostream& out) { write_pcd(out, points, format); });
}

}  // namespace coexplore
