#include "coexplore/base/atomic_file.h"

#include <gtest/gtest.h>

#include <csignal>
#include <ostream>
#include <sys/resource.h>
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

// `mkdir D/cells.ply` before a map run: the set must fail before it replaces
// anything, not after map.bt is already renamed.
TEST(AtomicFileSet, AFolderInTheWayFailsBeforeAnyRename) {
  TempDir dir;
  write_file_atomic(dir / "a", "old A");
  std::filesystem::create_directories(dir / "b");
  testing::expect_error<std::runtime_error>(
      [&] {
        AtomicFileSet set;
        set.stage(dir / "a", [](std::ostream& o) { o << "new A"; });
        set.stage(dir / "b", [](std::ostream& o) { o << "new B"; });
      },
      "cannot write " + (dir / "b").string() + ": Is a directory");
  EXPECT_EQ(testing::read_text(dir / "a"), "old A");
  // A folder appearing between staging and commit: still none renamed.
  testing::expect_error<std::runtime_error>(
      [&] {
        AtomicFileSet set;
        set.stage(dir / "a", [](std::ostream& o) { o << "new A"; });
        set.stage(dir / "c", [](std::ostream& o) { o << "new C"; });
        std::filesystem::create_directories(dir / "c");
        set.commit();
      },
      "cannot write " + (dir / "c").string() + ": Is a directory");
  EXPECT_EQ(testing::read_text(dir / "a"), "old A");
  EXPECT_EQ(entries(dir.path()), 3u);  // a, b/, c/: no temporaries
}

// The system's reason reaches the message. A full disk gives ENOSPC on the
// same path; a file size limit (EFBIG) is what a test can impose.
TEST(AtomicFile, TheSystemsReasonIsInTheMessage) {
  TempDir dir;
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  rlimit small = old;
  small.rlim_cur = 4096;
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message;
  try {
    write_file_atomic(dir / "big", std::string(1 << 20, 'x'));
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_EQ(message, "cannot write " + (dir / "big").string() + ": File too large");
  EXPECT_EQ(entries(dir.path()), 0u);
}

TEST(StaleTemporaries, OnlyDeadWritersTemporariesGo) {
  TempDir dir;
  EXPECT_TRUE(is_temporary_name(temporary_path_for(dir / "map.bt").filename().string()));
  for (const char* name : {"map.bt", ".map.bt", ".map.bt.tmp-", ".map.bt.tmp-12-", ".map.bt.tmp-x-1",
                           "map.bt.tmp-12-3", ".tmp-12-3", ".a.tmp-12-3x"}) {
    EXPECT_FALSE(is_temporary_name(name)) << name;
  }
  // A PID that cannot run (above any pid_max) stands for a killed writer.
  const std::string dead = ".timeseries.csv.tmp-999999999-4", alive = temporary_path_for(dir / "x").filename();
  const std::string other = ".y.tmp-1-0";  // PID 1 runs (init): another live writer
  for (const std::string& n : {dead, alive, other, std::string("summary.json")}) testing::write_text(dir / n, "t");
  std::filesystem::create_directories(dir / ".sub.tmp-999999999-1");  // a folder is never removed
  EXPECT_EQ(remove_stale_temporaries(dir.path()), 1);
  EXPECT_FALSE(std::filesystem::exists(dir / dead));
  for (const std::string& n : {alive, other, std::string("summary.json"), std::string(".sub.tmp-999999999-1")}) {
    EXPECT_TRUE(std::filesystem::exists(dir / n)) << n;
  }
  EXPECT_EQ(remove_stale_temporaries(dir / "missing"), 0);
}

}  // namespace
}  // namespace coexplore
