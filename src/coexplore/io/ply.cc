// PLY point clouds: the header grammar of Turk's format, ASCII and binary
// little-endian bodies, x/y/z of the vertex element.
#include <array>
#include <cmath>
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
using io_detail::scalar_size;
using io_detail::decode_scalar;
using io_detail::next_line;
using io_detail::split_words;
using io_detail::TokenReader;
using io_detail::write_xyz_body;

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
    throw std::invalid_argument(fmt::format("header line {}: bad element count '{}'", line_no, printable(word)));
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
      else throw std::invalid_argument(
          fmt::format("unsupported PLY format '{}' (ascii or binary_little_endian)", printable(w[1])));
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
        if (!t) throw std::invalid_argument(fmt::format("header line {}: unknown property type '{}'", line_no, printable(w[1])));
        p = {std::string(w[2]), *t, false, Scalar::kU8};
      } else {
        throw std::invalid_argument(fmt::format("header line {}: bad property line", line_no));
      }
      elements.back().props.push_back(p);
    } else {
      throw std::invalid_argument(fmt::format("header line {}: unknown keyword '{}'", line_no, printable(w[0])));
    }
  }
  if (!have_format) throw std::invalid_argument("PLY header has no 'format' line");
  data_pos = pos;
  return elements;
}

// The x, y, z property indices of the vertex element.
std::array<int, 3> xyz_properties(const PlyElement& vertex) {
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
  return axis;
}

// A list length read from the body: a whole number >= 0 (any count type).
uint64_t list_length(double n, const PlyElement& e, int64_t k) {
  if (!(n >= 0 && n == std::floor(n) && n < 0x1p64)) {
    throw std::invalid_argument(fmt::format("element '{}' {}: bad list length {}", printable(e.name), k, n));
  }
  return static_cast<uint64_t>(n);
}

// Reads the body element by element, keeping the vertices' x, y, z. Every count
// is checked against the bytes (binary) or tokens (ASCII) left before it is
// looped over, so a header cannot make the reader loop or allocate beyond the file.
class PlyBody {
 public:
  PlyBody(std::string_view text, size_t pos, bool binary) : text_(text), pos_(pos), binary_(binary), tokens_(text, pos) {}

  void read(const PlyElement& e, const std::array<int, 3>* axis, PointCloud& cloud) {
    // Each instance takes at least its scalars and list counts: their bytes, or
    // as many numbers, of at least two characters each (a digit and a separator).
    uint64_t min_size = 0;
    bool fixed = true;
    for (const PlyProperty& p : e.props) {
      min_size += binary_ ? scalar_size(p.is_list ? p.count_type : p.type) : 1;
      fixed = fixed && !p.is_list;
    }
    const uint64_t left = binary_ ? text_.size() - pos_ : (text_.size() - tokens_.position() + 1) / 2;
    check_count_fits(uint64_t(e.count), min_size, left, fmt::format("truncated data: element '{}'", printable(e.name)),
                     binary_ ? "bytes" : "numbers");
    if (fixed && binary_ && !axis) {
      pos_ += e.count * min_size;  // nothing to read: skip the whole element at once
      return;
    }
    if (min_size == 0) return;  // no properties: nothing to read
    if (axis) cloud.points.reserve(e.count);
    std::array<double, 3> xyz{};
    for (int64_t k = 0; k < e.count; ++k) {
      for (size_t i = 0; i < e.props.size(); ++i) {
        const PlyProperty& p = e.props[i];
        if (p.is_list) {
          skip_list(list_length(scalar(p.count_type, e, k), e, k), p.type, e, k);
          continue;
        }
        const double v = scalar(p.type, e, k);
        if (axis) {
          for (int a = 0; a < 3; ++a) {
            if ((*axis)[a] == int(i)) xyz[a] = v;
          }
        }
      }
      if (axis) cloud.points.emplace_back(float(xyz[0]), float(xyz[1]), float(xyz[2]));
    }
  }

  // Fails if anything but (ASCII) whitespace follows the last element.
  void expect_end(const std::vector<PlyElement>& elements) {
    const bool more = binary_ ? pos_ < text_.size() : tokens_.next().has_value();
    if (!more) return;
    std::string declared;
    for (const auto& e : elements) declared += fmt::format("{}{} '{}'", declared.empty() ? "" : ", ", e.count, printable(e.name));
    throw std::invalid_argument(fmt::format("trailing data after the declared elements ({}){}", declared,
                                            binary_ ? fmt::format(": {} bytes left", text_.size() - pos_) : ""));
  }

 private:
  double scalar(Scalar type, const PlyElement& e, int64_t k) {
    if (!binary_) {
      const auto v = tokens_.next();
      if (!v) throw truncated(e, k);
      return *v;
    }
    if (size_t(scalar_size(type)) > text_.size() - pos_) throw truncated(e, k);
    const double v = decode_scalar(text_.data() + pos_, type);
    pos_ += scalar_size(type);
    return v;
  }

  void skip_list(uint64_t n, Scalar type, const PlyElement& e, int64_t k) {
    if (binary_) {
      if (n > (text_.size() - pos_) / scalar_size(type)) throw truncated(e, k);
      pos_ += n * scalar_size(type);
      return;
    }
    if (n > text_.size() - tokens_.position()) throw truncated(e, k);  // a token is at least one byte
    for (uint64_t j = 0; j < n; ++j) scalar(type, e, k);
  }

  std::invalid_argument truncated(const PlyElement& e, int64_t k) const {
    return std::invalid_argument(
        fmt::format("truncated data: {} '{}' elements declared, file ends in {} {}", e.count, printable(e.name),
                    printable(e.name), k));
  }

  std::string_view text_;
  size_t pos_;
  bool binary_;
  TokenReader tokens_;
};

}  // namespace

PointCloud parse_ply(std::string_view text) {
  bool binary = false;
  size_t pos = 0;
  const std::vector<PlyElement> elements = parse_header(text, binary, pos);
  const PlyElement* vertex = nullptr;
  for (const PlyElement& e : elements) {
    if (e.name != "vertex") continue;
    if (vertex) throw std::invalid_argument("PLY header declares two 'vertex' elements");
    vertex = &e;
  }
  if (!vertex) throw std::invalid_argument("PLY file has no 'vertex' element");
  const std::array<int, 3> axis = xyz_properties(*vertex);
  if (vertex->count == 0) throw std::invalid_argument("point cloud is empty (0 vertices)");
  PointCloud cloud;
  PlyBody body(text, pos, binary);
  for (const PlyElement& e : elements) body.read(e, &e == vertex ? &axis : nullptr, cloud);
  body.expect_end(elements);
  count_nonfinite_or_throw(cloud);
  return cloud;
}

PointCloud read_ply(const std::filesystem::path& path) { return parse_whole_file(path, parse_ply); }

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
