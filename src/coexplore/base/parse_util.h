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
#include <stdexcept>
#include <iosfwd>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace coexplore::io_detail {

static_assert(std::endian::native == std::endian::little,
              "the binary readers assume a little-endian host");

/// Why `path` cannot be read as a whole file, in the system's words ("no such
/// file", "cannot open: Too many levels of symbolic links", "is a directory,
/// expected a file", "is not a regular file"); empty for a regular file.
std::string file_problem(const std::filesystem::path& path);

/// The whole file; throws std::runtime_error "PATH: problem", the problem being
/// file_problem's or the read's.
std::string read_whole_file(const std::filesystem::path& path);

/// Reads `path` whole and returns parse(bytes); a std::invalid_argument from
/// the parser becomes std::runtime_error "PATH: problem".
template <class Parse>
auto parse_whole_file(const std::filesystem::path& path, Parse&& parse) {
  const std::string bytes = read_whole_file(path);
  try {
    return parse(std::string_view(bytes));
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
}

/// Throws std::invalid_argument "<what>: N items of S <unit> need more than the
/// A <unit> left" unless count * item_size <= available (no overflow): the bound
/// every count read from a file is checked against before looping or allocating.
void check_count_fits(uint64_t count, uint64_t item_size, uint64_t available, std::string_view what,
                      std::string_view unit = "bytes");

/// `bytes` fit to quote in a one-line message: printable ASCII as is, any other
/// byte as \xNN, cut after `max` characters with "...".
std::string printable(std::string_view bytes, size_t max = 40);

/// `text` with its control characters (newlines, ...) as \xNN and all else
/// kept (UTF-8 names too): one line whatever it holds.
std::string escape_control(std::string_view text);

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
  /// The offset of the next unread byte.
  size_t position() const { return pos_; }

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
