#include "coexplore/io/depth_png.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <stb_image_write.h>

#include "coexplore/base/test/test_util.h"

namespace coexplore {
namespace {
using testing::expect_error;
using testing::TempDir;

TEST(DepthPng, RoundTripWithScaleAndZeros) {
  TempDir dir;
  const int w = 300, h = 250;  // > 64 KiB of noisy scanlines
  std::vector<uint16_t> v(w * h);
  for (int i = 0; i < w * h; ++i) v[i] = static_cast<uint16_t>((i * 7919) % 65536);
  v[0] = 0;
  v[5] = 65535;
  write_depth_png(dir / "d.png", w, h, v);
  const DepthImage img = read_depth_png(dir / "d.png", 0.001);
  ASSERT_EQ(img.width, w);
  ASSERT_EQ(img.height, h);
  for (int i = 0; i < w * h; ++i) ASSERT_FLOAT_EQ(img.depth[i], static_cast<float>(v[i] * 0.001)) << i;
  EXPECT_EQ(img.depth[0], 0.0f);  // no return stays 0
  EXPECT_FLOAT_EQ(read_depth_png(dir / "d.png", 0.25).at(5, 0), 65535 * 0.25f);
}

// A depth camera's image (a sloped floor, a wall with a step, no return
// above the horizon) compresses to a fraction of its 16-bit samples, and
// round trips exactly whatever filter each row took.
TEST(DepthPng, CompressesASmoothDepthImageLosslessly) {
  const int w = 424, h = 240;
  std::vector<uint16_t> v(w * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double d = y < 80 ? 0.0 : x < 200 ? 4.0 + 0.01 * x : 2.5 + 3000.0 / (y + 20);  // metres
      v[y * w + x] = static_cast<uint16_t>(std::lround(d / 0.0002));
    }
  }
  const std::string png = encode_depth_png(w, h, v);
  const size_t raw = static_cast<size_t>(w) * h * 2;
  std::printf("depth PNG: %zu bytes for %zu of samples (%.1f%%)\n", png.size(), raw, 100.0 * png.size() / raw);
  EXPECT_LT(png.size(), raw / 4);
  const DepthImage img = decode_depth_png(png, 1.0);
  for (int i = 0; i < w * h; ++i) ASSERT_EQ(img.depth[i], static_cast<float>(v[i])) << i;
}

TEST(DepthPng, Errors) {
  TempDir dir;
  expect_error<std::runtime_error>([&] { read_depth_png(dir / "none.png", 0.001); }, "none.png: no such file");
  testing::write_text(dir / "text.png", "this is not a png at all");
  expect_error<std::runtime_error>([&] { read_depth_png(dir / "text.png", 0.001); }, "not a PNG");
  std::vector<uint16_t> v(64 * 64, 1000);
  const std::string png = encode_depth_png(64, 64, v);
  testing::write_text(dir / "cut.png", png.substr(0, png.size() / 2));
  expect_error<std::runtime_error>([&] { read_depth_png(dir / "cut.png", 0.001); }, "cut.png");
  std::vector<unsigned char> grey(16 * 16, 7);
  ASSERT_TRUE(stbi_write_png((dir / "8bit.png").c_str(), 16, 16, 1, grey.data(), 16));
  expect_error<std::runtime_error>([&] { read_depth_png(dir / "8bit.png", 0.001); }, "must be 16-bit");
  testing::write_text(dir / "ok.png", png);
  expect_error<std::invalid_argument>([&] { read_depth_png(dir / "ok.png", 0.0); }, "depth scale");
  EXPECT_THROW(encode_depth_png(3, 3, v), std::invalid_argument);
}

// A PNG whose IHDR says w x h at the given bit depth and colour type, followed
// by the image data of a real 1 x 1 picture (so only the header lies).
std::string png_claiming(uint32_t w, uint32_t h, int bit_depth = 16, int colour_type = 0) {
  std::string png = encode_depth_png(1, 1, std::vector<uint16_t>{7});
  for (int k = 0; k < 4; ++k) {
    png[16 + k] = static_cast<char>(w >> (24 - 8 * k));
    png[20 + k] = static_cast<char>(h >> (24 - 8 * k));
  }
  png[24] = static_cast<char>(bit_depth);
  png[25] = static_cast<char>(colour_type);
  return png;
}

TEST(DepthPng, HeadersThatLieAreNamedBeforeDecoding) {
  EXPECT_EQ(decode_depth_png(png_claiming(1, 1), 1.0).at(0, 0), 7.f);  // the unaltered picture
  expect_error<std::invalid_argument>([] { decode_depth_png(png_claiming(100000, 100000), 1.0); },
                                      "PNG header says 100000 x 100000 pixels (20.0 GB of 16-bit samples), more than "
                                      "its 68 bytes can hold");
  expect_error<std::invalid_argument>([] { decode_depth_png(png_claiming(0, 0), 1.0); },
                                      "PNG header says 0 x 0 pixels: no image");
  expect_error<std::invalid_argument>([] { decode_depth_png(png_claiming(5, 0), 1.0); }, "5 x 0 pixels: no image");
  expect_error<std::invalid_argument>([] { decode_depth_png(png_claiming(1u << 25, 1), 1.0); },
                                      "more than 16777216 on a side");
  expect_error<std::invalid_argument>([] { decode_depth_png(png_claiming(1, 1, 8), 1.0); }, "this one is 8-bit");
  expect_error<std::invalid_argument>([] { decode_depth_png(png_claiming(1, 1, 16, 2), 1.0); }, "this one has 3");
  expect_error<std::invalid_argument>([] { decode_depth_png(png_claiming(1, 1, 16, 3), 1.0); }, "colour type is 3");
  std::string no_ihdr = png_claiming(1, 1);
  no_ihdr[12] = 'X';
  expect_error<std::invalid_argument>([&] { decode_depth_png(no_ihdr, 1.0); }, "no 13-byte IHDR chunk first");
  expect_error<std::invalid_argument>([&] { decode_depth_png(no_ihdr.substr(0, 20), 1.0); }, "IHDR");
  // A header within the bound but data that does not hold it is the decoder's error.
  expect_error<std::invalid_argument>([] { decode_depth_png(png_claiming(100, 100), 1.0); }, "cannot decode PNG");
}

TEST(DepthPng, TheFileIsNamed) {
  TempDir dir;
  testing::write_text(dir / "big.png", png_claiming(100000, 100000));
  expect_error<std::runtime_error>([&] { read_depth_png(dir / "big.png", 0.001); }, "big.png: PNG header says 100000");
}

}  // namespace
}  // namespace coexplore
