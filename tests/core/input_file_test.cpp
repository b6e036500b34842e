// Checked whole-file reads (core/input_file.hpp): folders, missing files, the size limit, and
// the readers that use it refusing a folder with a message instead of allocating.
#include "core/input_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "io/tns.hpp"
#include "motion/temp_dir.hpp"
#include "io/checkpoint_file.hpp"
#include "io/config_file.hpp"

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

TEST(InputFile, DevicesAreReadUpToTheLimit) {
  if (!std::filesystem::exists("/dev/zero")) GTEST_SKIP() << "no /dev/zero";
  EXPECT_TRUE(fails_with([&] { read_input_file("/dev/zero", "a text", 3 << 20); }, {"/dev/zero", "larger than the limit"}));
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
