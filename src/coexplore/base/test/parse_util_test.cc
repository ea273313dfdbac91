#include "coexplore/base/parse_util.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <stdexcept>

#include "coexplore/base/test/test_util.h"

namespace coexplore::io_detail {
namespace {
using testing::expect_error;
using testing::TempDir;

TEST(ReadWholeFile, SaysWhatTheSystemSays) {
  TempDir dir;
  expect_error<std::runtime_error>([&] { read_whole_file(dir / "none"); }, (dir / "none").string() + ": no such file");
  std::filesystem::create_symlink("loop2", dir / "loop1");
  std::filesystem::create_symlink("loop1", dir / "loop2");
  expect_error<std::runtime_error>([&] { read_whole_file(dir / "loop1"); },
                                   (dir / "loop1").string() + ": cannot open: Too many levels of symbolic links");
  std::filesystem::create_symlink("absent", dir / "dangling");
  expect_error<std::runtime_error>([&] { read_whole_file(dir / "dangling"); }, "dangling: no such file");
  expect_error<std::runtime_error>([&] { read_whole_file(dir.path()); }, "is a directory, expected a file");
  expect_error<std::runtime_error>([&] { read_whole_file("/dev/zero"); }, "/dev/zero: is not a regular file");
  testing::write_text(dir / "f", "abc");
  std::filesystem::create_symlink("f", dir / "link");
  EXPECT_EQ(read_whole_file(dir / "link"), "abc");
}

TEST(CheckCountFits, BoundsWithoutOverflow) {
  EXPECT_NO_THROW(check_count_fits(4, 3, 12, "x"));
  EXPECT_NO_THROW(check_count_fits(UINT64_MAX, 0, 0, "x"));  // items of no bytes always fit
  expect_error<std::invalid_argument>([] { check_count_fits(5, 3, 12, "el"); },
                                      "el: 5 items of 3 bytes need more than the 12 bytes left");
  // 2^62 * 4 wraps to 0 in 64 bits: must still fail.
  expect_error<std::invalid_argument>([] { check_count_fits(uint64_t{1} << 62, 4, 100, "el", "numbers"); },
                                      "4611686018427387904 items of 4 numbers need more than the 100 numbers left");
}

TEST(Printable, QuotesBinaryAndCutsLongText) {
  EXPECT_EQ(printable("DATA"), "DATA");
  EXPECT_EQ(printable(std::string_view("a\0b\x7f\xff", 5)), "a\\x00b\\x7f\\xff");
  EXPECT_EQ(printable(std::string(100, 'z'), 10), std::string(10, 'z') + "...");
  EXPECT_EQ(escape_control("a\nb\r\x7f caf\xc3\xa9"), "a\\x0ab\\x0d\\x7f caf\xc3\xa9");
}

}  // namespace
}  // namespace coexplore::io_detail
