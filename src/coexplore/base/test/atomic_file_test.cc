#include "coexplore/base/atomic_file.h"

#include <gtest/gtest.h>

#include <ostream>
#include <stdexcept>

#include "coexplore/base/test/test_util.h"

namespace coexplore {
namespace {
using testing::TempDir;

size_t entries(const std::filesystem::path& dir) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

TEST(AtomicFile, WritesAndReplaces) {
  TempDir dir;
  write_file_atomic(dir / "a.txt", "first");
  EXPECT_EQ(testing::read_text(dir / "a.txt"), "first");
  write_file_atomic(dir / "a.txt", [](std::ostream& o) { o << "second"; });
  EXPECT_EQ(testing::read_text(dir / "a.txt"), "second");
  EXPECT_EQ(entries(dir.path()), 1u);  // no temporaries left
}

TEST(AtomicFile, WriterFailureLeavesTargetAndNoTemporary) {
  TempDir dir;
  write_file_atomic(dir / "a.txt", "keep");
  EXPECT_THROW(write_file_atomic(dir / "a.txt",
                                 [](std::ostream& o) {
                                   o << "partial";
                                   throw std::runtime_error("boom");
                                 }),
               std::runtime_error);
  EXPECT_EQ(testing::read_text(dir / "a.txt"), "keep");
  EXPECT_EQ(entries(dir.path()), 1u);
}

TEST(AtomicFile, MissingFolderIsAnError) {
  TempDir dir;
  testing::expect_error<std::runtime_error>([&] { write_file_atomic(dir / "no/such/dir/a.txt", "x"); },
                                            "cannot write");
}

TEST(AtomicFileSet, AllOrNothing) {
  TempDir dir;
  {
    AtomicFileSet set;
    set.stage(dir / "a", [](std::ostream& o) { o << "A"; });
    EXPECT_THROW(set.stage(dir / "b", [](std::ostream&) { throw std::runtime_error("fail"); }), std::runtime_error);
  }  // destroyed without commit
  EXPECT_EQ(entries(dir.path()), 0u);
  AtomicFileSet set;
  set.stage(dir / "a", [](std::ostream& o) { o << "A"; });
  set.stage(dir / "b", [](std::ostream& o) { o << "B"; });
  EXPECT_FALSE(std::filesystem::exists(dir / "a"));
  set.commit();
  EXPECT_EQ(testing::read_text(dir / "a"), "A");
  EXPECT_EQ(testing::read_text(dir / "b"), "B");
  EXPECT_EQ(entries(dir.path()), 2u);
}

}  // namespace
}  // namespace coexplore
