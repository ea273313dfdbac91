#include "coexplore/io/depth_png.h"

#include <gtest/gtest.h>

#include <stb_image_write.h>

#include "coexplore/base/test/test_util.h"

namespace coexplore {
namespace {
using testing::expect_error;
using testing::TempDir;

TEST(DepthPng, RoundTripWithScaleAndZeros) {
  TempDir dir;
  const int w = 300, h = 250;  // > 64 KiB of scanlines: several stored deflate blocks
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

}  // namespace
}  // namespace coexplore
