// Tests for src/motion/bvh_writer.cpp: BvhFile -> text -> BvhFile is exact; Clip -> BVH -> Clip
// keeps rotations (as matrices) and root positions; the fixed layout; Blender's reading of the
// written channels (by its convention, reimplemented here) gives the clip's matrices; refusals;
// real files (131_01, sample.bvh, H3.6M and CMU expmap text) round-trip within the bounds.
#include "motion/bvh_writer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "motion/expmap_text.hpp"
#include "motion/fk.hpp"
#include "motion/temp_dir.hpp"
#include "support/paths.hpp"

namespace rc::motion {
namespace {

using rc::testing::fails_with;
using rc::testing::TempDir;

constexpr double kPi = 3.14159265358979323846;

double dist(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}
double max_abs_diff(const Mat3& a, const Mat3& b) {
  double m = 0;
  for (size_t i = 0; i < 9; ++i) m = std::max(m, std::fabs(a[i] - b[i]));
  return m;
}

// Largest distance between bvh_fk positions of two files with the same joints, over all frames.
double worst_fk_difference(const BvhFile& a, const BvhFile& b) {
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(a.joints.size(), b.joints.size());
  double worst = 0;
  for (int64_t f = 0; f < std::min(a.frames, b.frames); ++f) {
    const std::vector<Vec3> p = bvh_fk(a, f), q = bvh_fk(b, f);
    for (size_t j = 0; j < std::min(p.size(), q.size()); ++j) worst = std::max(worst, dist(p[j], q[j]));
  }
  return worst;
}

const char* kMixed =
    "HIERARCHY\nROOT joint_Root\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    " JOINT Hips\n {\n  OFFSET 0 90 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "  JOINT Left Leg\n  {\n   OFFSET 10 -40 0\n   CHANNELS 2 Yposition Xrotation\n   End Site\n   {\n    OFFSET 0 -45 0\n   }\n  }\n"
    "  JOINT Spine\n  {\n   OFFSET 0 10 0\n   CHANNELS 0\n   JOINT Head\n   {\n    OFFSET 0 30 0.5\n"
    "    CHANNELS 3 Yrotation Xrotation Zrotation\n    End Site\n    {\n     OFFSET 0 10 0\n    }\n   }\n  }\n }\n}\n"
    "MOTION\nFrames: 2\nFrame Time: 0.0333333\n"
    "0 0 0 0 0 0 0 90 0 0 0 0 -40 0 0 0 0\n"
    "0 0 0 0 0 90 5.5 91 -2 90 1e-7 0.1 -41 33.3 10 -20 179.9\n";

TEST(BvhWriter, ReadWriteReadIsExact) {
  const BvhFile a = parse_bvh(kMixed, "mixed.bvh");
  const std::string text = format_bvh(a, "out.bvh");
  const BvhFile b = parse_bvh(text, "out.bvh");
  ASSERT_EQ(b.joints.size(), a.joints.size());
  for (size_t j = 0; j < a.joints.size(); ++j) {
    EXPECT_EQ(b.joints[j].name, a.joints[j].name);
    EXPECT_EQ(b.joints[j].parent, a.joints[j].parent);
    EXPECT_EQ(b.joints[j].offset, a.joints[j].offset);
    EXPECT_EQ(b.joints[j].channels, a.joints[j].channels);
  }
  ASSERT_EQ(b.end_sites.size(), 2u);
  EXPECT_EQ(b.end_sites[1].parent, 4);
  EXPECT_EQ(b.end_sites[1].offset, (Vec3{0, 10, 0}));
  EXPECT_EQ(b.motion, a.motion);
  EXPECT_EQ(b.frame_time, a.frame_time);
  EXPECT_EQ(worst_fk_difference(a, b), 0.0);
  EXPECT_EQ(format_bvh(b, "again.bvh"), text);  // a fixed point
  // Layout: one tab per level, the motion header as most tools write it.
  EXPECT_NE(text.find("\tJOINT Hips\n\t{\n\t\tOFFSET 0 90 0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\t\t\tEnd Site\n\t\t\t{\n\t\t\t\tOFFSET 0 -45 0\n\t\t\t}\n"), std::string::npos) << text;
  EXPECT_NE(text.find("MOTION\nFrames: 2\nFrame Time: 0.0333333\n"), std::string::npos) << text;
}

TEST(BvhWriter, RefusesWhatBvhCannotHold) {
  BvhFile a = parse_bvh(kMixed, "mixed.bvh");
  a.joints[2].name = "two\nlines";
  EXPECT_TRUE(fails_with([&] { format_bvh(a, "o.bvh"); }, {"o.bvh", "'two\\x0alines'", "cannot be written"}));
  a.joints[2].name = "ends with {";
  EXPECT_TRUE(fails_with([&] { format_bvh(a, "o.bvh"); }, {"o.bvh", "cannot be written"}));
  a = parse_bvh(kMixed, "mixed.bvh");
  a.motion[20] = std::nan("");
  EXPECT_TRUE(fails_with([&] { format_bvh(a, "o.bvh"); }, {"o.bvh", "non-finite", "frame 1, channel 4"}));
  // A failed write leaves no file behind.
  TempDir t;
  EXPECT_THROW(write_bvh(t.file("o.bvh"), a), rc::Error);
  EXPECT_FALSE(std::filesystem::exists(t.file("o.bvh")));
  EXPECT_TRUE(std::filesystem::is_empty(t.path()));
}

TEST(BvhWriter, EulerZyxRoundTripIncludingGimbalLock) {
  for (const Vec3& zyx : {Vec3{10, 20, 30}, Vec3{-170, 89.9, 5}, Vec3{0, 90, 0}, Vec3{45, -90, 0}, Vec3{179, -30, -179}}) {
    const Mat3 r = euler_to_rotmat("ZYX", zyx);
    const Vec3 back = rotmat_to_euler_zyx_degrees(r);
    EXPECT_LT(max_abs_diff(euler_to_rotmat("ZYX", back), r), 1e-14) << zyx[0] << " " << zyx[1] << " " << zyx[2];
    EXPECT_LE(std::fabs(back[1]), 90.0);
  }
}

// A clip of a small hand-made skeleton with rotations near 0, near pi and in between.
Clip small_clip() {
  Clip c;
  c.skeleton.names = {"Hips", "Spine", "Head", "Leg", "Foot"};
  c.skeleton.parents = {-1, 0, 1, 0, 3};
  c.skeleton.offsets = {{1, 2, 3}, {0, 10, 0}, {0, 5, 1}, {3, 0, 0}, {0, -8, 0}};
  c.fps = 25;
  c.frames = 3;
  c.root_position = {{0, 0, 0}, {10, -2, 0.5}, {1e-9, 3, 4}};
  for (int f = 0; f < 3; ++f)
    for (int j = 0; j < 5; ++j) {
      const double a = f == 2 && j == 1 ? kPi - 1e-9 : 0.4 * f + 0.3 * j;
      Vec3 axis{0.3 * j - 0.5, 1.0, 0.2 * f};
      const double n = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
      c.rotations.push_back({a * axis[0] / n, a * axis[1] / n, a * axis[2] / n});
    }
  return c;
}

TEST(BvhWriter, ClipLayoutAndRoundTrip) {
  const Clip c = small_clip();
  const BvhFile b = bvh_from_clip(c, "clip.bvh");
  ASSERT_EQ(b.joints.size(), 5u);
  EXPECT_EQ(b.joints[0].channels, (std::vector<BvhChannel>{BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition,
                                                           BvhChannel::Zrotation, BvhChannel::Yrotation, BvhChannel::Xrotation}));
  for (size_t j = 1; j < 5; ++j)
    EXPECT_EQ(b.joints[j].channels, (std::vector<BvhChannel>{BvhChannel::Zrotation, BvhChannel::Yrotation, BvhChannel::Xrotation}));
  EXPECT_EQ(b.channels_per_frame, 18);
  EXPECT_EQ(b.frame_time, 0.04);
  // Leaves (Head, Foot) get an End Site a quarter of their bone long.
  ASSERT_EQ(b.end_sites.size(), 2u);
  EXPECT_EQ(b.end_sites[0].parent, 2);
  EXPECT_EQ(b.end_sites[0].offset, (Vec3{0, 1.25, 0.25}));
  // Root channels hold OFFSET + root_position, i.e. the root's place (replace semantics).
  EXPECT_EQ(b.frame(1)[0], 11.0);
  EXPECT_EQ(b.frame(1)[1], 0.0);
  const Clip back = clip_from_bvh(parse_bvh(format_bvh(b, "clip.bvh"), "clip.bvh"));
  EXPECT_EQ(back.skeleton.names, c.skeleton.names);
  EXPECT_EQ(back.skeleton.parents, c.skeleton.parents);
  EXPECT_EQ(back.skeleton.offsets, c.skeleton.offsets);
  EXPECT_EQ(back.fps, 25.0);
  double worst_rot = 0, worst_root = 0;
  for (int64_t f = 0; f < 3; ++f) {
    worst_root = std::max(worst_root, dist(back.root_position[static_cast<size_t>(f)], c.root_position[static_cast<size_t>(f)]));
    for (int j = 0; j < 5; ++j)
      worst_rot = std::max(worst_rot, max_abs_diff(expmap_to_rotmat(back.rotation(f, j)), expmap_to_rotmat(c.rotation(f, j))));
  }
  EXPECT_LT(worst_rot, 1e-12);
  EXPECT_LT(worst_root, 1e-12);
  // A names-only skeleton (CSV of unknown joints) has no bones to write.
  Clip flat = c;
  flat.skeleton.parents = {-1, -1, -1, -1, -1};
  EXPECT_TRUE(fails_with([&] { bvh_from_clip(flat, "x.bvh"); }, {"x.bvh", "5 roots", "cannot write BVH"}));
}

TEST(BvhWriter, ChildrenBeforeLaterSiblingsAreWrittenDepthFirst) {
  Clip c = small_clip();
  // Same tree, joints listed breadth-first: Hips, Spine, Leg, Head, Foot.
  c.skeleton.names = {"Hips", "Spine", "Leg", "Head", "Foot"};
  c.skeleton.parents = {-1, 0, 0, 1, 2};
  const BvhFile b = bvh_from_clip(c, "bf.bvh");
  std::vector<std::string> names;
  for (const BvhJoint& j : b.joints) names.push_back(j.name);
  EXPECT_EQ(names, (std::vector<std::string>{"Hips", "Spine", "Head", "Leg", "Foot"}));
  EXPECT_EQ(b.joints[2].parent, 1);
  EXPECT_EQ(b.joints[4].parent, 3);
  EXPECT_NO_THROW(parse_bvh(format_bvh(b, "bf.bvh"), "bf.bvh"));
}

// Blender's importer (import_bvh.py) reads a joint's rotation channels into an Euler whose order
// string is the channel letters REVERSED ("Zrotation Yrotation Xrotation" -> Euler order 'XYZ',
// which applies X first: matrix Rz Ry Rx on column vectors), and places a bone with position
// channels at the channel values (it subtracts the rest head, i.e. the OFFSET, to get the pose
// location). Rebuilt here from those two rules, independently of bvh.cpp, the written file must
// give the clip's local matrices exp(r)^T and the root at OFFSET + root_position.
Mat3 blender_euler(const std::string& order, double x_deg, double y_deg, double z_deg) {
  const double d = kPi / 180;
  const double cx = std::cos(x_deg * d), sx = std::sin(x_deg * d), cy = std::cos(y_deg * d), sy = std::sin(y_deg * d),
               cz = std::cos(z_deg * d), sz = std::sin(z_deg * d);
  const Mat3 X{1, 0, 0, 0, cx, -sx, 0, sx, cx}, Y{cy, 0, sy, 0, 1, 0, -sy, 0, cy}, Z{cz, -sz, 0, sz, cz, 0, 0, 0, 1};
  // Blender Euler order "XYZ": first X, then Y, then Z about the fixed axes = Z * Y * X.
  Mat3 r = identity3();
  for (char axis : order) r = mat_mul(axis == 'X' ? X : axis == 'Y' ? Y : Z, r);
  return r;
}

TEST(BvhWriter, BlenderReadsTheWrittenChannelsAsTheClipsRotations) {
  const Clip c = small_clip();
  const BvhFile b = parse_bvh(format_bvh(bvh_from_clip(c, "b.bvh"), "b.bvh"), "b.bvh");
  for (int64_t f = 0; f < c.frames; ++f) {
    const double* v = b.frame(f);
    for (int j = 0; j < 5; ++j) {
      const BvhJoint& bj = b.joints[static_cast<size_t>(j)];
      double x = 0, y = 0, z = 0;
      std::string letters;
      for (size_t k = 0; k < bj.channels.size(); ++k) {
        const BvhChannel ch = bj.channels[k];
        const double val = v[bj.first_channel + static_cast<int>(k)];
        if (ch == BvhChannel::Xrotation) x = val, letters += 'X';
        if (ch == BvhChannel::Yrotation) y = val, letters += 'Y';
        if (ch == BvhChannel::Zrotation) z = val, letters += 'Z';
      }
      ASSERT_EQ(letters, "ZYX");
      const std::string blender_order(letters.rbegin(), letters.rend());  // "XYZ"
      const Mat3 want = transpose(expmap_to_rotmat(c.rotation(f, j)));
      EXPECT_LT(max_abs_diff(blender_euler(blender_order, x, y, z), want), 1e-12) << f << " " << j;
    }
    // Root head at the channel values = OFFSET + root_position.
    const Vec3& o = c.skeleton.offsets[0];
    const Vec3& t = c.root_position[static_cast<size_t>(f)];
    EXPECT_LT(dist({v[0], v[1], v[2]}, {o[0] + t[0], o[1] + t[1], o[2] + t[2]}), 1e-15);
  }
  // The same figure: the field's FK of the clip and bvh_fk of the file agree.
  double worst = 0;
  for (int64_t f = 0; f < c.frames; ++f) {
    const std::vector<double> r = c.frame_rotations(f);
    const std::vector<Vec3> p = fk_expmap(c.skeleton, r.data(), c.root_position[static_cast<size_t>(f)]);
    const std::vector<Vec3> q = bvh_fk(b, f);
    for (size_t j = 0; j < p.size(); ++j) worst = std::max(worst, dist(p[j], q[j]));
  }
  EXPECT_LT(worst, 1e-5);  // fk_expmap's expmap epsilon (1.2e-7 / |r| relative) over ~20-unit chains
}

// ---- real files ----

std::string bvh_dir() { return rc::testing::shared_dir() + "/data/bvh"; }

double skeleton_size(const BvhFile& b) {  // the largest joint-to-joint distance at frame 0
  const std::vector<Vec3> p = bvh_fk(b, 0);
  double m = 0;
  for (const Vec3& a : p)
    for (const Vec3& q : p) m = std::max(m, dist(a, q));
  return m;
}

TEST(BvhWriterReal, BvhFilesReadWrittenAndReadGiveTheSamePositions) {
  for (const char* name : {"131_01.bvh", "sample.bvh"}) {
    const std::string p = bvh_dir() + "/" + name;
    RC_REQUIRE_PATH(p);
    const BvhFile a = read_bvh(p);
    TempDir t;
    write_bvh(t.file("out.bvh"), a);
    const BvhFile b = read_bvh(t.file("out.bvh"));
    const double size = skeleton_size(a);
    const double worst = worst_fk_difference(a, b);
    EXPECT_LE(worst, 1e-6 * size) << name;
    EXPECT_EQ(b.motion, a.motion) << name;  // shortest round-trip numbers: exact
    // Through a clip (the writer's fixed layout): the same positions within 1e-6 of the size.
    const Clip c = clip_from_bvh(a);
    const BvhFile w = parse_bvh(format_bvh(bvh_from_clip(c, "w.bvh"), "w.bvh"), "w.bvh");
    const double worst_clip = worst_fk_difference(a, w);
    EXPECT_LE(worst_clip, 1e-6 * size) << name;
    std::cout << name << ": skeleton size " << size << ", worst fk difference after write " << worst << ", via clip layout "
              << worst_clip << "\n";
  }
}

TEST(BvhWriterReal, ExpmapToBvhToExpmapKeepsTheRotations) {
  for (const char* rel : {"/h36m/S5/walking_1.txt", "/cmu/test/walking/walking_1.txt"}) {
    const std::string p = rc::testing::data_dir() + rel;
    RC_REQUIRE_PATH(p);
    const Clip c = load_clip(p);
    TempDir t;
    write_bvh(t.file("c.bvh"), bvh_from_clip(c, t.file("c.bvh")));
    const Clip back = load_clip(t.file("c.bvh"));
    ASSERT_EQ(back.skeleton.names, c.skeleton.names) << rel;  // recognised as the same skeleton
    EXPECT_EQ(back.skeleton.offsets, c.skeleton.offsets) << rel;
    EXPECT_NEAR(back.fps, 50.0, 1e-9) << rel;
    double worst_rot = 0, worst_root = 0;
    for (int64_t f = 0; f < c.frames; ++f) {
      for (int j = 0; j < c.num_joints(); ++j)
        worst_rot = std::max(worst_rot, max_abs_diff(expmap_to_rotmat(back.rotation(f, j)), expmap_to_rotmat(c.rotation(f, j))));
      worst_root = std::max(worst_root, dist(back.root_position[static_cast<size_t>(f)], c.root_position[static_cast<size_t>(f)]));
    }
    EXPECT_LT(worst_rot, 1e-6) << rel;
    EXPECT_LT(worst_root, 1e-9) << rel;
    std::cout << rel << ": " << c.frames << " frames, worst rotation-matrix element difference " << worst_rot << ", root " << worst_root
              << "\n";
  }
}

// The CMU walk of docs/examples as BVH stands on the floor and walks: the root translation is
// written in the offsets' unit (70 x the expmap file's). Measured over its 150 frames: the
// lowest foot joint (LeftFoot .. RightToeSite) at y 57.2 .. 100.4 (the toe joint's centre above
// the sole; leg length ~940), the toe lower in each frame moves a median 1.26 units per frame
// in the ground plane (90th percentile 3.45) while the hips move 13.3. With the root unscaled
// the toes are at y -1089 and slide a median 12.2. Bounds: the lowest foot joint within
// [0, 120] (never under the floor, not more than ~20 above what the data holds); the stance toe
// slides a median below 2.5 and a 90th percentile below 6 (about twice what is measured and a
// fifth of the body's speed, so a foot dragged along with the hips fails).
TEST(BvhWriterReal, CmuWalkStandsOnTheFloorAndDoesNotSkate) {
  const Clip c = clip_from_expmap(read_expmap_text(rc::testing::source_dir() + "/docs/examples/cmu_walking.txt", 117));
  const BvhFile b = parse_bvh(format_bvh(bvh_from_clip(c, "w.bvh"), "w.bvh"), "w.bvh");
  ASSERT_EQ(b.frames, 150);
  const std::vector<std::string> feet = {"LeftFoot", "LeftToeBase", "LeftToeSite", "RightFoot", "RightToeBase", "RightToeSite"};
  const int left_toe = b.find("LeftToeBase"), right_toe = b.find("RightToeBase");
  ASSERT_GE(left_toe, 0);
  ASSERT_GE(right_toe, 0);
  double low_min = 1e300, low_max = -1e300;
  std::vector<double> slide;
  std::vector<Vec3> p = bvh_fk(b, 0);
  for (int64_t f = 0; f < b.frames; ++f) {
    double low = 1e300;
    for (const std::string& n : feet) low = std::min(low, p[static_cast<size_t>(b.find(n))][1]);
    low_min = std::min(low_min, low);
    low_max = std::max(low_max, low);
    if (f + 1 == b.frames) break;
    const std::vector<Vec3> q = bvh_fk(b, f + 1);
    const size_t toe = static_cast<size_t>(p[static_cast<size_t>(left_toe)][1] < p[static_cast<size_t>(right_toe)][1] ? left_toe : right_toe);
    slide.push_back(std::hypot(q[toe][0] - p[toe][0], q[toe][2] - p[toe][2]));
    p = q;
  }
  std::sort(slide.begin(), slide.end());
  const double median = slide[slide.size() / 2], p90 = slide[slide.size() * 9 / 10];
  EXPECT_GE(low_min, 0.0);
  EXPECT_LE(low_max, 120.0);
  EXPECT_LT(median, 2.5);
  EXPECT_LT(p90, 6.0);
  std::cout << "cmu_walking.bvh: lowest foot joint y " << low_min << " .. " << low_max << ", stance toe slide per frame median " << median
            << ", 90th percentile " << p90 << "\n";
}

}  // namespace
}  // namespace rc::motion
