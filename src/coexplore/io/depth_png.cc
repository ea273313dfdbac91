#include "coexplore/io/depth_png.h"

#include <array>
#include <cstring>
#include <limits>
#include <cmath>
#include <fmt/format.h>
#include <memory>
#include <stb_image.h>
#include <stdexcept>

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

uint32_t crc32(const unsigned char* p, size_t n, uint32_t crc = 0) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xedb88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (size_t i = 0; i < n; ++i) crc = table[(crc ^ p[i]) & 0xff] ^ (crc >> 8);
  return ~crc;
}

void put_be32(std::string& s, uint32_t v) {
  for (int k = 3; k >= 0; --k) s.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
}

void put_chunk(std::string& png, const char* type, const std::string& body) {
  put_be32(png, static_cast<uint32_t>(body.size()));
  std::string typed = std::string(type, 4) + body;
  png += typed;
  put_be32(png, crc32(reinterpret_cast<const unsigned char*>(typed.data()), typed.size()));
}

}  // namespace

std::string encode_depth_png(int width, int height, std::span<const uint16_t> values) {
  if (width <= 0 || height <= 0) throw std::invalid_argument(fmt::format("bad PNG size {} x {}", width, height));
  if (values.size() != static_cast<size_t>(width) * height) {
    throw std::invalid_argument(fmt::format("PNG of {} x {} needs {} values, got {}", width, height,
                                            static_cast<size_t>(width) * height, values.size()));
  }
  // Filtered scanlines: filter byte 0, then big-endian 16-bit samples.
  std::string raw;
  raw.reserve(static_cast<size_t>(height) * (1 + 2 * width));
  for (int v = 0; v < height; ++v) {
    raw.push_back(0);
    for (int u = 0; u < width; ++u) {
      const uint16_t d = values[static_cast<size_t>(v) * width + u];
      raw.push_back(static_cast<char>(d >> 8));
      raw.push_back(static_cast<char>(d & 0xff));
    }
  }
  // zlib stream of stored (uncompressed) deflate blocks, then Adler-32.
  std::string z = {0x78, 0x01};
  uint32_t a = 1, b = 0;
  for (unsigned char c : raw) {
    a = (a + c) % 65521;
    b = (b + a) % 65521;
  }
  for (size_t at = 0; at < raw.size() || at == 0; at += 65535) {
    const size_t n = std::min<size_t>(65535, raw.size() - at);
    const bool last = at + n >= raw.size();
    z.push_back(last ? 1 : 0);
    z.push_back(static_cast<char>(n & 0xff));
    z.push_back(static_cast<char>(n >> 8));
    z.push_back(static_cast<char>(~n & 0xff));
    z.push_back(static_cast<char>((~n >> 8) & 0xff));
    z.append(raw, at, n);
    if (last) break;
  }
  put_be32(z, (b << 16) | a);

  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  put_be32(ihdr, static_cast<uint32_t>(width));
  put_be32(ihdr, static_cast<uint32_t>(height));
  ihdr += std::string{16, 0, 0, 0, 0};  // bit depth 16, greyscale, deflate, no filter set, no interlace
  put_chunk(png, "IHDR", ihdr);
  put_chunk(png, "IDAT", z);
  put_chunk(png, "IEND", "");
  return png;
}

void write_depth_png(const std::filesystem::path& path, int width, int height, std::span<const uint16_t> values) {
  write_file_atomic(path, encode_depth_png(width, height, values));
}

}  // namespace coexplore
