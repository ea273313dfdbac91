#include "coexplore/base/parse_util.h"

#include <cctype>
#include <cerrno>
#include <fmt/format.h>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace coexplore::io_detail {

std::string file_problem(const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (st.type() == std::filesystem::file_type::not_found) return "no such file";
  if (ec) return "cannot open: " + ec.message();
  if (st.type() == std::filesystem::file_type::directory) return "is a directory, expected a file";
  // A device or a pipe has no size to bound a read by (/dev/zero never ends).
  if (st.type() != std::filesystem::file_type::regular) return "is not a regular file";
  return {};
}

std::string read_whole_file(const std::filesystem::path& path) {
  if (const std::string problem = file_problem(path); !problem.empty()) {
    throw std::runtime_error(fmt::format("{}: {}", path.string(), problem));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open: {}", path.string(), std::strerror(errno)));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw std::runtime_error(fmt::format("{}: read error: {}", path.string(), std::strerror(errno)));
  return std::move(buffer).str();
}

void check_count_fits(uint64_t count, uint64_t item_size, uint64_t available, std::string_view what,
                      std::string_view unit) {
  if (item_size == 0 || count <= available / item_size) return;
  throw std::invalid_argument(fmt::format("{}: {} items of {} {} need more than the {} {} left", what, count,
                                          item_size, unit, available, unit));
}

namespace {
void append_escaped(std::string& out, unsigned char c) { out += fmt::format("\\x{:02x}", c); }
}  // namespace

std::string printable(std::string_view bytes, size_t max) {
  std::string out;
  for (unsigned char c : bytes) {
    if (out.size() >= max) return out + "...";
    if (c >= 0x20 && c < 0x7f) out.push_back(static_cast<char>(c));
    else append_escaped(out, c);
  }
  return out;
}

std::string escape_control(std::string_view text) {
  std::string out;
  for (unsigned char c : text) {
    if (c < 0x20 || c == 0x7f) append_escaped(out, c);
    else out.push_back(static_cast<char>(c));
  }
  return out;
}

int scalar_size(Scalar s) {
  switch (s) {
    case Scalar::kI8: case Scalar::kU8: return 1;
    case Scalar::kI16: case Scalar::kU16: return 2;
    case Scalar::kI32: case Scalar::kU32: case Scalar::kF32: return 4;
    case Scalar::kI64: case Scalar::kU64: case Scalar::kF64: return 8;
  }
  return 0;
}

namespace {
template <class T>
double load(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<double>(v);
}
}  // namespace

double decode_scalar(const char* p, Scalar s) {
  switch (s) {
    case Scalar::kI8: return load<int8_t>(p);
    case Scalar::kU8: return load<uint8_t>(p);
    case Scalar::kI16: return load<int16_t>(p);
    case Scalar::kU16: return load<uint16_t>(p);
    case Scalar::kI32: return load<int32_t>(p);
    case Scalar::kU32: return load<uint32_t>(p);
    case Scalar::kI64: return load<int64_t>(p);
    case Scalar::kU64: return load<uint64_t>(p);
    case Scalar::kF32: return load<float>(p);
    case Scalar::kF64: return load<double>(p);
  }
  return 0.0;
}

std::optional<std::string_view> next_line(std::string_view text, size_t& pos) {
  if (pos >= text.size()) return std::nullopt;
  const size_t end = text.find('\n', pos);
  std::string_view line = text.substr(pos, end == std::string_view::npos ? text.npos : end - pos);
  pos = end == std::string_view::npos ? text.size() : end + 1;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    if (j > i) words.push_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

std::optional<double> TokenReader::next() {
  while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  if (pos_ >= text_.size()) return std::nullopt;
  size_t end = pos_;
  while (end < text_.size() && !std::isspace(static_cast<unsigned char>(text_[end]))) ++end;
  const char* first = text_.data() + pos_;
  const char* last = text_.data() + end;
  if (*first == '+') ++first;  // from_chars rejects a leading plus
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec == std::errc::result_out_of_range) {
    v = std::strtod(std::string(first, last).c_str(), nullptr);  // overflow to +-inf, underflow to 0
  } else if (ec != std::errc() || ptr != last) {
    throw std::invalid_argument(fmt::format("'{}' is not a number", text_.substr(pos_, end - pos_)));
  }
  pos_ = end;
  return v;
}

std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

void write_xyz_body(std::ostream& out, std::span<const Eigen::Vector3f> points, bool ascii) {
  if (ascii) {
    for (const auto& p : points) out << fmt::format("{} {} {}\n", p.x(), p.y(), p.z());
  } else {
    for (const auto& p : points) out.write(reinterpret_cast<const char*>(p.data()), 3 * sizeof(float));
  }
}

}  // namespace coexplore::io_detail
