#include "coexplore/io/point_cloud.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "coexplore/base/test/test_util.h"

namespace coexplore {
namespace {
using testing::expect_error;
using testing::TempDir;
using testing::write_text;

std::vector<Eigen::Vector3f> sample_points() {
  return {{0.f, 0.f, 0.f}, {1.5f, -2.25f, 3.125f}, {-1e-3f, 1e6f, 0.1f}, {7.f, 8.f, -9.f}};
}

void expect_same(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << i;
}

template <class T>
void put(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

TEST(Ply, RoundTripAsciiAndBinary) {
  TempDir dir;
  for (PlyFormat f : {PlyFormat::kAscii, PlyFormat::kBinaryLittleEndian}) {
    write_ply(dir / "c.ply", sample_points(), f);
    const PointCloud c = read_ply(dir / "c.ply");
    expect_same(c.points, sample_points());
    EXPECT_EQ(c.nonfinite, 0);
  }
}

TEST(Ply, BinaryDoublesOtherPropertiesAndElementsSkipped) {
  TempDir dir;
  // A face element (with a list) before the vertices, colour and a list on the vertex.
  std::string s =
      "ply\r\nformat binary_little_endian 1.0\r\ncomment test\r\nelement face 2\r\n"
      "property list uchar int vertex_indices\r\nelement vertex 2\r\nproperty uchar red\r\n"
      "property double x\r\nproperty double y\r\nproperty short tag\r\nproperty double z\r\n"
      "property list uchar float extra\r\nend_header\r\n";
  put<uint8_t>(s, 3); put<int32_t>(s, 0); put<int32_t>(s, 1); put<int32_t>(s, 2);
  put<uint8_t>(s, 1); put<int32_t>(s, 5);
  for (int k = 0; k < 2; ++k) {
    put<uint8_t>(s, 200);
    put<double>(s, 1.0 + k); put<double>(s, -2.0); put<int16_t>(s, 7); put<double>(s, 0.5 * k);
    put<uint8_t>(s, uint8_t(k)); for (int j = 0; j < k; ++j) put<float>(s, 9.f);
  }
  write_text(dir / "c.ply", s);
  const PointCloud c = read_ply(dir / "c.ply");
  expect_same(c.points, {{1.f, -2.f, 0.f}, {2.f, -2.f, 0.5f}});
}

TEST(Ply, AsciiWithFacesAndNanInf) {
  TempDir dir;
  write_text(dir / "c.ply",
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
             "property uchar red\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
             "1 2 3 255\nnan 0 0 1\n0 inf -inf 2\n3 0 1 2\n");
  const PointCloud c = read_ply(dir / "c.ply");
  ASSERT_EQ(c.points.size(), 3u);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(c.nonfinite, 2);
  EXPECT_TRUE(std::isnan(c.points[1].x()));
  EXPECT_TRUE(std::isinf(c.points[2].y()));
}

TEST(Ply, Errors) {
  TempDir dir;
  expect_error<std::runtime_error>([&] { read_ply(dir / "missing.ply"); }, "missing.ply: no such file");
  write_text(dir / "bad.ply", "PLY?\nformat ascii 1.0\nend_header\n");
  expect_error<std::runtime_error>([&] { read_ply(dir / "bad.ply"); }, "not a PLY file");
  write_text(dir / "be.ply", "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty float x\nend_header\n");
  expect_error<std::runtime_error>([&] { read_ply(dir / "be.ply"); }, "binary_big_endian");
  write_text(dir / "noend.ply", "ply\nformat ascii 1.0\nelement vertex 1\n");
  expect_error<std::runtime_error>([&] { read_ply(dir / "noend.ply"); }, "end_header");
  write_text(dir / "noz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n");
  expect_error<std::runtime_error>([&] { read_ply(dir / "noz.ply"); }, "no 'z' property");
  write_text(dir / "empty.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n");
  expect_error<std::runtime_error>([&] { read_ply(dir / "empty.ply"); }, "empty");
  write_text(dir / "allnan.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\nnan nan nan\n");
  expect_error<std::runtime_error>([&] { read_ply(dir / "allnan.ply"); }, "no finite points");
  write_text(dir / "word.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 two 3\n");
  expect_error<std::runtime_error>([&] { read_ply(dir / "word.ply"); }, "'two' is not a number");
  // Truncated bodies, ASCII and binary.
  write_text(dir / "ta.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n4 5\n");
  expect_error<std::runtime_error>([&] { read_ply(dir / "ta.ply"); }, "truncated");
  write_ply(dir / "tb.ply", sample_points(), PlyFormat::kBinaryLittleEndian);
  std::string bytes = testing::read_text(dir / "tb.ply");
  write_text(dir / "tb.ply", bytes.substr(0, bytes.size() - 5));
  expect_error<std::runtime_error>([&] { read_ply(dir / "tb.ply"); }, "truncated");
}

TEST(Pcd, RoundTripAsciiAndBinary) {
  TempDir dir;
  for (PcdFormat f : {PcdFormat::kAscii, PcdFormat::kBinary}) {
    write_pcd(dir / "c.pcd", sample_points(), f);
    const PointCloud c = read_pcd(dir / "c.pcd");
    expect_same(c.points, sample_points());
    expect_same(read_point_cloud(dir / "c.pcd").points, sample_points());
  }
}

TEST(Pcd, BinaryMixedLayoutAndNan) {
  TempDir dir;
  // rgb first, double z, a 3-count normal field between y and z, uint16 ring last.
  std::string s =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS rgb x y normal z ring\nSIZE 4 4 4 4 8 2\nTYPE U F F F F U\n"
      "COUNT 1 1 1 3 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA binary\n";
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int k = 0; k < 2; ++k) {
    put<uint32_t>(s, 0xffffff); put<float>(s, k == 0 ? 1.f : nan); put<float>(s, 2.f);
    put<float>(s, 0.f); put<float>(s, 0.f); put<float>(s, 1.f); put<double>(s, 3.5); put<uint16_t>(s, 4);
  }
  write_text(dir / "c.pcd", s);
  const PointCloud c = read_pcd(dir / "c.pcd");
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(1.f, 2.f, 3.5f));
  EXPECT_EQ(c.nonfinite, 1);
}

TEST(Pcd, AsciiCountsAndOrganisedSize) {
  TempDir dir;
  write_text(dir / "c.pcd",
             "VERSION .7\nFIELDS x y z normal_x\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 2\nWIDTH 2\nHEIGHT 2\n"
             "DATA ascii\n1 2 3 0 0\n4 5 6 0 0\nnan nan nan 0 0\n7 8 9 1 1\n");
  const PointCloud c = read_pcd(dir / "c.pcd");
  ASSERT_EQ(c.points.size(), 4u);  // no POINTS line: WIDTH * HEIGHT
  EXPECT_EQ(c.points[3], Eigen::Vector3f(7, 8, 9));
  EXPECT_EQ(c.nonfinite, 1);
}

TEST(Pcd, Errors) {
  TempDir dir;
  const std::string head = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\n";
  expect_error<std::runtime_error>([&] { read_pcd(dir / "missing.pcd"); }, "no such file");
  write_text(dir / "bad.pcd", "hello world\n1 2 3\n");
  expect_error<std::runtime_error>([&] { read_pcd(dir / "bad.pcd"); }, "not a PCD file");
  write_text(dir / "nodata.pcd", head);
  expect_error<std::runtime_error>([&] { read_pcd(dir / "nodata.pcd"); }, "no DATA line");
  write_text(dir / "comp.pcd", head + "DATA binary_compressed\n");
  expect_error<std::runtime_error>([&] { read_pcd(dir / "comp.pcd"); }, "binary_compressed");
  write_text(dir / "sizes.pcd", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nPOINTS 1\nDATA ascii\n1 2 3\n");
  expect_error<std::runtime_error>([&] { read_pcd(dir / "sizes.pcd"); }, "SIZE");
  write_text(dir / "noz.pcd", "FIELDS x y\nSIZE 4 4\nTYPE F F\nPOINTS 1\nDATA ascii\n1 2\n");
  expect_error<std::runtime_error>([&] { read_pcd(dir / "noz.pcd"); }, "no 'z' field");
  write_text(dir / "f2.pcd", "FIELDS x y z\nSIZE 2 4 4\nTYPE F F F\nPOINTS 1\nDATA ascii\n1 2 3\n");
  expect_error<std::runtime_error>([&] { read_pcd(dir / "f2.pcd"); }, "unsupported TYPE F SIZE 2");
  write_text(dir / "empty.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 0\nHEIGHT 1\nPOINTS 0\nDATA ascii\n");
  expect_error<std::runtime_error>([&] { read_pcd(dir / "empty.pcd"); }, "empty");
  write_text(dir / "ta.pcd", head + "DATA ascii\n1 2 3\n4 5 6\n7 8\n");
  expect_error<std::runtime_error>([&] { read_pcd(dir / "ta.pcd"); }, "truncated");
  write_text(dir / "tb.pcd", head + "DATA binary\n" + std::string(3 * 12 - 1, '\0'));
  expect_error<std::runtime_error>([&] { read_pcd(dir / "tb.pcd"); }, "truncated");
  write_text(dir / "inf.pcd", head + "DATA ascii\ninf 0 0\n0 -inf 0\nnan 1 1\n");
  expect_error<std::runtime_error>([&] { read_pcd(dir / "inf.pcd"); }, "no finite points");
  expect_error<std::runtime_error>([&] { read_point_cloud(dir / "c.xyz"); }, "unknown point cloud extension");
}

}  // namespace
}  // namespace coexplore
