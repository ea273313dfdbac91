#include "coexplore/io/depth_png.h"

#include <cstdlib>
#include <cstring>
#include <limits>
#include <cmath>
#include <fmt/format.h>
#include <memory>
#include <stb_image.h>
#include <stdexcept>
#include <vector>
#include <zlib.h>

#include "coexplore/base/atomic_file.h"
#include "coexplore/base/parse_util.h"

namespace coexplore {

namespace {

uint32_t be32(const unsigned char* p) { return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3]; }

// Checks the IHDR chunk before any decoding, so that a header cannot make the
// decoder allocate what the file cannot hold: deflate expands its input at most
// 1032-fold, which bounds the scanline bytes the file's size can carry.
void check_png_header(std::string_view bytes) {
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kSignature, 8) != 0) {
    throw std::invalid_argument("not a PNG file (bad signature)");
  }
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() < 33 || be32(p + 8) != 13 || std::memcmp(p + 12, "IHDR", 4) != 0) {
    throw std::invalid_argument("bad PNG header (no 13-byte IHDR chunk first)");
  }
  const uint64_t w = be32(p + 16), h = be32(p + 20);
  const int bit_depth = p[24], colour_type = p[25];
  if (w == 0 || h == 0) throw std::invalid_argument(fmt::format("PNG header says {} x {} pixels: no image", w, h));
  constexpr uint64_t kMaxSide = 1 << 24;  // stb_image's limit
  if (w > kMaxSide || h > kMaxSide) {
    throw std::invalid_argument(fmt::format("PNG header says {} x {} pixels, more than {} on a side", w, h, kMaxSide));
  }
  if (bit_depth != 16) {
    throw std::invalid_argument(fmt::format("depth PNG must be 16-bit, this one is {}-bit", bit_depth));
  }
  if (colour_type != 0) {
    const int channels = colour_type == 2 ? 3 : colour_type == 4 ? 2 : colour_type == 6 ? 4 : 0;
    throw std::invalid_argument(channels > 0 ? fmt::format("depth PNG must have one channel, this one has {}", channels)
                                             : fmt::format("depth PNG must be greyscale, colour type is {}", colour_type));
  }
  const uint64_t scanlines = h * (1 + 2 * w);
  if (scanlines / 1032 > bytes.size()) {
    throw std::invalid_argument(fmt::format(
        "PNG header says {} x {} pixels ({:.1f} GB of 16-bit samples), more than its {} bytes can hold", w, h,
        double(scanlines) / 1e9, bytes.size()));
  }
}

}  // namespace

DepthImage decode_depth_png(std::string_view bytes, double scale) {
  if (!(scale > 0.0 && std::isfinite(scale))) {
    throw std::invalid_argument(fmt::format("depth scale must be positive, got {}", scale));
  }
  check_png_header(bytes);
  const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
  if (bytes.size() > size_t(std::numeric_limits<int>::max())) throw std::invalid_argument("PNG file larger than 2 GB");
  const int len = static_cast<int>(bytes.size());
  int w = 0, h = 0, channels = 0;
  std::unique_ptr<stbi_us, void (*)(void*)> pixels(stbi_load_16_from_memory(data, len, &w, &h, &channels, 1),
                                                   stbi_image_free);
  if (!pixels) {
    // stb_image names an unknown chunk by its raw type bytes.
    throw std::invalid_argument(
        fmt::format("cannot decode PNG (truncated or corrupt): {}", io_detail::printable(stbi_failure_reason())));
  }
  DepthImage image;
  image.width = w;
  image.height = h;
  image.depth.resize(static_cast<size_t>(w) * h);
  for (size_t i = 0; i < image.depth.size(); ++i) image.depth[i] = static_cast<float>(pixels.get()[i] * scale);
  return image;
}

DepthImage read_depth_png(const std::filesystem::path& path, double scale) {
  if (!(scale > 0.0 && std::isfinite(scale))) {
    throw std::invalid_argument(fmt::format("depth scale must be positive, got {}", scale));
  }
  return io_detail::parse_whole_file(path, [scale](std::string_view bytes) { return decode_depth_png(bytes, scale); });
}

namespace {

void put_be32(std::string& s, uint32_t v) {
  for (int k = 3; k >= 0; --k) s.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
}

void put_chunk(std::string& png, const char* type, const std::string& body) {
  put_be32(png, static_cast<uint32_t>(body.size()));
  const std::string typed = std::string(type, 4) + body;
  png += typed;
  put_be32(png, static_cast<uint32_t>(
                    ::crc32(0, reinterpret_cast<const Bytef*>(typed.data()), static_cast<uInt>(typed.size()))));
}

int paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

// One scanline filtered with PNG filter `type` (0-4) against the row above
// (`up`, zeros for the first); 2 bytes per pixel.
void filter_row(int type, const unsigned char* row, const unsigned char* up, size_t n, unsigned char* out) {
  for (size_t i = 0; i < n; ++i) {
    const int a = i >= 2 ? row[i - 2] : 0, b = up[i], c = i >= 2 ? up[i - 2] : 0;
    const int pred = type == 1 ? a : type == 2 ? b : type == 3 ? (a + b) / 2 : type == 4 ? paeth(a, b, c) : 0;
    out[i] = static_cast<unsigned char>(row[i] - pred);
  }
}

}  // namespace

std::string encode_depth_png(int width, int height, std::span<const uint16_t> values) {
  if (width <= 0 || height <= 0) throw std::invalid_argument(fmt::format("bad PNG size {} x {}", width, height));
  if (values.size() != static_cast<size_t>(width) * height) {
    throw std::invalid_argument(fmt::format("PNG of {} x {} needs {} values, got {}", width, height,
                                            static_cast<size_t>(width) * height, values.size()));
  }
  // Big-endian 16-bit samples, each row behind the filter that leaves the
  // smallest bytes (read as signed: libpng's heuristic); depth surfaces are
  // smooth, so Up, Sub or Paeth turn most bytes into small differences.
  const size_t n = 2 * static_cast<size_t>(width);
  std::vector<unsigned char> rows(static_cast<size_t>(height) * n), zero(n, 0), trial(n), chosen(n);
  for (size_t i = 0; i < values.size(); ++i) {
    rows[2 * i] = static_cast<unsigned char>(values[i] >> 8);
    rows[2 * i + 1] = static_cast<unsigned char>(values[i] & 0xff);
  }
  std::string raw;
  raw.reserve(static_cast<size_t>(height) * (1 + n));
  for (int v = 0; v < height; ++v) {
    const unsigned char* row = rows.data() + static_cast<size_t>(v) * n;
    const unsigned char* up = v > 0 ? row - n : zero.data();
    int best = 0;
    uint64_t best_cost = UINT64_MAX;
    for (int type = 0; type <= 4; ++type) {
      filter_row(type, row, up, n, trial.data());
      uint64_t cost = 0;
      for (unsigned char c : trial) cost += static_cast<uint64_t>(std::abs(static_cast<signed char>(c)));
      if (cost < best_cost) {
        best_cost = cost;
        best = type;
        chosen.swap(trial);
      }
    }
    raw.push_back(static_cast<char>(best));
    raw.append(reinterpret_cast<const char*>(chosen.data()), n);
  }
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string z(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(z.data()), &size, reinterpret_cast<const Bytef*>(raw.data()),
                static_cast<uLong>(raw.size()), Z_DEFAULT_COMPRESSION) != Z_OK) {
    throw std::runtime_error("zlib could not compress a depth image");
  }
  z.resize(size);

  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  put_be32(ihdr, static_cast<uint32_t>(width));
  put_be32(ihdr, static_cast<uint32_t>(height));
  ihdr += std::string{16, 0, 0, 0, 0};  // bit depth 16, greyscale, deflate, adaptive filtering, no interlace
  put_chunk(png, "IHDR", ihdr);
  put_chunk(png, "IDAT", z);
  put_chunk(png, "IEND", "");
  return png;
}

void write_depth_png(const std::filesystem::path& path, int width, int height, std::span<const uint16_t> values) {
  write_file_atomic(path, encode_depth_png(width, height, values));
}

}  // namespace coexplore
