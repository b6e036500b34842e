// Every command that tells a file's kind from its extension reads it in any case: convert's
// input and output, inspect, render's figure and crosscheck's --out (predict and export are in
// predict_command_test.cpp, which has a model). The rule itself: tests/core/file_extension_test.cpp.
#include <gtest/gtest.h>

#include "app/motion_cli.hpp"
#include "motion/bvh.hpp"
#include "motion/csv_motion.hpp"

namespace rc::testing {
namespace {

// Three frames of H3.6M expmap text (99 values): the root moves, every rotation is small.
std::string small_expmap_text() {
  std::string text;
  for (int f = 0; f < 3; ++f) {
    for (int k = 0; k < 99; ++k) {
      if (k) text += ',';  // appended: GCC 12 warns falsely on "literal" + std::string
      text += std::to_string(k < 3 ? 10.0 * f + k : 0.001 * (k % 13) * (f + 1));
    }
    text += "\n";
  }
  return text;
}

TEST(ExtensionCase, ConvertInspectAndRenderReadCapitalisedNames) {
  RC_REQUIRE_BINARY();
  TempDir t;
  const std::string txt = t.write("CLIP.TXT", small_expmap_text());
  CliResult r = run_reschunk(t, {"convert", "--in", txt, "--out", t.file("clip.CSV")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(motion::read_csv_motion(t.file("clip.CSV")).rows, 3);
  r = run_reschunk(t, {"convert", "--in", t.file("clip.CSV"), "--out", t.file("clip.Bvh")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(motion::read_bvh(t.file("clip.Bvh")).frames, 3);
  r = run_reschunk(t, {"convert", "--in", t.file("clip.Bvh"), "--out", t.file("copy.BVH")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("channels per frame, as in"), std::string::npos) << r.output;  // BVH kept as read

  const std::pair<std::string, std::string> inspected[] = {
      {"CLIP.TXT", "format: expmap text"}, {"clip.CSV", "format: CSV motion table"}, {"copy.BVH", "format: BVH"}};
  for (const auto& [name, format] : inspected) {
    r = run_reschunk(t, {"inspect", t.file(name)});
    ASSERT_EQ(r.status, 0) << name << ": " << r.output;
    EXPECT_NE(r.output.find(format), std::string::npos) << name << ": " << r.output;
  }

  r = run_reschunk(t, {"render", "--bvh", t.file("copy.BVH"), "--out", t.file("fig.SVG")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(read_all(t.file("fig.SVG")).rfind("<?xml", 0), 0u);
}

TEST(ExtensionCase, CrosscheckWritesNpzForACapitalisedName) {
  RC_REQUIRE_BINARY();
  TempDir t;
  const CliResult r = run_reschunk(t, {"crosscheck", golden_dir() + "/j2_t6_n6.tns", "--out", t.file("r.NPZ")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(read_all(t.file("r.NPZ")).rfind("PK\x03\x04", 0), 0u);  // a zip archive, not tns text
}

}  // namespace
}  // namespace rc::testing
