// Tests for src/motion/bvh.cpp: small fixture files (rotation orders, 0/3/6 channels, a root
// without channels, position channels between rotations, scientific notation, CRLF), every
// error class with file:line:col, and the real CMU / mocapdata.com files (counts from
// MANIFEST.txt and README of the shared data folder, the scale of scaled_131_01 found from the offsets).
#include "motion/bvh.hpp"
#include "motion/bvh_writer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <algorithm>
#include <cstdio>
#include <random>
#include <sstream>

#include "motion/temp_dir.hpp"
#include "support/paths.hpp"

namespace rc::motion {
namespace {

using rc::testing::fails_with;
using rc::testing::TempDir;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Mat3 rx(double a) { return {1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a)}; }
Mat3 ry(double a) { return {std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a)}; }
Mat3 rz(double a) { return {std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1}; }

double dist(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

const char* kSmall =
    "HIERARCHY\n"
    "ROOT Hips\n"
    "{\n"
    "  OFFSET 1 2 3\n"
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "  JOINT Chest\n"
    "  {\n"
    "    OFFSET 0 10 0\n"
    "    CHANNELS 3 Xrotation Yrotation Zrotation\n"
    "    JOINT Neck\n"
    "    {\n"
    "      OFFSET 0 5 0\n"
    "      CHANNELS 0\n"
    "      End Site\n"
    "      {\n"
    "        OFFSET 0 1 0\n"
    "      }\n"
    "    }\n"
    "  }\n"
    "  JOINT Leg\n"
    "  {\n"
    "    OFFSET 2 0 0\n"
    "    End Site\n"
    "    {\n"
    "      OFFSET 0 -4 0\n"
    "    }\n"
    "  }\n"
    "}\n"
    "MOTION\n"
    "Frames: 2\n"
    "Frame Time: 0.04\n"
    "0 0 0 0 0 0 0 0 0\n"
    "10 20 30 90 0 0 0 0 90\n";

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  return s;
}

TEST(Bvh, SmallFileStructure) {
  const BvhFile b = parse_bvh(kSmall, "small.bvh");
  ASSERT_EQ(b.joints.size(), 4u);
  EXPECT_EQ(b.joints[0].name, "Hips");
  EXPECT_EQ(b.joints[1].name, "Chest");
  EXPECT_EQ(b.joints[2].name, "Neck");
  EXPECT_EQ(b.joints[3].name, "Leg");
  EXPECT_EQ(b.joints[0].parent, -1);
  EXPECT_EQ(b.joints[1].parent, 0);
  EXPECT_EQ(b.joints[2].parent, 1);
  EXPECT_EQ(b.joints[3].parent, 0);
  EXPECT_EQ(b.joints[0].offset, (Vec3{1, 2, 3}));
  EXPECT_EQ(b.joints[0].channels.size(), 6u);
  EXPECT_EQ(b.joints[0].channels[3], BvhChannel::Zrotation);
  EXPECT_EQ(b.joints[1].first_channel, 6);
  EXPECT_EQ(b.joints[2].channels.size(), 0u);
  EXPECT_EQ(b.joints[3].channels.size(), 0u);  // no CHANNELS line at all
  ASSERT_EQ(b.end_sites.size(), 2u);
  EXPECT_EQ(b.end_sites[0].parent, 2);
  EXPECT_EQ(b.end_sites[0].offset, (Vec3{0, 1, 0}));
  EXPECT_EQ(b.end_sites[1].parent, 3);
  EXPECT_EQ(b.frames, 2);
  EXPECT_EQ(b.channels_per_frame, 9);
  EXPECT_DOUBLE_EQ(b.frame_time, 0.04);
  EXPECT_EQ(b.frame(1)[3], 90.0);
  EXPECT_EQ(b.find("Leg"), 3);
  EXPECT_EQ(b.find("Site"), -1);
}

TEST(Bvh, SmallFileForwardKinematicsByHand) {
  const BvhFile b = parse_bvh(kSmall, "small.bvh");
  // Frame 0: the root's position channels (0, 0, 0) replace its OFFSET (1, 2, 3); the other
  // joints have no position channels, so their OFFSETs are their bones.
  const std::vector<Vec3> p0 = bvh_fk(b, 0);
  ASSERT_EQ(p0.size(), 4u);  // End Sites excluded
  EXPECT_EQ(p0[0], (Vec3{0, 0, 0}));
  EXPECT_EQ(p0[1], (Vec3{0, 10, 0}));
  EXPECT_EQ(p0[2], (Vec3{0, 15, 0}));
  EXPECT_EQ(p0[3], (Vec3{2, 0, 0}));
  // Frame 1: root at (10,20,30) (not OFFSET + channels = (11,22,33)), turned 90 deg about z
  // ((x,y,z) -> (-y,x,z)); the chest adds another 90 about z (its Zrotation), so the neck bone
  // points along -y.
  std::vector<Mat3> w;
  const std::vector<Vec3> p1 = bvh_fk(b, 1, &w);
  EXPECT_LT(dist(p1[0], {10, 20, 30}), 1e-12);
  EXPECT_LT(dist(p1[1], {0, 20, 30}), 1e-12);
  EXPECT_LT(dist(p1[2], {0, 15, 30}), 1e-12);
  EXPECT_LT(dist(p1[3], {10, 22, 30}), 1e-12);
  const Mat3 rz180{-1, 0, 0, 0, -1, 0, 0, 0, 1};
  for (size_t i = 0; i < 9; ++i) EXPECT_NEAR(w[2][i], rz180[i], 1e-15);
  EXPECT_EQ(bvh_local_translation(b, 0, 1), (Vec3{10, 20, 30}));
}

TEST(Bvh, ScientificNotationAndCrlfGiveTheSameFile) {
  std::string s = replace_all(kSmall, "10 20 30 90 0 0 0 0 90", "1.0e+01 2E1 3.0E+001 9e1 0.0 -0e0 0 0 +90.0");
  s = replace_all(s, "\n", "\r\n");
  s = replace_all(s, "  ", "\t");
  const BvhFile a = parse_bvh(kSmall, "lf.bvh");
  const BvhFile b = parse_bvh(s, "crlf.bvh");
  EXPECT_EQ(a.motion, b.motion);
  EXPECT_EQ(a.frame_time, b.frame_time);
  for (size_t j = 0; j < a.joints.size(); ++j) {
    EXPECT_EQ(a.joints[j].name, b.joints[j].name);
    EXPECT_EQ(a.joints[j].offset, b.joints[j].offset);
    EXPECT_EQ(a.joints[j].channels, b.joints[j].channels);
  }
  // No final newline is accepted; trailing blank lines too.
  EXPECT_EQ(parse_bvh(std::string(kSmall).substr(0, std::string(kSmall).size() - 1), "x").frames, 2);
  EXPECT_EQ(parse_bvh(std::string(kSmall) + "\n\n  \n", "x").frames, 2);
}

std::string one_joint_file(const std::string& channels, const std::string& values) {
  return "HIERARCHY\nROOT Root\n{\n OFFSET 0 0 0\n CHANNELS 0\n JOINT A\n {\n  OFFSET 0.5 0 0\n  CHANNELS " + channels +
         "\n  JOINT B\n  {\n   OFFSET 1 2 3\n   End Site\n   {\n    OFFSET 0 0 1\n   }\n  }\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n" +
         values + "\n";
}

TEST(Bvh, EveryRotationOrderComposesInListedOrder) {
  const double a = 30, b = -45, c = 60;  // first, second, third listed channel (degrees)
  struct Case {
    const char* order;
    Mat3 expected;
  };
  const Case cases[] = {
      {"Xrotation Yrotation Zrotation", mat_mul(mat_mul(rx(a * kDeg), ry(b * kDeg)), rz(c * kDeg))},
      {"Xrotation Zrotation Yrotation", mat_mul(mat_mul(rx(a * kDeg), rz(b * kDeg)), ry(c * kDeg))},
      {"Yrotation Xrotation Zrotation", mat_mul(mat_mul(ry(a * kDeg), rx(b * kDeg)), rz(c * kDeg))},
      {"Yrotation Zrotation Xrotation", mat_mul(mat_mul(ry(a * kDeg), rz(b * kDeg)), rx(c * kDeg))},
      {"Zrotation Xrotation Yrotation", mat_mul(mat_mul(rz(a * kDeg), rx(b * kDeg)), ry(c * kDeg))},
      {"Zrotation Yrotation Xrotation", mat_mul(mat_mul(rz(a * kDeg), ry(b * kDeg)), rx(c * kDeg))},
  };
  for (const Case& k : cases) {
    const BvhFile f = parse_bvh(one_joint_file(std::string("3 ") + k.order, "30 -45 60"), k.order);
    const Mat3 r = bvh_local_rotation(f, 1, 0);
    for (size_t i = 0; i < 9; ++i) EXPECT_NEAR(r[i], k.expected[i], 1e-15) << k.order;
    const Vec3 d = mat_vec(k.expected, {1, 2, 3});
    EXPECT_LT(dist(bvh_fk(f, 0)[2], {0.5 + d[0], d[1], d[2]}), 1e-14) << k.order;
  }
}

TEST(Bvh, SixChannelsInAnyOrderAndPartialChannelSets) {
  // Position channels between rotation channels: translation = the (X, Y, Z) positions, which
  // replace the OFFSET (0.5, 0, 0); rotation = the rotation channels in listed order (Rz(90) Rx(90)).
  const BvhFile f = parse_bvh(one_joint_file("6 Zrotation Xposition Yposition Xrotation Zposition Yrotation", "90 1 2 90 3 0"), "six.bvh");
  EXPECT_EQ(bvh_local_translation(f, 1, 0), (Vec3{1, 2, 3}));
  const Mat3 want = mat_mul(rz(90 * kDeg), rx(90 * kDeg));
  const Mat3 r = bvh_local_rotation(f, 1, 0);
  for (size_t i = 0; i < 9; ++i) EXPECT_NEAR(r[i], want[i], 1e-15);
  // Rz(90) Rx(90) maps x -> y, y -> z, z -> x: the bone (1,2,3) becomes (3,1,2).
  EXPECT_LT(dist(bvh_fk(f, 0)[2], {1 + 3, 2 + 1, 3 + 2}), 1e-14);
  // Position channels on a subset of the axes replace the whole OFFSET, an axis without a
  // channel at 0 (Blender's importer: BvhBlender.PartialPositionChannelsAsBlenderPlacesThem).
  const BvhFile y = parse_bvh(one_joint_file("2 Yposition Zrotation", "7 0"), "y.bvh");
  EXPECT_EQ(bvh_local_translation(y, 1, 0), (Vec3{0, 7, 0}));
  const BvhFile zx = parse_bvh(one_joint_file("3 Zposition Xrotation Xposition", "-4 0 2.5"), "zx.bvh");
  EXPECT_EQ(bvh_local_translation(zx, 1, 0), (Vec3{2.5, 0, -4}));
  EXPECT_EQ(bvh_fk(zx, 0)[2], (Vec3{3.5, 2, -1}));
  // A single rotation channel.
  const BvhFile g = parse_bvh(one_joint_file("1 Yrotation", "90"), "one.bvh");
  EXPECT_LT(dist(bvh_fk(g, 0)[2], {0.5 + 3, 2, -1}), 1e-14);
}

TEST(Bvh, ErrorsNameFileLineAndColumn) {
  const std::string base = kSmall;
  auto with = [&](const std::string& from, const std::string& to) {
    EXPECT_NE(base.find(from), std::string::npos) << from;
    return replace_all(base, from, to);
  };
  // Non-numeric token, with exact position: line 4, column 12 is the 'a'.
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("OFFSET 1 2 3", "OFFSET 1 a 3"), "t.bvh"); },
                         {"t.bvh:4:12:", "expected a finite number", "found 'a'"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("OFFSET 0 10 0", "OFFSET 0 nan 0"), "t.bvh"); }, {"t.bvh:8:14:", "'nan'"}));
  // Missing field: a joint without OFFSET.
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("    OFFSET 2 0 0\n", ""), "t.bvh"); }, {"t.bvh:22:", "OFFSET of joint 'Leg'"}));
  // Extra field: four OFFSET components.
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("OFFSET 0 5 0", "OFFSET 0 5 0 7"), "t.bvh"); }, {"t.bvh:12:20:", "found '7'"}));
  // Wrong channel counts.
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("CHANNELS 3 Xrotation Yrotation Zrotation", "CHANNELS 3 Xrotation Yrotation"), "t.bvh"); },
                         {"t.bvh:10:", "channel 3 of 3", "found 'JOINT'"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("CHANNELS 0", "CHANNELS 7"), "t.bvh"); }, {"t.bvh:13:16:", "channel count from 0 to 6"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("CHANNELS 0", "CHANNELS x"), "t.bvh"); }, {"t.bvh:13:16:", "channel count"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("Xrotation Yrotation Zrotation", "Xrotation Xrotation Zrotation"), "t.bvh"); },
                         {"t.bvh:9:", "duplicate"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("Xrotation Yrotation Zrotation", "Xrotation Wrotation Zrotation"), "t.bvh"); },
                         {"t.bvh:9:", "found 'Wrotation'"}));
  // Motion lines with too few / too many values, and NaN / Inf in motion.
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("10 20 30 90 0 0 0 0 90", "10 20 30 90 0 0 0 0"), "t.bvh"); },
                         {"t.bvh:33:", "expected 9 values on motion line 2, found 8"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("10 20 30 90 0 0 0 0 90", "10 20 30 90 0 0 0 0 90 1"), "t.bvh"); },
                         {"t.bvh:33:24:", "found more", "'1'"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("10 20 30 90 0 0 0 0 90", "10 20 30 90 0 nan 0 0 90"), "t.bvh"); },
                         {"t.bvh:33:15:", "channel 6", "'nan'"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("10 20 30 90 0 0 0 0 90", "10 20 inf 90 0 0 0 0 90"), "t.bvh"); }, {"t.bvh:33:7:", "'inf'"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("10 20 30 90 0 0 0 0 90", "10 20 3O 90 0 0 0 0 90"), "t.bvh"); }, {"t.bvh:33:7:", "'3O'"}));
  // Truncated files: fewer frames than announced, or the hierarchy cut short.
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("Frames: 2", "Frames: 3"), "t.bvh"); }, {"t.bvh:34:1:", "expected 3 frames", "found 2"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh(base.substr(0, base.find("  JOINT Leg")), "t.bvh"); },
                         {"t.bvh:20:1:", "unexpected end of file", "closing joint 'Hips'"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh(base.substr(0, base.find("Frame Time")), "t.bvh"); }, {"t.bvh:", "'Frame Time:'", "end of file"}));
  // More frames in the file than announced.
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("Frames: 2", "Frames: 1"), "t.bvh"); }, {"t.bvh:33:1:", "end of file after 1 frames", "'10'"}));
  // Absurd frame counts are refused before allocating.
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("Frames: 2", "Frames: 4000000000000000000"), "t.bvh"); },
                         {"t.bvh:30:9:", "cannot fit", "truncated file or wrong frame count"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("Frames: 2", "Frames: -1"), "t.bvh"); }, {"t.bvh:30:9:", "frame count"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("Frames: 2", "Frames: 2.5"), "t.bvh"); }, {"t.bvh:30:9:", "frame count"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("Frame Time: 0.04", "Frame Time: 0"), "t.bvh"); }, {"t.bvh:31:13:", "frame time"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("Frame Time: 0.04", "Frame Time: 0.04 5"), "t.bvh"); }, {"t.bvh:31:18:", "end of line"}));
  // Unbalanced braces.
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("}\nMOTION", "}\n}\nMOTION"), "t.bvh"); }, {"t.bvh:29:1:", "'ROOT' or 'MOTION'", "found '}'"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("  JOINT Chest\n  {\n", "  JOINT Chest\n"), "t.bvh"); }, {"t.bvh:7:", "expected '{'", "'OFFSET'"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("      }\n    }\n  }\n", "      }\n    }\n"), "t.bvh"); },
                         {"t.bvh:28:1:", "'}' closing joint 'Hips' (opened at line 2)", "found 'MOTION'"}));
  // Header problems.
  EXPECT_TRUE(fails_with([&] { parse_bvh("HIERARCH\n", "t.bvh"); }, {"t.bvh:1:1:", "expected 'HIERARCHY'"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh("", "t.bvh"); }, {"t.bvh:1:1:", "found end of file"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh("HIERARCHY\nMOTION\n", "t.bvh"); }, {"t.bvh:2:1:", "'ROOT'"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh("HIERARCHY\nROOT\n{\n", "t.bvh"); }, {"t.bvh:2:5:", "joint name"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh(with("End Site\n      {\n        OFFSET 0 1 0\n      }", "End Site\n      {\n      }"), "t.bvh"); },
                         {"t.bvh:16:7:", "OFFSET in End Site"}));
  EXPECT_TRUE(fails_with([&] { read_bvh("/nonexistent/x.bvh"); }, {"/nonexistent/x.bvh", "cannot open"}));
  // No channels at all.
  EXPECT_TRUE(fails_with([&] { parse_bvh("HIERARCHY\nROOT R\n{\n OFFSET 0 0 0\n}\nMOTION\nFrames: 0\nFrame Time: 1\n", "t.bvh"); },
                         {"t.bvh:", "no channels"}));
}

// The same figure as real exporters write it: one variant per trap of BVHView #3, usdBVHAnim
// #36, GenMM #5 and Blender/MotionBuilder exports. Each must read as exactly the same file.
TEST(Bvh, ExporterVariantsReadAsTheSameFile) {
  const BvhFile want = parse_bvh(kSmall, "lf.bvh");
  const std::string base = kSmall;
  struct Variant {
    const char* what;
    std::string text;
  };
  const std::string no_final_newline = base.substr(0, base.size() - 1);
  const Variant variants[] = {
      {"CRLF", replace_all(base, "\n", "\r\n")},
      {"tabs", replace_all(replace_all(base, "  ", "\t"), " ", "\t")},
      {"runs of spaces", replace_all(replace_all(base, " ", "   "), "\n", "  \n")},
      {"blank lines", replace_all(replace_all(base, "{\n", "{\n\n \t\n"), "0 0 0 0 0 0 0 0 0\n", "0 0 0 0 0 0 0 0 0\n\n\r\n")},
      {"no final newline", no_final_newline},
      {"CRLF without final newline", replace_all(no_final_newline, "\n", "\r\n")},
      {"scientific notation", replace_all(replace_all(base, "10 20 30 90 0 0 0 0 90", "1e1 2.0E+01 3E1 9.0e1 0e0 -0 0.0e-5 0 +9e+1"),
                                          "OFFSET 0 10 0", "OFFSET 0e0 1.0e1 -0.0E+00")},
      {"Frames:N and Frame Time:T", replace_all(replace_all(base, "Frames: 2", "Frames:2"), "Frame Time: 0.04", "Frame Time:0.04")},
      {"tabs after the colons", replace_all(replace_all(base, "Frames: 2", "Frames:\t2"), "Frame Time: 0.04", "Frame\tTime:\t\t0.04")},
      {"brace on the joint line", replace_all(replace_all(base, "JOINT Chest\n  {", "JOINT Chest {"), "End Site\n      {", "End Site {")},
  };
  for (const Variant& v : variants) {
    BvhFile got;
    try {
      got = parse_bvh(v.text, v.what);
    } catch (const rc::Error& e) {
      ADD_FAILURE() << v.what << ": " << e.what();
      continue;
    }
    EXPECT_EQ(got.motion, want.motion) << v.what;
    EXPECT_EQ(got.frames, want.frames) << v.what;
    EXPECT_EQ(got.frame_time, want.frame_time) << v.what;
    ASSERT_EQ(got.joints.size(), want.joints.size()) << v.what;
    for (size_t j = 0; j < want.joints.size(); ++j) {
      EXPECT_EQ(got.joints[j].name, want.joints[j].name) << v.what;
      EXPECT_EQ(got.joints[j].parent, want.joints[j].parent) << v.what;
      EXPECT_EQ(got.joints[j].offset, want.joints[j].offset) << v.what;
      EXPECT_EQ(got.joints[j].channels, want.joints[j].channels) << v.what;
    }
    EXPECT_EQ(got.end_sites.size(), want.end_sites.size()) << v.what;
  }
  // Names with spaces and odd characters are the rest of the line, trimmed.
  const BvhFile n = parse_bvh(replace_all(replace_all(base, "JOINT Chest", "JOINT  Upper Chest (spine#2) \t"), "JOINT Leg", "JOINT l_leg.001:ä"),
                              "names.bvh");
  EXPECT_EQ(n.joints[1].name, "Upper Chest (spine#2)");
  EXPECT_EQ(n.joints[3].name, "l_leg.001:ä");
  // Malformed variants of the motion header still point at the culprit.
  EXPECT_TRUE(fails_with([&] { parse_bvh(replace_all(base, "Frames: 2", "Frames:x"), "t.bvh"); }, {"t.bvh:30:8:", "frame count", "found 'x'"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh(replace_all(base, "Frame Time: 0.04", "Frame Time:-1"), "t.bvh"); }, {"t.bvh:31:12:", "frame time"}));
  EXPECT_TRUE(fails_with([&] { parse_bvh(replace_all(base, "Frame Time: 0.04", "FrameTime: 0.04"), "t.bvh"); }, {"t.bvh:31:1:", "'Frame Time:'"}));
}

// Deep hierarchies are parsed with an explicit stack: depth is bounded by kMaxBvhDepth with a
// one-line error, never by the C++ stack (a 20,000-level file crashed a recursive parser).
std::string nested_file(int depth) {
  std::string s = "HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n";
  for (int d = 1; d < depth; ++d) s += "JOINT J" + std::to_string(d) + "\n{\nOFFSET 0 1 0\n";
  s += "End Site\n{\nOFFSET 0 1 0\n}\n";
  for (int d = 0; d < depth; ++d) s += "}\n";
  return s + "MOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0\n";
}

TEST(Bvh, DeepNestingIsBoundedNotRecursive) {
  const BvhFile ok = parse_bvh(nested_file(kMaxBvhDepth), "deep.bvh");
  ASSERT_EQ(ok.joints.size(), static_cast<size_t>(kMaxBvhDepth));
  EXPECT_EQ(ok.joints.back().parent, kMaxBvhDepth - 2);
  EXPECT_EQ(bvh_fk(ok, 0).back(), (Vec3{0, static_cast<double>(kMaxBvhDepth - 1), 0}));
  // One level more, and the 20,000 levels (about 500 KB): a one-line error at the
  // JOINT that opens the level too many.
  const int line = 5 + 3 * kMaxBvhDepth + 1 - 3;  // line of "JOINT J<kMaxBvhDepth>"
  EXPECT_TRUE(fails_with([&] { parse_bvh(nested_file(kMaxBvhDepth + 1), "deeper.bvh"); },
                         {"deeper.bvh:" + std::to_string(line) + ":1:", "nested at most 1000 levels deep"}));
  try {
    parse_bvh(nested_file(20000), "x.bvh");
    ADD_FAILURE() << "20,000 levels parsed";
  } catch (const rc::Error& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
  // The joint count is bounded too, checked before the joint is stored.
  std::string flat = "HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  for (int j = 1; j <= kMaxBvhJoints; ++j) flat += "JOINT j\n{\nOFFSET 0 0 0\n}\n";
  flat += "}\nMOTION\nFrames: 0\nFrame Time: 1\n";
  EXPECT_TRUE(fails_with([&] { parse_bvh(flat, "flat.bvh"); }, {"flat.bvh:" + std::to_string(6 + 4 * (kMaxBvhJoints - 1)) + ":1:",
                                                              "at most 10000 joints"}));
  std::string sites = "HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  for (int e = 0; e <= kMaxBvhJoints; ++e) sites += "End Site\n{\nOFFSET 0 0 0\n}\n";
  sites += "}\nMOTION\nFrames: 0\nFrame Time: 1\n";
  EXPECT_TRUE(fails_with([&] { parse_bvh(sites, "sites.bvh"); }, {"sites.bvh:" + std::to_string(6 + 4 * kMaxBvhJoints) + ":1:",
                                                                "at most 10000 End Sites"}));
}

TEST(Bvh, MessagesQuoteFileTextEscapedAndCut) {
  const std::string base = kSmall;
  // A control byte and a terminal escape inside a token are shown as \xNN, never raw.
  try {
    parse_bvh(replace_all(base, "Xrotation Yrotation Zrotation", "Xrotation Y\x1b[31m\x01 Zrotation"), "t.bvh");
    ADD_FAILURE() << "no error";
  } catch (const rc::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("found 'Y\\x1b[31m\\x01'"), std::string::npos) << m;
    EXPECT_EQ(m.find('\x1b'), std::string::npos) << m;
  }
  // A megabyte-long token is cut to 40 bytes and marked.
  const std::string huge(1 << 20, 'A');
  try {
    parse_bvh(replace_all(base, "OFFSET 1 2 3", "OFFSET 1 " + huge + " 3"), "t.bvh");
    ADD_FAILURE() << "no error";
  } catch (const rc::Error& e) {
    const std::string m = e.what();
    EXPECT_LT(m.size(), 200u);
    EXPECT_NE(m.find("found '" + std::string(40, 'A') + "'..."), std::string::npos) << m;
  }
  // Joint names in messages are quoted the same way.
  EXPECT_TRUE(fails_with([&] { parse_bvh(replace_all(base, "JOINT Chest\n  {\n    OFFSET 0 10 0\n", "JOINT Ch\test\n  {\n"), "t.bvh"); },
                         {"OFFSET of joint 'Ch\\x09est' before its children"}));
}

// Six channels on every joint with the real root motion on a child of a static ROOT (a common
// MotionBuilder-style export): FK uses every joint's translation.
const char* kStaticRoot =
    "HIERARCHY\nROOT joint_Root\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "\tJOINT Hips\n\t{\n\t\tOFFSET 0 90 0\n\t\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "\t\tJOINT Leg\n\t\t{\n\t\t\tOFFSET 10 -40 0\n\t\t\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "\t\t\tEnd Site\n\t\t\t{\n\t\t\t\tOFFSET 0 -45 0\n\t\t\t}\n\t\t}\n\t}\n}\nMOTION\nFrames: 3\nFrame Time: 0.04\n"
    "0 0 0 0 0 0 0 90 0 0 0 0 10 -40 0 0 0 0\n"
    "0 0 0 0 0 0 5 91 -2 90 0 0 10 -40 0 0 0 0\n"
    "0 0 0 0 0 0 10 89 -4 0 0 0 10 -40 0 0 0 90\n";

TEST(Bvh, TranslationOfAnyJointInFk) {
  const BvhFile b = parse_bvh(kStaticRoot, "static_root.bvh");
  const std::vector<Vec3> p1 = bvh_fk(b, 1);
  EXPECT_EQ(p1[0], (Vec3{0, 0, 0}));
  EXPECT_EQ(p1[1], (Vec3{5, 91, -2}));                   // Hips' channels replace its OFFSET (0, 90, 0)
  EXPECT_LT(dist(p1[2], {5 + 40, 91 + 10, -2}), 1e-12);  // Leg (10,-40,0) turned 90 about z
  const std::vector<Vec3> p2 = bvh_fk(b, 2);
  EXPECT_EQ(p2[1], (Vec3{10, 89, -4}));
  EXPECT_LT(dist(p2[2], {20, 49, -4}), 1e-12);  // Leg's Yrotation turns nothing below it (no joint)
}

TEST(Bvh, EveryPrefixAndRandomDamageGivesAFileOrAnRcError) {
  // No crash, no other exception type, no silent partial result: a truncated file either
  // throws rc::Error or parses completely, which is only possible when the cut falls inside
  // the last number or its line end (undetectable in any text format).
  const std::string base = kSmall;
  for (size_t n = 0; n < base.size(); ++n) {
    try {
      const BvhFile b = parse_bvh(base.substr(0, n), "prefix.bvh");
      EXPECT_EQ(b.frames, 2) << n;
      EXPECT_GE(n, base.size() - 2) << "a truncated file parsed: " << n;
    } catch (const rc::Error&) {
    }
  }
  std::mt19937_64 g(99);
  int parsed = 0, rewritten = 0;
  const std::string alphabet = "{} \n\r\t0123456789.-+eE,xnaJOINTROOTEndSiteMOTIONFrames:";
  for (int trial = 0; trial < 2000; ++trial) {
    std::string s = base;
    for (int k = 0; k < 3; ++k) s[g() % s.size()] = alphabet[g() % alphabet.size()];
    try {
      const BvhFile b = parse_bvh(s, "damaged.bvh");
      EXPECT_EQ(static_cast<int64_t>(b.motion.size()), b.frames * b.channels_per_frame);
      ++parsed;
      // What parses, writes (unless a name holds a byte BVH cannot carry) and reads back the same.
      std::string text;
      try {
        text = format_bvh(b, "rewritten.bvh");
      } catch (const rc::Error&) {
        continue;
      }
      const BvhFile c = parse_bvh(text, "rewritten.bvh");
      EXPECT_EQ(c.motion, b.motion);
      ASSERT_EQ(c.joints.size(), b.joints.size());
      for (size_t j = 0; j < b.joints.size(); ++j) {
        EXPECT_EQ(c.joints[j].name, b.joints[j].name);
        EXPECT_EQ(c.joints[j].offset, b.joints[j].offset);
        EXPECT_EQ(c.joints[j].channels, b.joints[j].channels);
      }
      ++rewritten;
    } catch (const rc::Error&) {
    }
  }
  RecordProperty("damaged_files_parsed", parsed);
  RecordProperty("damaged_files_rewritten", rewritten);
}

// Random valid files (random trees, channel subsets in random order, names with spaces, numbers
// with exponents and signs, CRLF or LF): parse -> write -> parse returns the same file and the
// same FK positions, exactly.
TEST(Bvh, RandomFilesRoundTripThroughTheWriter) {
  std::mt19937_64 g(2024);
  const char* channel_names[6] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
  auto number = [&]() {
    const double v = (static_cast<double>(g() % 2000001) - 1000000.0) * std::pow(10.0, static_cast<double>(g() % 9) - 6.0);
    char buf[64];
    std::snprintf(buf, sizeof buf, (g() % 2) ? "%.9g" : "%.6e", v);
    return std::string(buf);
  };
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + static_cast<int>(g() % 12);
    std::vector<int> parent(static_cast<size_t>(n), -1);
    for (int j = 1; j < n; ++j) parent[static_cast<size_t>(j)] = static_cast<int>(g() % static_cast<uint64_t>(j));
    // Depth-first text: a joint's block is closed once the next joint is not its descendant; a
    // joint whose parent was closed already ends the hierarchy (the rest is dropped).
    int channels = 0;
    std::string text = "HIERARCHY\n";
    std::vector<int> open;
    for (int j = 0; j < n; ++j) {
      const int p = parent[static_cast<size_t>(j)];
      bool parent_open = p < 0;
      for (int o : open) parent_open = parent_open || o == p;
      if (!parent_open) break;
      while (!open.empty() && open.back() != p) {
        text += "}\n";
        open.pop_back();
      }
      text += std::string(j ? "JOINT" : "ROOT") + " joint " + std::to_string(j) + (g() % 3 ? "" : " (x)") + "\n";
      text += "{\n OFFSET " + number() + " " + number() + " " + number() + "\n";
      std::vector<int> order = {0, 1, 2, 3, 4, 5};
      std::shuffle(order.begin(), order.end(), g);
      const int k = static_cast<int>(g() % 7);
      text += " CHANNELS " + std::to_string(k);
      for (int c = 0; c < k; ++c) {
        text += ' ';
        text += channel_names[order[static_cast<size_t>(c)]];
      }
      text += "\n";
      channels += k;
      if (g() % 3 == 0) text += " End Site\n {\n  OFFSET " + number() + " 0 " + number() + "\n }\n";
      open.push_back(j);
    }
    while (!open.empty()) {
      text += "}\n";
      open.pop_back();
    }
    if (channels == 0) continue;
    const int frames = static_cast<int>(g() % 4);
    text += "MOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: 0.0125\n";
    for (int f = 0; f < frames; ++f) {
      for (int c = 0; c < channels; ++c) {
        if (c) text += ' ';
        text += number();
      }
      text += "\n";
    }
    if (g() % 2) text = replace_all(text, "\n", "\r\n");
    BvhFile a;
    try {
      a = parse_bvh(text, "random.bvh");
    } catch (const rc::Error& e) {
      ADD_FAILURE() << e.what() << "\n" << text;
      continue;
    }
    const BvhFile b = parse_bvh(format_bvh(a, "random.bvh"), "written.bvh");
    ASSERT_EQ(b.joints.size(), a.joints.size()) << text;
    for (size_t j = 0; j < a.joints.size(); ++j) {
      EXPECT_EQ(b.joints[j].name, a.joints[j].name);
      EXPECT_EQ(b.joints[j].parent, a.joints[j].parent);
      EXPECT_EQ(b.joints[j].offset, a.joints[j].offset);
      EXPECT_EQ(b.joints[j].channels, a.joints[j].channels);
    }
    EXPECT_EQ(b.end_sites.size(), a.end_sites.size());
    EXPECT_EQ(b.motion, a.motion) << text;
    EXPECT_EQ(b.frame_time, a.frame_time);
    for (int64_t f = 0; f < a.frames; ++f) EXPECT_EQ(bvh_fk(b, f), bvh_fk(a, f));
    ++checked;
  }
  EXPECT_GT(checked, 150);  // most trials have channels and were compared
}

TEST(Bvh, LenientModeKeepsNonFiniteMotion) {
  const std::string s = replace_all(kSmall, "10 20 30 90 0 0 0 0 90", "10 20 30 90 0 nan 0 0 inf");
  const BvhFile b = parse_bvh(s, "x.bvh", true);
  EXPECT_TRUE(std::isnan(b.frame(1)[5]));
  EXPECT_TRUE(std::isinf(b.frame(1)[8]));
}

TEST(Bvh, PositionsCsv) {
  TempDir t;
  const BvhFile b = parse_bvh(kSmall, "small.bvh");
  const std::string out = t.file("pos.csv");
  write_bvh_positions_csv(b, out);
  std::istringstream ss(rc::testing::read_all(out));
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(ss, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 2u + 2 * 4);
  EXPECT_EQ(lines[0], "# frame rate: 25 Hz");  // 1 / Frame Time 0.04
  EXPECT_EQ(lines[1], "frame,joint,x,y,z");
  EXPECT_EQ(lines[2], "0,Hips,0,0,0");  // the root channels (0,0,0) replace its OFFSET (1,2,3)
  EXPECT_EQ(lines[5], "0,Leg,2,0,0");
  EXPECT_EQ(lines[6].substr(0, 7), "1,Hips,");
  EXPECT_THROW(write_bvh_positions_csv(b, t.file("missing_dir/p.csv")), rc::Error);
}

// ---- real files ----

std::string bvh_dir() { return rc::testing::shared_dir() + "/data/bvh"; }

// A file's hierarchy and motion header as MANIFEST.txt lists them.
void expect_header(const BvhFile& f, size_t joints, size_t end_sites, int64_t channels, int64_t frames, double frame_time) {
  EXPECT_EQ(f.joints.size(), joints);
  EXPECT_EQ(f.end_sites.size(), end_sites);
  EXPECT_EQ(f.channels_per_frame, channels);
  EXPECT_EQ(f.frames, frames);
  EXPECT_DOUBLE_EQ(f.frame_time, frame_time);
}

TEST(BvhReal, Cmu131Files) {
  const std::string p1 = bvh_dir() + "/131_01.bvh";
  RC_REQUIRE_PATH(p1);
  const BvhFile a = read_bvh(p1);
  expect_header(a, 31, 7, 96, 994, 0.0083333);
  EXPECT_EQ(a.joints[0].name, "Hips");
  EXPECT_EQ(a.joints[0].channels,
            (std::vector<BvhChannel>{BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition, BvhChannel::Zrotation,
                                     BvhChannel::Yrotation, BvhChannel::Xrotation}));
  const int ls = a.find("LeftShoulder");
  ASSERT_GE(ls, 0);
  EXPECT_EQ(a.joints[static_cast<size_t>(ls)].channels,
            (std::vector<BvhChannel>{BvhChannel::Zrotation, BvhChannel::Xrotation, BvhChannel::Yrotation}));
  EXPECT_EQ(a.joints[static_cast<size_t>(a.find("LeftHip"))].offset, (Vec3{1.24777, -1.64261, 0.71711}));
  // Bone lengths are kept by FK in every frame (only the root has position channels).
  for (int64_t f = 0; f < a.frames; f += 97) {
    const std::vector<Vec3> p = bvh_fk(a, f);
    for (size_t j = 1; j < p.size(); ++j) {
      const Vec3& o = a.joints[j].offset;
      EXPECT_NEAR(dist(p[j], p[static_cast<size_t>(a.joints[j].parent)]), std::sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]), 1e-12);
    }
    // The root position is the root's position channels (root OFFSET is 0).
    EXPECT_EQ(p[0], (Vec3{a.frame(f)[0], a.frame(f)[1], a.frame(f)[2]}));
  }
  const std::string p2 = bvh_dir() + "/131_02.bvh";
  RC_REQUIRE_PATH(p2);
  const BvhFile b = read_bvh(p2);
  EXPECT_EQ(b.frames, 1247);
  EXPECT_EQ(b.joints.size(), 31u);
  EXPECT_EQ(b.channels_per_frame, 96);
}

TEST(BvhReal, SampleFileSixChannelsEverywhere) {
  const std::string p = bvh_dir() + "/sample.bvh";
  RC_REQUIRE_PATH(p);
  const BvhFile s = read_bvh(p);
  expect_header(s, 19, 5, 114, 743, 0.0333333);
  EXPECT_EQ(s.joints[0].offset, (Vec3{-13.0721, 38.0325, 6.90851}));
  for (const BvhJoint& j : s.joints) EXPECT_EQ(j.channels.size(), 6u) << j.name;
  EXPECT_EQ(s.find("LHipJoint"), -1);
  // The last motion line, parsed independently.
  const std::string text = rc::testing::read_all(p);
  const size_t end = text.find_last_not_of(" \t\r\n");
  const size_t start = text.rfind('\n', end) + 1;
  std::istringstream ls(text.substr(start, end + 1 - start));
  double v = 0;
  int k = 0;
  while (ls >> v) EXPECT_EQ(s.frame(742)[k++], v);
  EXPECT_EQ(k, 114);
}

// docs/skeletons.md "BVH skeletons", Check: with position channels replacing the OFFSET, frame 0 has
// the hips at height 38.57 (not 76.6), the feet a few units above the floor, and every bone as
// long as its OFFSET in every frame (adding channels to offsets doubles them).
TEST(BvhReal, SampleFileCheckNumbers) {
  const std::string p = bvh_dir() + "/sample.bvh";
  RC_REQUIRE_PATH(p);
  const BvhFile s = read_bvh(p);
  const std::vector<Vec3> p0 = bvh_fk(s, 0);
  EXPECT_NEAR(s.frame(0)[0], 17.95, 0.005);  // the spec's frame-0 root channels (rounded there)
  EXPECT_NEAR(s.frame(0)[1], 38.57, 0.005);
  EXPECT_NEAR(s.frame(0)[2], -6.17, 0.005);
  EXPECT_NEAR(p0[0][1], 38.57, 0.005);  // hips height
  EXPECT_NEAR(p0[0][0], 17.95, 0.005);
  EXPECT_NEAR(p0[0][2], -6.17, 0.005);
  const int la = s.find("LeftAnkle"), ra = s.find("RightAnkle");
  ASSERT_GE(la, 0);
  ASSERT_GE(ra, 0);
  for (int a : {la, ra}) {
    EXPECT_GT(p0[static_cast<size_t>(a)][1], 0.0) << s.joints[static_cast<size_t>(a)].name;
    EXPECT_LT(p0[static_cast<size_t>(a)][1], 12.0) << s.joints[static_cast<size_t>(a)].name;
  }
  double worst = 0;
  for (int64_t f = 0; f < s.frames; f += 7) {
    const std::vector<Vec3> q = bvh_fk(s, f);
    for (size_t j = 1; j < q.size(); ++j) {
      const Vec3& o = s.joints[j].offset;
      const double len = std::sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
      worst = std::max(worst, std::fabs(dist(q[j], q[static_cast<size_t>(s.joints[j].parent)]) - len) / len);
    }
  }
  // The position channels repeat the OFFSETs with ~6 printed digits: 1e-5 relative allows that
  // and nothing like the doubled bones of OFFSET + channel.
  EXPECT_LT(worst, 1e-5) << worst;
  std::cout << "sample.bvh frame 0: hips at height " << p0[0][1] << ", ankles at " << p0[static_cast<size_t>(la)][1] << " and "
            << p0[static_cast<size_t>(ra)][1] << "; worst relative bone-length error " << worst << "\n";
}

TEST(BvhReal, ScaledFileIsTheUnscaledTimesOneFactor) {
  const std::string pu = bvh_dir() + "/131_01.bvh", ps = bvh_dir() + "/scaled_131_01.bvh";
  RC_REQUIRE_PATH(pu);
  RC_REQUIRE_PATH(ps);
  const BvhFile u = read_bvh(pu), s = read_bvh(ps);
  EXPECT_EQ(s.frames, 995);  // one duplicated frame at the end (README of the shared data folder)
  EXPECT_DOUBLE_EQ(s.frame_time, 0.008333);
  ASSERT_EQ(s.joints.size(), u.joints.size());
  // The scale factor from the offsets: the ratio of every clearly non-zero offset component.
  double sum = 0;
  int n = 0;
  for (size_t j = 0; j < u.joints.size(); ++j)
    for (size_t k = 0; k < 3; ++k)
      if (std::fabs(u.joints[j].offset[k]) > 0.5) {
        sum += s.joints[j].offset[k] / u.joints[j].offset[k];
        ++n;
      }
  ASSERT_GT(n, 20);
  const double scale = sum / n;
  for (size_t j = 0; j < u.joints.size(); ++j)
    for (size_t k = 0; k < 3; ++k) {
      if (std::fabs(u.joints[j].offset[k]) > 0.5) {
        EXPECT_NEAR(s.joints[j].offset[k] / u.joints[j].offset[k], scale, 2e-4 * scale) << u.joints[j].name;
      }
    }
  EXPECT_NEAR(scale, 0.056444, 1e-5);  // CMU's metres per unit (README of the shared data folder)
  // Positions: scaled = scale x unscaled, frame for frame. The files print offsets with 5-6
  // digits and rotations agree to ~1e-3 degrees, which bounds the difference (see below).
  double worst = 0;
  for (int64_t f = 0; f < u.frames; ++f) {
    const std::vector<Vec3> pu_f = bvh_fk(u, f), ps_f = bvh_fk(s, f);
    for (size_t j = 0; j < pu_f.size(); ++j)
      worst = std::max(worst, dist(ps_f[j], {pu_f[j][0] * scale, pu_f[j][1] * scale, pu_f[j][2] * scale}));
  }
  // Measured 2.8e-6 m. Rotations agreeing to 1e-3 degrees (1.7e-5 rad) over arm-length lever
  // arms bound it at about 2e-5 m; 1e-5 m (0.01 mm) still catches any wrong factor or frame shift.
  EXPECT_LT(worst, 1e-5) << "worst position difference (m): " << worst;
  RecordProperty("scaled_131_01_worst_position_diff_m", std::to_string(worst));
  std::cout << "scale factor " << scale << ", worst position difference " << worst << " m\n";
}

}  // namespace
}  // namespace rc::motion
