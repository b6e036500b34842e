// Checked whole-file reads (core/input_file.hpp): folders, missing files, the size limit, special
// files (devices, FIFOs, sockets) refused from their type without blocking, symlink loops named,
// and the readers that use it refusing a folder or a device with a message instead of allocating.
#include "core/input_file.hpp"

#include <gtest/gtest.h>

#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>

#include "io/tns.hpp"
#include "motion/temp_dir.hpp"
#include "io/checkpoint_file.hpp"
#include "io/config_file.hpp"
#include "motion/text_io.hpp"

namespace rc::core {
namespace {

using rc::testing::fails_with;
using rc::testing::TempDir;

TEST(InputFile, ReadsAFileAndRefusesFoldersMissingFilesAndOversizedOnes) {
  TempDir dir;
  const std::string f = dir.write("a.txt", "hello\n");
  EXPECT_EQ(read_input_file(f, "a text"), "hello\n");
  EXPECT_TRUE(fails_with([&] { read_input_file(dir.path(), "a text"); }, {dir.path(), "is a folder", "expected a text"}));
  EXPECT_TRUE(fails_with([&] { read_input_file(dir.file("nope"), "a text"); }, {"nope", "cannot open: no such file"}));
  EXPECT_TRUE(fails_with([&] { read_input_file(f, "a text", 5); }, {"6 bytes, larger than the limit of 5 bytes"}));
  EXPECT_EQ(read_input_file(f, "a text", 6), "hello\n");
  EXPECT_TRUE(fails_with([&] { read_input_file("", "a text"); }, {"empty file name"}));
}

// Time a call takes, in seconds.
template <class F>
double seconds_of(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(InputFile, DevicesAreRefusedBeforeAnyRead) {
  // /dev/zero and /dev/urandom never end: refused from their type, not after reading to the limit.
  for (const char* dev : {"/dev/zero", "/dev/urandom", "/dev/null"}) {
    if (!std::filesystem::exists(dev)) continue;
    const double s = seconds_of([&] {
      EXPECT_TRUE(fails_with([&] { read_input_file(dev, "a text"); }, {dev, "is a character device, expected a text (a regular file)"}));
    });
    EXPECT_LT(s, 1.0) << dev;
    EXPECT_TRUE(fails_with([&] { check_input_file(dev, "a text"); }, {dev, "is a character device"}));
    EXPECT_EQ(read_input_head(dev, 8), "");
  }
}

TEST(InputFile, FifoIsRefusedWithoutBlocking) {
  TempDir dir;
  const std::string fifo = dir.file("pipe.bvh");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // No writer: a blocking open would wait for ever (the suite's timeout would catch it).
  EXPECT_TRUE(fails_with([&] { read_input_file(fifo, "a motion file"); }, {"pipe.bvh", "is a FIFO (named pipe), expected a motion file"}));
  EXPECT_TRUE(fails_with([&] { check_input_file(fifo, "a motion file"); }, {"pipe.bvh", "is a FIFO"}));
  EXPECT_EQ(read_input_head(fifo, 8), "");
}

TEST(InputFile, SocketIsRefused) {
  TempDir dir;
  const std::string path = dir.file("s.tns");
  sockaddr_un addr{};
  if (path.size() >= sizeof addr.sun_path) GTEST_SKIP() << "temporary path too long for a socket name";
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0);
  EXPECT_TRUE(fails_with([&] { io::read_tns(path); }, {"s.tns", "is a socket, expected a tns file"}));
  ::close(fd);
}

TEST(InputFile, SymlinkLoopIsNamedAndSymlinksAreFollowed) {
  TempDir dir;
  const std::string a = dir.file("a.ckpt"), b = dir.file("b.ckpt");
  std::filesystem::create_symlink(b, a);
  std::filesystem::create_symlink(a, b);
  EXPECT_TRUE(fails_with([&] { read_input_file(a, "a checkpoint"); }, {"a.ckpt", "symlink loop"}));
  EXPECT_TRUE(fails_with([&] { check_input_file(a, "a checkpoint"); }, {"a.ckpt", "symlink loop"}));
  EXPECT_TRUE(fails_with([&] { read_input_file(dir.file("gone"), "a checkpoint"); }, {"gone", "no such file"}));
  const std::string target = dir.write("t.txt", "through\n"), link = dir.file("l.txt");
  std::filesystem::create_symlink(target, link);
  EXPECT_EQ(read_input_file(link, "a text"), "through\n");
  EXPECT_EQ(read_input_head(link, 3), "thr");
}

TEST(InputFile, EveryReaderRefusesDevZeroAtOnce) {
  if (!std::filesystem::exists("/dev/zero")) GTEST_SKIP() << "no /dev/zero";
  const double s = seconds_of([] {
    EXPECT_TRUE(fails_with([] { io::read_tns("/dev/zero"); }, {"/dev/zero", "character device", "tns file"}));
    EXPECT_TRUE(fails_with([] { io::read_checkpoint_file("/dev/urandom"); }, {"/dev/urandom", "character device", "checkpoint"}));
    EXPECT_TRUE(fails_with([] { io::read_key_value_file("/dev/zero"); }, {"/dev/zero", "character device", "config file"}));
    EXPECT_TRUE(fails_with([] { motion::read_text_file("/dev/zero"); }, {"/dev/zero", "character device", "motion file"}));
  });
  EXPECT_LT(s, 1.0);
}

TEST(InputFile, EveryReaderRefusesAFolder) {
  TempDir dir;
  EXPECT_TRUE(fails_with([&] { io::read_tns(dir.path()); }, {"is a folder", "tns file"}));
  EXPECT_TRUE(fails_with([&] { io::read_checkpoint_file(dir.path()); }, {"is a folder", "checkpoint"}));
  EXPECT_TRUE(fails_with([&] { io::read_key_value_file(dir.path()); }, {"is a folder", "config file"}));
}

TEST(InputFile, OutputFolderMustNotBeAFile) {
  TempDir dir;
  const std::string f = dir.write("file", "x");
  EXPECT_TRUE(fails_with([&] { check_output_folder(f, "a run folder"); }, {"exists and is not a folder"}));
  EXPECT_NO_THROW(check_output_folder(dir.path(), "a run folder"));
  EXPECT_NO_THROW(check_output_folder(dir.file("new"), "a run folder"));
}

}  // namespace
}  // namespace rc::core
