// io::write_file_atomic, the one writer of output files: the result is exactly the bytes, an
// existing file is replaced, no temporary file is left after success or failure, and concurrent
// writers of one path each use their own temporary file (the survivor is one complete version).
#include "io/atomic_file.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace rc::io
