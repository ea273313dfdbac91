#pragma once
// Internal helpers shared by the file readers: whole-file loading, tokenising
// and decoding of little-endian scalars. Not part of the public io API.

#include <Eigen/Core>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>
#include <iosfwd>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace coexplore::io_detail {

static_assert(std::endian::native == std::endian::little,
              "the binary readers assume a little-endian host");

/// The whole file; throws std::runtime_error "PATH: no such file" etc.
std::string read_whole_file(const std::filesystem::path& path);

/// Numeric scalar types of PLY and PCD.
enum class Scalar { kI8, kU8, kI16, kU16, kI32, kU32, kI64, kU64, kF32, kF64 };
int scalar_size(Scalar s);
/// Decodes one little-endian scalar at `p` as a double.
double decode_scalar(const char* p, Scalar s);

/// Splits off the next line of `text` starting at `pos` (without "\n" or "\r\n");
/// nullopt at the end of the text. Advances pos past the newline.
std::optional<std::string_view> next_line(std::string_view text, size_t& pos);
/// Whitespace-separated words of a line.
std::vector<std::string_view> split_words(std::string_view line);

/// Reads whitespace-separated numbers from ASCII data (accepts nan and inf).
class TokenReader {
 public:
  TokenReader(std::string_view text, size_t pos) : text_(text), pos_(pos) {}
  /// The next number, or nullopt at the end; throws std::invalid_argument
  /// quoting a token that is not a number.
  std::optional<double> next();

 private:
  std::string_view text_;
  size_t pos_;
};

/// Lower-cased copy.
std::string lower(std::string_view s);

/// Writes the points' x y z: one "x y z" text line each, or packed
/// little-endian floats. The body shared by the PLY and PCD writers.
void write_xyz_body(std::ostream& out, std::span<const Eigen::Vector3f> points, bool ascii);

}  // namespace coexplore::io_detail
