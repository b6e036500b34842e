// Tests for src/app/convert_command.cpp and src/app/inspect_command.cpp: BVH -> expmap text and
// CSV, expmap text -> CSV -> expmap text losslessly, inspect's summary, and refusals.
#include <gtest/gtest.h>

#include <cmath>

#include "app/motion_cli.hpp"
#include "motion/bvh_writer.hpp"
#include "motion/clip.hpp"

namespace rc::motion {
namespace {

using rc::testing::TempDir;

TEST(ConvertCommand, ExpmapTextToCsvAndBackIsLossless) {
  RC_REQUIRE_BINARY();
  TempDir t;
  std::string text;
  for (int f = 0; f < 4; ++f) {
    for (int k = 0; k < 99; ++k) {
      if (k) text += ',';
      text += std::to_string(0.0123456789 * (f * 99 + k) - 1.5);
    }
    text += "\n";
  }
  const std::string in = t.write("clip.txt", text);
  const std::string csv = t.file("clip.csv"), back = t.file("back.txt");
  auto r = rc::testing::run_reschunk(t, {"convert", "--in", in, "--out", csv});
  ASSERT_EQ(r.status, 0) << r.output;
  const CsvTable table = read_csv_motion(csv);
  EXPECT_EQ(table.columns[3], "Hips_rx");
  EXPECT_EQ(table.rows, 4);
  r = rc::testing::run_reschunk(t, {"convert", "--in", csv, "--out", back});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(read_expmap_text(back, 99).data, read_expmap_text(in, 99).data);
  // --to overrides the extension.
  r = rc::testing::run_reschunk(t, {"convert", "--in", in, "--out", t.file("x.dat"), "--to", "csv"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(read_csv_motion(t.file("x.dat")).columns.size(), 99u);
  EXPECT_TRUE(rc::testing::refused_with(t, {"convert", "--in", in, "--out", t.file("y.txt"), "--to", "json"}, "expmap or csv"));
  EXPECT_FALSE(std::filesystem::exists(t.file("y.txt")));
}

// The output format follows the extension (or --to); a .bvh name holds BVH, never expmap text.
TEST(ConvertCommand, OutputFormatFollowsTheExtension) {
  RC_REQUIRE_BINARY();
  TempDir t;
  std::string text;
  for (int f = 0; f < 3; ++f) {
    for (int k = 0; k < 99; ++k) {
      if (k) text += ',';
      text += std::to_string(k < 3 ? 10.0 * f + k : 0.01 * (f + 1) * (k % 11) - 0.04);
    }
    text += "\n";
  }
  const std::string in = t.write("clip.txt", text);
  auto r = rc::testing::run_reschunk(t, {"convert", "--in", in, "--out", t.file("clip.bvh")});
  ASSERT_EQ(r.status, 0) << r.output;
  const BvhFile b = read_bvh(t.file("clip.bvh"));
  EXPECT_EQ(b.joints.size(), 32u);
  EXPECT_EQ(b.frames, 3);
  EXPECT_EQ(b.frame_time, 0.02);  // --fps 50 by default for expmap text
  EXPECT_EQ(b.joints[1].offset, h36m_skeleton().offsets[1]);
  // .BVH in capitals, and --fps.
  r = rc::testing::run_reschunk(t, {"convert", "--in", in, "--out", t.file("caps.BVH"), "--fps", "25"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(read_bvh(t.file("caps.BVH")).frame_time, 0.04);
  // Back to expmap text: the same rotations (as matrices) and root values.
  r = rc::testing::run_reschunk(t, {"convert", "--in", t.file("clip.bvh"), "--out", t.file("back.txt")});
  ASSERT_EQ(r.status, 0) << r.output;
  const Clip a = load_clip(in), c = load_clip(t.file("back.txt"));
  for (int64_t f = 0; f < 3; ++f) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(c.root_position[static_cast<size_t>(f)][static_cast<size_t>(k)], a.root_position[static_cast<size_t>(f)][static_cast<size_t>(k)], 1e-12);
    for (int j = 0; j < 32; ++j) {
      const Mat3 x = expmap_to_rotmat(a.rotation(f, j)), y = expmap_to_rotmat(c.rotation(f, j));
      for (size_t i = 0; i < 9; ++i) EXPECT_NEAR(x[i], y[i], 1e-12) << f << " " << j;
    }
  }
  // Unsupported combinations: an extension that names another format than --to, an unknown
  // extension without --to, a CSV of unknown joint names (no bones) to BVH. No file is left.
  EXPECT_TRUE(rc::testing::refused_with(t, {"convert", "--in", in, "--out", t.file("x.bvh"), "--to", "expmap"},
                                        "--to expmap but --out"));
  EXPECT_FALSE(std::filesystem::exists(t.file("x.bvh")));
  EXPECT_TRUE(rc::testing::refused_with(t, {"convert", "--in", in, "--out", t.file("x.motion")},
                                        "cannot tell the output format"));
  const std::string csv = t.write("u.csv", "root_x,root_y,root_z,a_rx,a_ry,a_rz,b_rx,b_ry,b_rz\n1,2,3,0,0,0,0,0,0\n");
  EXPECT_TRUE(rc::testing::refused_with(t, {"convert", "--in", csv, "--out", t.file("u.bvh")}, "2 roots"));
  EXPECT_FALSE(std::filesystem::exists(t.file("u.bvh")));
  // A CSV clip of the H3.6M skeleton becomes the same BVH as its expmap text.
  r = rc::testing::run_reschunk(t, {"convert", "--in", in, "--out", t.file("clip.csv")});
  ASSERT_EQ(r.status, 0) << r.output;
  r = rc::testing::run_reschunk(t, {"convert", "--in", t.file("clip.csv"), "--out", t.file("fromcsv.bvh")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(rc::testing::read_all(t.file("fromcsv.bvh")), rc::testing::read_all(t.file("clip.bvh")));
}

TEST(ConvertCommand, BvhToBvhKeepsTheFileAndStaticRootsAreNamed) {
  RC_REQUIRE_BINARY();
  TempDir t;
  const std::string text =
      "HIERARCHY\nROOT joint_Root\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      " JOINT Hips\n {\n  OFFSET 0 90 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "  End Site\n  {\n   OFFSET 0 -45 0\n  }\n }\n}\nMOTION\nFrames: 2\nFrame Time: 0.04\n"
      "0 0 0 0 0 0 0 90 0 0 0 0\n0 0 0 0 0 0 5 91 -2 90 0 0\n";
  const std::string in = t.write("static.bvh", text);
  auto r = rc::testing::run_reschunk(t, {"convert", "--in", in, "--out", t.file("same.bvh")});
  ASSERT_EQ(r.status, 0) << r.output;
  const BvhFile a = parse_bvh(text, "a"), b = read_bvh(t.file("same.bvh"));
  EXPECT_EQ(b.motion, a.motion);
  EXPECT_EQ(b.joints[1].channels, a.joints[1].channels);
  // To CSV: stderr says which joint carries the root translation.
  r = rc::testing::run_reschunk(t, {"convert", "--in", in, "--out", t.file("s.csv")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("ROOT 'joint_Root' has constant position channels; the clip's root translation is that of joint 'Hips'"),
            std::string::npos)
      << r.output;
  const CsvTable s = read_csv_motion(t.file("s.csv"));
  ASSERT_EQ(s.rows, 2);
  EXPECT_EQ(s.data[9 + 0], 5.0);  // frame 1: Hips' displacement from its OFFSET (0, 90, 0)
  EXPECT_EQ(s.data[9 + 1], 1.0);
  EXPECT_EQ(s.data[9 + 2], -2.0);
  // Expmap text holds only the H3.6M and CMU skeletons: refused at once, nothing written.
  r = rc::testing::run_reschunk(t, {"convert", "--in", in, "--out", t.file("s.txt")});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("static.bvh: the clip's skeleton (2 joints, first 'joint_Root') is neither H3.6M's"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("write .bvh or .csv instead"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(t.file("s.txt")));
}

TEST(ConvertCommand, BvhToCsvMatchesTheLibrary) {
  RC_REQUIRE_BINARY();
  const std::string in = rc::testing::shared_dir() + "/data/bvh/131_01.bvh";
  RC_REQUIRE_PATH(in);
  TempDir t;
  const std::string out = t.file("131.csv");
  const auto r = rc::testing::run_reschunk(t, {"convert", "--in", in, "--out", out});
  ASSERT_EQ(r.status, 0) << r.output;
  const CsvTable got = read_csv_motion(out);
  EXPECT_EQ(got.rows, 994);
  EXPECT_EQ(got.data, clip_to_csv(load_clip(in)).data);
}

TEST(InspectCommand, SummarisesEachFormat) {
  RC_REQUIRE_BINARY();
  TempDir t;
  const std::string txt = t.write("a.txt", "1,2,3,0.5,0,0\n1,2,4,nan,0,0\n");
  auto r = rc::testing::run_reschunk(t, {"inspect", txt});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("frames: 2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("non-finite values: 1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("[1, 4]"), std::string::npos) << r.output;  // root position range
  const std::string bvh = rc::testing::shared_dir() + "/data/bvh/sample.bvh";
  RC_REQUIRE_PATH(bvh);
  r = rc::testing::run_reschunk(t, {"inspect", bvh});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("joints: 19 (+5 End Sites)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("frames: 743"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("non-finite values: 0"), std::string::npos) << r.output;
  // sample.bvh's position channels repeat the OFFSETs except the root's: only Hips moves.
  EXPECT_NE(r.output.find("joints whose position channels vary: Hips\n"), std::string::npos) << r.output;
  const std::string bad = t.write("b.txt", "1,2\n1,x\n");
  EXPECT_TRUE(rc::testing::refused_with(t, {"inspect", bad}, bad + ":2"));
  r = rc::testing::run_reschunk(t, {"inspect", t.file("c.xyz")});
  EXPECT_EQ(r.status, 2);
}

// Columns line up whatever the joint names' length, -0 prints as 0, and a weights blob names the
// skeleton it is for.
TEST(InspectCommand, AlignedColumnsNoMinusZeroAndTheBlobsSkeleton) {
  RC_REQUIRE_BINARY();
  TempDir t;
  const std::string bvh = t.write("long.bvh",
                                  "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n"
                                  " JOINT RightHandIndexSite_long_name\n {\n  OFFSET 0 1 0\n  CHANNELS 3 Zrotation Yrotation Xrotation\n"
                                  "  End Site\n  {\n   OFFSET 0 1 0\n  }\n }\n}\nMOTION\nFrames: 2\nFrame Time: 0.04\n"
                                  "-0 1 2 -0 0 5\n0 1 2 -0 0 6\n");
  auto r = rc::testing::run_reschunk(t, {"inspect", bvh});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("-0"), std::string::npos) << r.output;
  const size_t header = r.output.find("joint ");
  ASSERT_NE(header, std::string::npos) << r.output;
  auto line_at = [&](size_t p) { return r.output.substr(p, r.output.find('\n', p) - p); };
  const std::string h = line_at(header);
  const std::string row = line_at(r.output.find("RightHandIndexSite_long_name"));
  // Each column starts at the same place in the header and the row with the long name.
  EXPECT_EQ(h.find("parent"), row.find("Hips")) << h << "\n" << row;
  EXPECT_EQ(h.find("channels"), row.find("ZrYrXr")) << h << "\n" << row;
  EXPECT_EQ(h.find("rotation range"), row.find("[0, 6]")) << h << "\n" << row;
  r = rc::testing::run_reschunk(t, {"inspect", rc::testing::source_dir() + "/docs/models/cmu.rcb"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("\nskeleton: CMU (24 of its 38 joints modelled; input: 117-value expmap text"), std::string::npos) << r.output;
  r = rc::testing::run_reschunk(t, {"inspect", rc::testing::source_dir() + "/docs/models/h36m.rcb"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("\nskeleton: H3.6M (21 of its 32 joints modelled; input: 99-value expmap text"), std::string::npos) << r.output;
}

// The demo's prediction (25 Hz) says its rate, and inspect and convert use it; a --fps that
// contradicts the file is refused.
TEST(InspectCommand, PredictedTextStatesItsRate) {
  RC_REQUIRE_BINARY();
  TempDir t;
  const std::string out = t.file("pred.txt");
  auto r = rc::testing::run_reschunk(t, {"predict", "--checkpoint", rc::testing::source_dir() + "/docs/models/cmu.rcb", "--input",
                                         rc::testing::source_dir() + "/docs/examples/cmu_walking.txt", "--hold-out", "--out", out});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(rc::testing::read_all(out).rfind("# frame rate: 25 Hz\n", 0), 0u);
  r = rc::testing::run_reschunk(t, {"inspect", out});
  EXPECT_NE(r.output.find("frame rate: 25 Hz (stated in the file), duration 1 s"), std::string::npos) << r.output;
  r = rc::testing::run_reschunk(t, {"convert", "--in", out, "--out", t.file("p.bvh")});
  EXPECT_NE(r.output.find("at 25 Hz"), std::string::npos) << r.output;
  EXPECT_TRUE(rc::testing::refused_with(t, {"convert", "--in", out, "--fps", "50", "--out", t.file("q.bvh")},
                                        "--fps 50 but the file states 25 Hz"));
}

// CSV written by predict and convert states its rate in a first '# frame rate' line, and inspect,
// convert and predict use it; a CSV without the line reads as before (50 Hz assumed); a malformed
// rate line is refused naming file:line and the form expected.
TEST(InspectCommand, WrittenCsvStatesItsRate) {
  RC_REQUIRE_BINARY();
  TempDir t;
  const std::string model = rc::testing::source_dir() + "/docs/models/cmu.rcb";
  const std::string walk = rc::testing::source_dir() + "/docs/examples/cmu_walking.txt";
  const std::string pred = t.file("pred.csv"), conv = t.file("conv.csv");
  auto r = rc::testing::run_reschunk(t, {"predict", "--checkpoint", model, "--input", walk, "--out", pred});
  ASSERT_EQ(r.status, 0) << r.output;
  r = rc::testing::run_reschunk(t, {"convert", "--in", walk, "--fps", "25", "--out", conv});
  ASSERT_EQ(r.status, 0) << r.output;
  for (const std::string& csv : {pred, conv}) {
    const std::string text = rc::testing::read_all(csv);
    EXPECT_EQ(text.rfind("# frame rate: 25 Hz\nroot_x,root_y,root_z,", 0), 0u) << text.substr(0, 80);
    EXPECT_EQ(read_csv_motion(csv).fps, 25.0);
    r = rc::testing::run_reschunk(t, {"inspect", csv});
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("\nframe rate: 25 Hz (stated in the file), duration "), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("assumed"), std::string::npos) << r.output;
  }
  r = rc::testing::run_reschunk(t, {"inspect", pred});
  EXPECT_NE(r.output.find("frame rate: 25 Hz (stated in the file), duration 1 s"), std::string::npos) << r.output;
  r = rc::testing::run_reschunk(t, {"convert", "--in", conv, "--out", t.file("c.bvh")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find(" at 25 Hz"), std::string::npos) << r.output;
  EXPECT_TRUE(rc::testing::refused_with(t, {"convert", "--in", conv, "--fps", "50", "--out", t.file("d.bvh")},
                                        "--fps 50 but the file states 25 Hz"));

  // Without the line: the file reads as before, at the assumed 50 Hz.
  const std::string written = rc::testing::read_all(conv);
  const std::string body = written.substr(written.find('\n') + 1);
  const std::string old = t.write("old.csv", body);
  EXPECT_EQ(read_csv_motion(old).data, read_csv_motion(conv).data);
  EXPECT_EQ(read_csv_motion(old).fps, 0.0);
  r = rc::testing::run_reschunk(t, {"inspect", old});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("\nframe rate: 50 Hz assumed (the file does not say)"), std::string::npos) << r.output;
  r = rc::testing::run_reschunk(t, {"convert", "--in", old, "--out", t.file("o.bvh")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find(" at 50 Hz"), std::string::npos) << r.output;

  // A malformed rate line: every reader refuses it, naming file and line, and writes nothing.
  const std::string bad = t.write("bad.csv", "# written by hand\n# frame rate: 25\n" + body);
  const std::string want = bad + ":2: header '# frame rate: 25', expected '# frame rate: R Hz' with R a finite number > 0";
  EXPECT_TRUE(rc::testing::refused_with(t, {"inspect", bad}, want));
  EXPECT_TRUE(rc::testing::refused_with(t, {"convert", "--in", bad, "--out", t.file("b.bvh")}, want));
  EXPECT_FALSE(std::filesystem::exists(t.file("b.bvh")));
  EXPECT_TRUE(rc::testing::refused_with(t, {"predict", "--checkpoint", model, "--input", bad, "--out", t.file("b.csv")}, want));
  EXPECT_FALSE(std::filesystem::exists(t.file("b.csv")));
}

}  // namespace
}  // namespace rc::motion
