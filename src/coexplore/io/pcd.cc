// PCD point clouds (PCL's format, v0.5-0.7): ASCII and binary bodies, x/y/z
// fields of any SIZE/TYPE/COUNT, other fields skipped.
#include <algorithm>
#include <array>
#include <limits>
#include <fmt/format.h>
#include <ostream>
#include <stdexcept>

#include "coexplore/base/atomic_file.h"
#include "coexplore/base/parse_util.h"
#include "coexplore/io/point_cloud.h"

namespace coexplore {
// Using-declarations, not a directive: in a unity build the sources that follow share this scope.
using io_detail::parse_whole_file;
using io_detail::check_count_fits;
using io_detail::printable;
using io_detail::Scalar;
using io_detail::decode_scalar;
using io_detail::next_line;
using io_detail::split_words;
using io_detail::TokenReader;
using io_detail::lower;
using io_detail::write_xyz_body;

namespace {

struct PcdField {
  std::string name;
  int size = 4;
  char type = 'F';
  int count = 1;
  Scalar scalar = Scalar::kF32;
};

Scalar pcd_scalar(char type, int64_t size, const std::string& field) {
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
  throw std::invalid_argument(fmt::format("field '{}' has unsupported TYPE {} SIZE {}", field, printable({&type, 1}), size));
}

int64_t parse_int(std::string_view w, std::string_view key) {
  int64_t v = -1;
  const auto [ptr, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
  if (ec != std::errc() || ptr != w.data() + w.size() || v < 0) {
    throw std::invalid_argument(fmt::format("bad {} value '{}'", key, printable(w)));
  }
  return v;
}

}  // namespace

namespace {

struct PcdHeader {
  std::vector<PcdField> fields;
  std::vector<std::string_view> sizes, types, counts;
  int64_t width = -1, height = -1, points = -1;
  std::string data_kind;
};

// Reads the header lines up to DATA; `pos` ends at the first byte of the body.
PcdHeader parse_pcd_header(std::string_view text, size_t& pos) {
  PcdHeader h;
  bool first_keyword = true;
  for (int line_no = 1; h.data_kind.empty(); ++line_no) {
    auto line = next_line(text, pos);
    if (!line) throw std::invalid_argument("PCD header has no DATA line");
    const auto w = split_words(*line);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string key = std::string(w[0]);
    static const std::array<std::string_view, 10> known{"VERSION", "FIELDS", "COLUMNS", "SIZE", "TYPE",
                                                        "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS"};
    if (key != "DATA" && std::find(known.begin(), known.end(), key) == known.end()) {
      if (first_keyword) throw std::invalid_argument("not a PCD file (no PCD header keywords)");
      if (printable(*line, line->size()) != *line) {
        throw std::invalid_argument(fmt::format("PCD header has no DATA line (line {} holds binary data)", line_no));
      }
      throw std::invalid_argument(fmt::format("line {}: unknown PCD header keyword '{}'", line_no, printable(key)));
    }
    first_keyword = false;
    const std::vector<std::string_view> args(w.begin() + 1, w.end());
    if (key == "FIELDS" || key == "COLUMNS") {
      h.fields.clear();
      for (auto a : args) h.fields.push_back({std::string(a)});
    } else if (key == "SIZE") {
      h.sizes = args;
    } else if (key == "TYPE") {
      h.types = args;
    } else if (key == "COUNT") {
      h.counts = args;
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (args.size() != 1) throw std::invalid_argument(fmt::format("{} needs one value", key));
      (key == "WIDTH" ? h.width : key == "HEIGHT" ? h.height : h.points) = parse_int(args[0], key);
    } else if (key == "DATA") {
      if (args.size() != 1) throw std::invalid_argument("DATA needs one value");
      h.data_kind = lower(args[0]);
    }
  }
  if (h.data_kind != "ascii" && h.data_kind != "binary") {
    throw std::invalid_argument(fmt::format("unsupported PCD DATA '{}' (ascii or binary)", printable(h.data_kind)));
  }
  return h;
}

// POINTS, which must agree with WIDTH x HEIGHT when both are given.
int64_t point_count(const PcdHeader& h) {
  const int64_t height = h.height < 0 ? 1 : h.height;
  if (h.width < 0) {
    if (h.points < 0) throw std::invalid_argument("PCD header has neither POINTS nor WIDTH");
    return h.points;
  }
  if (height > 0 && h.width > std::numeric_limits<int64_t>::max() / height) {
    throw std::invalid_argument(fmt::format("WIDTH {} x HEIGHT {} overflows", h.width, height));
  }
  if (h.points >= 0 && h.points != h.width * height) {
    throw std::invalid_argument(
        fmt::format("POINTS {} differs from WIDTH {} x HEIGHT {} = {}", h.points, h.width, height, h.width * height));
  }
  return h.width * height;
}

}  // namespace

PointCloud parse_pcd(std::string_view text) {
  size_t pos = 0;
  PcdHeader h = parse_pcd_header(text, pos);
  std::vector<PcdField>& fields = h.fields;
  if (fields.empty()) throw std::invalid_argument("PCD header has no FIELDS");
  if (h.sizes.size() != fields.size() || h.types.size() != fields.size()) {
    throw std::invalid_argument(fmt::format("PCD header has {} FIELDS but {} SIZE and {} TYPE entries",
                                            fields.size(), h.sizes.size(), h.types.size()));
  }
  if (!h.counts.empty() && h.counts.size() != fields.size()) {
    throw std::invalid_argument(
        fmt::format("PCD header has {} FIELDS but {} COUNT entries", fields.size(), h.counts.size()));
  }
  const size_t body = text.size() - pos;
  uint64_t record = 0, tokens_per_point = 0;
  std::array<uint64_t, 3> offset{}, token{};
  std::array<bool, 3> found{};
  std::array<Scalar, 3> scalar{};
  for (size_t i = 0; i < fields.size(); ++i) {
    PcdField& f = fields[i];
    const int64_t size = parse_int(h.sizes[i], "SIZE");
    if (h.types[i].size() != 1) throw std::invalid_argument(fmt::format("bad TYPE '{}'", printable(h.types[i])));
    f.type = h.types[i][0];
    f.scalar = pcd_scalar(f.type, size, printable(f.name));
    f.size = int(size);
    const int64_t count = h.counts.empty() ? 1 : parse_int(h.counts[i], "COUNT");
    // Bounded by the body, so that the record size cannot overflow.
    if (uint64_t(count) > body) {
      throw std::invalid_argument(fmt::format("field '{}' has COUNT {}, more than the {} bytes of data",
                                              printable(f.name), count, body));
    }
    f.count = int(count);
    for (int a = 0; a < 3; ++a) {
      if (f.name == std::string(1, char('x' + a)) && f.count >= 1) {
        offset[a] = record;
        token[a] = tokens_per_point;
        scalar[a] = f.scalar;
        found[a] = true;
      }
    }
    record += uint64_t(f.size) * uint64_t(f.count);
    tokens_per_point += uint64_t(f.count);
  }
  for (int a = 0; a < 3; ++a) {
    if (!found[a]) throw std::invalid_argument(fmt::format("PCD has no '{}' field", char('x' + a)));
  }
  const int64_t npoints = point_count(h);
  if (npoints == 0) throw std::invalid_argument("point cloud is empty (0 points)");

  PointCloud cloud;
  if (h.data_kind == "binary") {
    if (uint64_t(npoints) > body / record) {
      throw std::invalid_argument(fmt::format("truncated data: {} points of {} bytes need more than the {} bytes left",
                                              npoints, record, body));
    }
    if (uint64_t(npoints) * record != body) {
      throw std::invalid_argument(fmt::format("trailing data: {} points of {} bytes, but {} bytes of data", npoints,
                                              record, body));
    }
    cloud.points.reserve(size_t(npoints));
    for (int64_t k = 0; k < npoints; ++k) {
      const char* rec = text.data() + pos + k * record;
      cloud.points.emplace_back(float(decode_scalar(rec + offset[0], scalar[0])),
                                float(decode_scalar(rec + offset[1], scalar[1])),
                                float(decode_scalar(rec + offset[2], scalar[2])));
    }
  } else {
    // A number and its separator take at least two bytes.
    check_count_fits(uint64_t(npoints), tokens_per_point, (body + 1) / 2, "truncated data: POINTS", "numbers");
    cloud.points.reserve(size_t(npoints));
    TokenReader tokens(text, pos);
    std::array<double, 3> xyz{};
    for (int64_t k = 0; k < npoints; ++k) {
      for (uint64_t t = 0; t < tokens_per_point; ++t) {
        auto v = tokens.next();
        if (!v) throw std::invalid_argument(fmt::format("truncated data: {} points declared, file ends in point {}", npoints, k));
        for (int a = 0; a < 3; ++a) {
          if (token[a] == t) xyz[a] = *v;
        }
      }
      cloud.points.emplace_back(float(xyz[0]), float(xyz[1]), float(xyz[2]));
    }
    if (tokens.next()) throw std::invalid_argument(fmt::format("trailing data after the {} declared points", npoints));
  }
  count_nonfinite_or_throw(cloud);
  return cloud;
}

PointCloud read_pcd(const std::filesystem::path& path) { return parse_whole_file(path, parse_pcd); }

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
