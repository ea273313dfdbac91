// PLY point clouds: the header grammar of Turk's format, ASCII and binary
// little-endian bodies, x/y/z of the vertex element.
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

struct PlyProperty {
  std::string name;
  Scalar type = Scalar::kF32;
  bool is_list = false;
  Scalar count_type = Scalar::kU8;
};

struct PlyElement {
  std::string name;
  int64_t count = 0;
  std::vector<PlyProperty> props;
};

std::optional<Scalar> ply_scalar(std::string_view t) {
  if (t == "char" || t == "int8") return Scalar::kI8;
  if (t == "uchar" || t == "uint8") return Scalar::kU8;
  if (t == "short" || t == "int16") return Scalar::kI16;
  if (t == "ushort" || t == "uint16") return Scalar::kU16;
  if (t == "int" || t == "int32") return Scalar::kI32;
  if (t == "uint" || t == "uint32") return Scalar::kU32;
  if (t == "int64") return Scalar::kI64;
  if (t == "uint64") return Scalar::kU64;
  if (t == "float" || t == "float32") return Scalar::kF32;
  if (t == "double" || t == "float64") return Scalar::kF64;
  return std::nullopt;
}

int64_t parse_count(std::string_view word, int line_no) {
  int64_t n = -1;
  const auto [ptr, ec] = std::from_chars(word.data(), word.data() + word.size(), n);
  if (ec != std::errc() || ptr != word.data() + word.size() || n < 0) {
    throw std::invalid_argument(fmt::format("header line {}: bad element count '{}'", line_no, word));
  }
  return n;
}

// Parses the header; returns the elements and sets `binary` and `data_pos`.
std::vector<PlyElement> parse_header(std::string_view text, bool& binary, size_t& data_pos) {
  size_t pos = 0;
  auto first = next_line(text, pos);
  if (!first || *first != "ply") throw std::invalid_argument("not a PLY file (first line is not 'ply')");
  std::vector<PlyElement> elements;
  bool have_format = false;
  for (int line_no = 2;; ++line_no) {
    auto line = next_line(text, pos);
    if (!line) throw std::invalid_argument("PLY header has no 'end_header' line");
    const auto w = split_words(*line);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") break;
    if (w[0] == "format") {
      if (w.size() < 2) throw std::invalid_argument(fmt::format("header line {}: bad format line", line_no));
      if (w[1] == "ascii") binary = false;
      else if (w[1] == "binary_little_endian") binary = true;
      else throw std::invalid_argument(fmt::format("unsupported PLY format '{}' (ascii or binary_little_endian)", w[1]));
      have_format = true;
    } else if (w[0] == "element") {
      if (w.size() != 3) throw std::invalid_argument(fmt::format("header line {}: bad element line", line_no));
      elements.push_back({std::string(w[1]), parse_count(w[2], line_no), {}});
    } else if (w[0] == "property") {
      if (elements.empty()) throw std::invalid_argument(fmt::format("header line {}: property before any element", line_no));
      PlyProperty p;
      if (w.size() == 5 && w[1] == "list") {
        auto ct = ply_scalar(w[2]), it = ply_scalar(w[3]);
        if (!ct || !it) throw std::invalid_argument(fmt::format("header line {}: unknown list type", line_no));
        p = {std::string(w[4]), *it, true, *ct};
      } else if (w.size() == 3) {
        auto t = ply_scalar(w[1]);
        if (!t) throw std::invalid_argument(fmt::format("header line {}: unknown property type '{}'", line_no, w[1]));
        p = {std::string(w[2]), *t, false, Scalar::kU8};
      } else {
        throw std::invalid_argument(fmt::format("header line {}: bad property line", line_no));
      }
      elements.back().props.push_back(p);
    } else {
      throw std::invalid_argument(fmt::format("header line {}: unknown keyword '{}'", line_no, w[0]));
    }
  }
  if (!have_format) throw std::invalid_argument("PLY header has no 'format' line");
  data_pos = pos;
  return elements;
}

// Binary body: skips one element instance starting at `at`; returns its end.
size_t skip_binary_instance(std::string_view data, size_t at, const PlyElement& e, int64_t k) {
  auto check = [&](size_t end) {
    if (end > data.size()) {
      throw std::invalid_argument(
          fmt::format("truncated data: element '{}' {} of {} is incomplete", e.name, k, e.count));
    }
  };
  for (const PlyProperty& p : e.props) {
    if (p.is_list) {
      const int cs = scalar_size(p.count_type);
      check(at + cs);
      const double n = decode_scalar(data.data() + at, p.count_type);
      if (n < 0) throw std::invalid_argument(fmt::format("negative list length in element '{}'", e.name));
      at += cs + static_cast<size_t>(n) * scalar_size(p.type);
    } else {
      at += scalar_size(p.type);
    }
    check(at);
  }
  return at;
}

}  // namespace

PointCloud read_ply(const std::filesystem::path& path) {
  const std::string text = read_whole_file(path);
  try {
    bool binary = false;
    size_t pos = 0;
    const std::vector<PlyElement> elements = parse_header(text, binary, pos);
    size_t vi = 0;
    while (vi < elements.size() && elements[vi].name != "vertex") ++vi;
    if (vi == elements.size()) throw std::invalid_argument("PLY file has no 'vertex' element");
    const PlyElement& vertex = elements[vi];
    std::array<int, 3> axis{-1, -1, -1};
    for (size_t i = 0; i < vertex.props.size(); ++i) {
      for (int a = 0; a < 3; ++a) {
        if (vertex.props[i].name == std::string(1, char('x' + a))) {
          if (vertex.props[i].is_list) throw std::invalid_argument("vertex property x/y/z is a list");
          axis[a] = static_cast<int>(i);
        }
      }
    }
    for (int a = 0; a < 3; ++a) {
      if (axis[a] < 0) throw std::invalid_argument(fmt::format("vertex element has no '{}' property", char('x' + a)));
    }
    if (vertex.count == 0) throw std::invalid_argument("point cloud is empty (0 vertices)");

    PointCloud cloud;
    cloud.points.reserve(static_cast<size_t>(std::min<int64_t>(vertex.count, 1 << 26)));
    std::array<double, 3> xyz{};
    if (binary) {
      const std::string_view data(text);
      for (size_t e = 0; e < vi; ++e) {
        for (int64_t k = 0; k < elements[e].count; ++k) pos = skip_binary_instance(data, pos, elements[e], k);
      }
      for (int64_t k = 0; k < vertex.count; ++k) {
        size_t at = pos;
        for (size_t i = 0; i < vertex.props.size(); ++i) {
          const PlyProperty& p = vertex.props[i];
          if (p.is_list) {
            at = skip_binary_instance(data, at, PlyElement{"vertex", vertex.count, {p}}, k);
            continue;
          }
          if (at + scalar_size(p.type) > data.size()) {
            throw std::invalid_argument(fmt::format("truncated data: {} vertices declared, file ends in vertex {}", vertex.count, k));
          }
          for (int a = 0; a < 3; ++a) {
            if (axis[a] == int(i)) xyz[a] = decode_scalar(data.data() + at, p.type);
          }
          at += scalar_size(p.type);
        }
        pos = at;
        cloud.points.emplace_back(float(xyz[0]), float(xyz[1]), float(xyz[2]));
      }
    } else {
      TokenReader tokens(text, pos);
      auto need = [&](const std::string& what, int64_t k, int64_t n) {
        auto v = tokens.next();
        if (!v) throw std::invalid_argument(
              fmt::format("truncated data: {} '{}' elements declared, file ends in {} {}", n, what, what, k));
        return *v;
      };
      for (size_t e = 0; e < vi; ++e) {
        for (int64_t k = 0; k < elements[e].count; ++k) {
          for (const PlyProperty& p : elements[e].props) {
            const double n = p.is_list ? need(elements[e].name, k, elements[e].count) : 1.0;
            for (int64_t j = 0; j < int64_t(n); ++j) need(elements[e].name, k, elements[e].count);
          }
        }
      }
      for (int64_t k = 0; k < vertex.count; ++k) {
        for (size_t i = 0; i < vertex.props.size(); ++i) {
          const PlyProperty& p = vertex.props[i];
          if (p.is_list) {
            const double n = need("vertex", k, vertex.count);
            for (int64_t j = 0; j < int64_t(n); ++j) need("vertex", k, vertex.count);
            continue;
          }
          const double v = need("vertex", k, vertex.count);
          for (int a = 0; a < 3; ++a) {
            if (axis[a] == int(i)) xyz[a] = v;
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

void write_ply(std::ostream& out, std::span<const Eigen::Vector3f> points, PlyFormat format) {
  out << "ply\nformat " << (format == PlyFormat::kAscii ? "ascii" : "binary_little_endian")
      << " 1.0\ncomment written by coexplore\nelement vertex " << points.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  io_detail::write_xyz_body(out, points, format == PlyFormat::kAscii);
}

void write_ply(const std::filesystem::path& path, std::span<const Eigen::Vector3f> points, PlyFormat format) {
  write_file_atomic(path, [&](std::ostream& out) { write_ply(out, points, format); });
}

void count_nonfinite_or_throw(PointCloud& cloud) {
  cloud.nonfinite = 0;
  for (const auto& p : cloud.points) cloud.nonfinite += !p.allFinite();
  if (cloud.nonfinite == int64_t(cloud.points.size())) {
    throw std::invalid_argument(fmt::format("point cloud has no finite points (all {} are NaN/inf)", cloud.nonfinite));
  }
}

}  // namespace coexplore
