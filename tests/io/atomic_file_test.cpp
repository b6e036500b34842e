// io::write_file_atomic, the one writer of output files: the result is exactly the bytes, an
// existing file is replaced, no temporary file is left after success or failure, and concurrent
// writers of one path each use their own temporary file (the survivor is one complete version).
#include "io/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "core/error.hpp"
#include "motion/temp_dir.hpp"

namespace rc::io {
namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

size_t entries_in(const std::string& dir) {
  return static_cast<size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(AtomicFile, WritesReplacesAndLeavesNoTemporary) {
  rc::testing::TempDir dir;
  const std::string path = dir.file("out.bin");
  const std::string bytes("a\0b\nc", 5);
  write_file_atomic(path, bytes);
  EXPECT_EQ(slurp(path), bytes);
  write_file_atomic(path, "");
  EXPECT_EQ(slurp(path), "");
  write_file_atomic(path, "second");
  EXPECT_EQ(slurp(path), "second");
  EXPECT_EQ(entries_in(dir.file("")), 1u);
}

TEST(AtomicFile, FailuresNamePathAndLeaveNothing) {
  rc::testing::TempDir dir;
  // Missing folder: the temporary file cannot be created.
  try {
    write_file_atomic(dir.file("no_such_dir/out.txt"), "x");
    FAIL();
  } catch (const rc::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_dir/out.txt"), std::string::npos) << e.what();
  }
  // The target is a non-empty folder: the rename fails after the bytes were written.
  fs::create_directories(dir.file("target/inner"));
  EXPECT_THROW(write_file_atomic(dir.file("target"), "x"), rc::Error);
  EXPECT_TRUE(fs::is_directory(dir.file("target")));
  EXPECT_EQ(entries_in(dir.file("")), 1u);   // only "target": the temporary file was removed
}

TEST(AtomicFile, ConcurrentWritersOfOnePathDoNotShareATemporary) {
  rc::testing::TempDir dir;
  const std::string path = dir.file("shared.txt");
  const int kWriters = 4, kRounds = 25;
  std::vector<std::string> versions;
  for (int w = 0; w < kWriters; ++w) versions.push_back(std::string(20000, static_cast<char>('a' + w)));
  std::vector<std::thread> threads;
  for (int w = 0; w < kWriters; ++w) {
    threads.emplace_back([&, w] {
      for (int r = 0; r < kRounds; ++r) write_file_atomic(path, versions[static_cast<size_t>(w)]);
    });
  }
  for (auto& t : threads) t.join();
  const std::string survivor = slurp(path);
  bool complete = false;
  for (const auto& v : versions) complete = complete || survivor == v;
  EXPECT_TRUE(complete) << "the file is not one writer's complete content (" << survivor.size() << " bytes)";
  EXPECT_EQ(entries_in(dir.file("")), 1u);
}

// The output rules of atomic_file.hpp, one case each.
std::string refusal(const std::string& path) {
  try {
    check_output_path(path);
  } catch (const rc::Error& e) {
    return e.what();
  }
  return "";
}

TEST(AtomicFile, SymlinkIsWrittenThroughNeverReplaced) {
  rc::testing::TempDir dir;
  fs::create_directories(dir.file("real"));
  fs::create_symlink("real/target.txt", dir.file("link.txt"));   // dangling: the target is created
  write_file_atomic(dir.file("link.txt"), "one");
  EXPECT_TRUE(fs::is_symlink(dir.file("link.txt")));
  EXPECT_EQ(slurp(dir.file("real/target.txt")), "one");
  fs::create_symlink("link.txt", dir.file("link2.txt"));         // a chain of links
  write_file_atomic(dir.file("link2.txt"), "two");
  EXPECT_TRUE(fs::is_symlink(dir.file("link2.txt")));
  EXPECT_TRUE(fs::is_symlink(dir.file("link.txt")));
  EXPECT_EQ(slurp(dir.file("real/target.txt")), "two");
  EXPECT_EQ(entries_in(dir.file("real")), 1u);
}

TEST(AtomicFile, RefusesFoldersFifosLoopsAndMissingFolders) {
  rc::testing::TempDir dir;
  fs::create_directories(dir.file("folder"));
  EXPECT_NE(refusal(dir.file("folder")).find("is a folder"), std::string::npos) << refusal(dir.file("folder"));
  ASSERT_EQ(::mkfifo(dir.file("fifo").c_str(), 0600), 0);
  EXPECT_NE(refusal(dir.file("fifo")).find("FIFO"), std::string::npos) << refusal(dir.file("fifo"));
  EXPECT_THROW(write_file_atomic(dir.file("fifo"), "x"), rc::Error);
  EXPECT_EQ(fs::status(dir.file("fifo")).type(), fs::file_type::fifo);   // not replaced
  fs::create_symlink("fifo", dir.file("to_fifo"));
  EXPECT_NE(refusal(dir.file("to_fifo")).find("FIFO (named pipe) (through symbolic links)"), std::string::npos);
  fs::create_symlink("loop_b", dir.file("loop_a"));
  fs::create_symlink("loop_a", dir.file("loop_b"));
  EXPECT_NE(refusal(dir.file("loop_a")).find("loop of symbolic links"), std::string::npos) << refusal(dir.file("loop_a"));
  EXPECT_NE(refusal(dir.file("missing/out.txt")).find("does not exist"), std::string::npos);
  EXPECT_NE(refusal("").find("empty"), std::string::npos);
  EXPECT_EQ(refusal(dir.file("new.txt")), "");
  EXPECT_EQ(refusal("-"), "");
  EXPECT_EQ(refusal("/dev/stdout"), "");
}

TEST(AtomicFile, CharacterDeviceIsWrittenInPlace) {
  if (!fs::exists("/dev/null")) GTEST_SKIP() << "no /dev/null";
  write_file_atomic("/dev/null", "discarded");
  EXPECT_EQ(fs::status("/dev/null").type(), fs::file_type::character);
  for (const auto& e : fs::directory_iterator("/dev"))   // no temporary file next to it
    EXPECT_EQ(e.path().filename().string().rfind("null.tmp-", 0), std::string::npos) << e.path();
}

TEST(AtomicFile, LongestLegalNameKeepsItsTemporaryWithinNameMax) {
  rc::testing::TempDir dir;
  for (size_t len : {234u, 235u, 250u, 255u}) {
    const std::string path = dir.file(std::string(len, 'n'));
    write_file_atomic(path, "ok");
    EXPECT_EQ(slurp(path), "ok") << len;
    fs::remove(path);
  }
  EXPECT_EQ(entries_in(dir.file("")), 0u);
}

TEST(AtomicFile, RemovesOnlyItsOwnStaleTemporaries) {
  rc::testing::TempDir dir;
  const std::string path = dir.file("last.ckpt");
  for (const char* name : {"last.ckpt.tmp-0123456789abcdef", "last.ckpt.tmp-fedcba9876543210", "last.ckpt.tmp-notours",
                           "last.ckpt.tmp-0123456789abcdef0", "other.ckpt.tmp-0123456789abcdef", "last.ckpt"})
    std::ofstream(dir.file(name)) << "x";
  EXPECT_EQ(remove_stale_temporaries(path), 2);
  EXPECT_FALSE(fs::exists(dir.file("last.ckpt.tmp-0123456789abcdef")));
  EXPECT_FALSE(fs::exists(dir.file("last.ckpt.tmp-fedcba9876543210")));
  EXPECT_EQ(entries_in(dir.file("")), 4u);
  const std::string long_name = dir.file(std::string(250, 'l'));   // the cut name's temporaries
  std::ofstream(dir.file(std::string(234, 'l') + ".tmp-0123456789abcdef")) << "x";
  EXPECT_EQ(remove_stale_temporaries(long_name), 1);
}

}  // namespace
}  // namespace rc::io
