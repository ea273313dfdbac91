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

const std::string kPlyXyz = "property float x\nproperty float y\nproperty float z\n";

// Hostile headers: every count is bounded by the bytes the file holds, before
// the reader loops or allocates (a hang, a crash or an allocation of exabytes otherwise).
TEST(Ply, CountsBeyondTheFileFailFast) {
  std::string one_point;
  put<float>(one_point, 1.f); put<float>(one_point, 2.f); put<float>(one_point, 3.f);
  // 1e18 instances of an element with a property: more than the file can hold.
  expect_error<std::invalid_argument>([&] {
    parse_ply("ply\nformat binary_little_endian 1.0\nelement junk 1000000000000000000\nproperty uchar a\n"
              "element vertex 1\n" + kPlyXyz + "end_header\n" + one_point);
  }, "truncated data: element 'junk': 1000000000000000000 items of 1 bytes need more than the 12 bytes left");
  expect_error<std::invalid_argument>([&] {
    parse_ply("ply\nformat ascii 1.0\nelement vertex 1000000000000000000\n" + kPlyXyz + "end_header\n1 2 3\n");
  }, "need more than the 3 numbers left");
  // Without properties an element takes no bytes at all, however many it declares.
  const PointCloud c = parse_ply("ply\nformat binary_little_endian 1.0\nelement junk 1000000000000000000\n"
                                 "element vertex 1\n" + kPlyXyz + "end_header\n" + one_point);
  expect_same(c.points, {{1.f, 2.f, 3.f}});
  // A uint64 list length of 2^63 (whose byte count wraps to 0 in 64 bits).
  std::string list = one_point;
  put<uint64_t>(list, uint64_t{1} << 63);
  expect_error<std::invalid_argument>([&] {
    parse_ply("ply\nformat binary_little_endian 1.0\nelement vertex 1\n" + kPlyXyz +
              "property list uint64 float junk\nend_header\n" + list);
  }, "truncated data: 1 'vertex' elements declared, file ends in vertex 0");
  for (const char* n : {"9223372036854775808", "-1", "2.5", "nan"}) {
    expect_error<std::invalid_argument>([&] {
      parse_ply("ply\nformat ascii 1.0\nelement vertex 1\n" + kPlyXyz +
                "property list uint64 float junk\nend_header\n1 2 3 " + n + " 7\n");
    }, "vertex");
  }
}

TEST(Ply, TrailingDataIsRejected) {
  std::string body;
  for (int k = 0; k < 3; ++k) { put<float>(body, 1.f); put<float>(body, 2.f); put<float>(body, 3.f); }
  const std::string head = "ply\nformat binary_little_endian 1.0\nelement vertex 2\n" + kPlyXyz + "end_header\n";
  expect_error<std::invalid_argument>([&] { parse_ply(head + body); },
                                      "trailing data after the declared elements (2 'vertex'): 12 bytes left");
  EXPECT_EQ(parse_ply(head + body.substr(0, 24)).points.size(), 2u);
  const std::string ascii = "ply\nformat ascii 1.0\nelement vertex 1\n" + kPlyXyz + "end_header\n";
  expect_error<std::invalid_argument>([&] { parse_ply(ascii + "1 2 3\n4 5 6\n"); }, "trailing data");
  EXPECT_EQ(parse_ply(ascii + "1 2 3\n\n  \n").points.size(), 1u);  // whitespace is not data
  // A face element after the vertices is read (and its end checked), not ignored.
  expect_error<std::invalid_argument>([&] {
    parse_ply("ply\nformat ascii 1.0\nelement vertex 1\n" + kPlyXyz +
              "element face 1\nproperty list uchar int vertex_indices\nend_header\n1 2 3\n3 0 0\n");
  }, "truncated data: 1 'face' elements declared, file ends in face 0");
  expect_error<std::invalid_argument>([&] {
    parse_ply("ply\nformat ascii 1.0\nelement vertex 1\n" + kPlyXyz + "element vertex 1\n" + kPlyXyz +
              "end_header\n1 2 3\n1 2 3\n");
  }, "two 'vertex' elements");
}

TEST(Ply, TheErrorNamesTheFile) {
  TempDir dir;
  write_text(dir / "t.ply", "ply\nformat ascii 1.0\nelement vertex 1\n" + kPlyXyz + "end_header\n1 2 3 4\n");
  expect_error<std::runtime_error>([&] { read_ply(dir / "t.ply"); }, "t.ply: trailing data");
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

const std::string kPcdXyz = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";

TEST(Pcd, CountsBeyondTheFileFailFast) {
  const std::string twelve(12, '\0');
  // 2^62 points of 12 bytes (whose byte count wraps to 2^63 * 6 in 64 bits).
  expect_error<std::invalid_argument>([&] {
    parse_pcd(kPcdXyz + "POINTS 4611686018427387904\nDATA binary\n" + twelve);
  }, "truncated data: 4611686018427387904 points of 12 bytes need more than the 12 bytes left");
  expect_error<std::invalid_argument>([&] {
    parse_pcd(kPcdXyz + "WIDTH 1\nHEIGHT 1\nPOINTS 4611686018427387904\nDATA binary\n" + twelve);
  }, "POINTS 4611686018427387904 differs from WIDTH 1 x HEIGHT 1 = 1");
  expect_error<std::invalid_argument>([&] {
    parse_pcd(kPcdXyz + "POINTS 1000000000000\nDATA ascii\n1 2 3\n");
  }, "truncated data: POINTS: 1000000000000 items of 3 numbers need more than the 3 numbers left");
  expect_error<std::invalid_argument>([&] {
    parse_pcd("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 4611686018427387904\nPOINTS 1\nDATA binary\n" + twelve);
  }, "field 'z' has COUNT 4611686018427387904, more than the 12 bytes of data");
  expect_error<std::invalid_argument>([&] {
    parse_pcd(kPcdXyz + "WIDTH 4611686018427387904\nHEIGHT 4\nDATA binary\n" + twelve);
  }, "overflows");
}

TEST(Pcd, WidthTimesHeightMustBePoints) {
  std::string body;
  for (int k = 0; k < 4; ++k) { put<float>(body, 1.f); put<float>(body, 2.f); put<float>(body, float(k)); }
  expect_error<std::invalid_argument>([&] { parse_pcd(kPcdXyz + "WIDTH 10\nHEIGHT 10\nPOINTS 4\nDATA binary\n" + body); },
                                      "POINTS 4 differs from WIDTH 10 x HEIGHT 10 = 100");
  EXPECT_EQ(parse_pcd(kPcdXyz + "WIDTH 2\nHEIGHT 2\nPOINTS 4\nDATA binary\n" + body).points.size(), 4u);
  EXPECT_EQ(parse_pcd(kPcdXyz + "WIDTH 4\nPOINTS 4\nDATA binary\n" + body).points.size(), 4u);  // HEIGHT 1
  EXPECT_EQ(parse_pcd(kPcdXyz + "POINTS 4\nDATA binary\n" + body).points.size(), 4u);
  // More data than the points declared.
  expect_error<std::invalid_argument>([&] { parse_pcd(kPcdXyz + "POINTS 3\nDATA binary\n" + body); },
                                      "trailing data: 3 points of 12 bytes, but 48 bytes of data");
  expect_error<std::invalid_argument>([&] { parse_pcd(kPcdXyz + "POINTS 1\nDATA ascii\n1 2 3\n4 5 6\n"); },
                                      "trailing data after the 1 declared points");
}

TEST(Pcd, BinaryBytesAreNeverEchoed) {
  std::string body;
  for (int k = 0; k < 50; ++k) put<double>(body, 1e300 * k);
  try {
    parse_pcd(kPcdXyz + "WIDTH 1\nPOINTS 1\n" + body);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("PCD header has no DATA line"), std::string::npos) << m;
    EXPECT_LT(m.size(), 80u) << m;
    for (unsigned char c : m) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << m;
  }
  // An unknown keyword is quoted, cut short.
  expect_error<std::invalid_argument>([&] { parse_pcd(kPcdXyz + "BOGUS" + std::string(100, 'a') + " 1\n"); },
                                      "line 6: unknown PCD header keyword 'BOGUS" + std::string(35, 'a') + "...'");
}

}  // namespace
}  // namespace coexplore

