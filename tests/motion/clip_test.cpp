// Tests for src/motion/clip.cpp: clips from expmap text (H3.6M / CMU), BVH (row-vector expmaps
// whose field FK reproduces the BVH FK) and CSV, conversions back, and the refusals.
#include "motion/clip.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "motion/fk.hpp"
#include "motion/temp_dir.hpp"
#include "support/paths.hpp"

namespace rc::motion {
namespace {

using rc::testing::fails_with;
using rc::testing::TempDir;

double dist(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

ExpmapSequence synthetic(int64_t frames, int64_t values) {
  ExpmapSequence s;
  s.frames = frames;
  s.values_per_frame = values;
  s.source = "synthetic";
  for (int64_t i = 0; i < frames * values; ++i) s.data.push_back(0.001 * static_cast<double>(i % 997) - 0.3);
  return s;
}

TEST(Clip, FromExpmapH36mAndCmu) {
  const ExpmapSequence s = synthetic(4, 99);
  const Clip c = clip_from_expmap(s);
  EXPECT_EQ(c.num_joints(), 32);
  EXPECT_EQ(c.frames, 4);
  EXPECT_EQ(c.fps, 50.0);
  EXPECT_EQ(c.skeleton.names, h36m_skeleton().names);
  EXPECT_EQ(c.root_position[2], (Vec3{s.frame(2)[0], s.frame(2)[1], s.frame(2)[2]}));
  EXPECT_EQ(c.rotation(3, 31), (Vec3{s.frame(3)[96], s.frame(3)[97], s.frame(3)[98]}));
  const std::vector<double> fr = c.frame_rotations(1);
  ASSERT_EQ(fr.size(), 96u);
  for (int k = 0; k < 96; ++k) EXPECT_EQ(fr[static_cast<size_t>(k)], s.frame(1)[3 + k]);
  EXPECT_EQ(clip_to_expmap(c).data, s.data);
  EXPECT_EQ(clip_from_expmap(synthetic(2, 117)).num_joints(), 38);
  EXPECT_TRUE(fails_with([] { clip_from_expmap(synthetic(2, 96)); }, {"synthetic", "96 values per frame", "99", "117"}));
  EXPECT_THROW(clip_from_expmap(synthetic(2, 99), 0.0), rc::Error);
}

TEST(Clip, CsvRoundTripAndColumnNames) {
  const Clip c = clip_from_expmap(synthetic(3, 99));
  const CsvTable t = clip_to_csv(c);
  ASSERT_EQ(t.columns.size(), 99u);
  EXPECT_EQ(t.columns[0], "root_x");
  EXPECT_EQ(t.columns[2], "root_z");
  EXPECT_EQ(t.columns[3], "Hips_rx");
  EXPECT_EQ(t.columns[5], "Hips_rz");
  EXPECT_EQ(t.columns[98], "RightWristSite_rz");
  TempDir d;
  const std::string p = d.file("c.csv");
  write_csv_motion(p, t);
  const Clip b = load_clip(p);
  EXPECT_EQ(b.skeleton.parents, h36m_skeleton().parents);  // recognised by its names
  EXPECT_EQ(b.rotations, c.rotations);
  EXPECT_EQ(b.root_position, c.root_position);
  // Unknown names give a names-only skeleton.
  CsvTable u;
  u.columns = {"root_x", "root_y", "root_z", "a_rx", "a_ry", "a_rz"};
  u.rows = 1;
  u.data = {1, 2, 3, 4, 5, 6};
  const Clip n = clip_from_csv(u);
  EXPECT_EQ(n.skeleton.names, (std::vector<std::string>{"a"}));
  EXPECT_EQ(n.rotation(0, 0), (Vec3{4, 5, 6}));
  u.columns = {"root_x", "root_y", "root_z", "a_rx", "a_ry", "b_rz"};
  EXPECT_TRUE(fails_with([&] { clip_from_csv(u); }, {"column 6", "'b_rz'", "'a_rz'"}));
  u.columns = {"x", "root_y", "root_z", "a_rx", "a_ry", "a_rz"};
  EXPECT_TRUE(fails_with([&] { clip_from_csv(u); }, {"column 1", "'root_x'"}));
  u.columns = {"root_x", "root_y", "root_z", "a_rx", "a_ry"};
  u.data = {1, 2, 3, 4, 5};
  EXPECT_THROW(clip_from_csv(u), rc::Error);
  const std::string bad = d.write("bad.csv", "root_x,root_y,root_z,a_rx,a_ry,q\n1,2,3,4,5,6\n");
  EXPECT_TRUE(fails_with([&] { load_clip(bad); }, {bad, "'q'"}));
  EXPECT_TRUE(fails_with([&] { load_clip(d.file("x.dat")); }, {"x.dat", "extension"}));
}

TEST(Clip, FromRealH36mFile) {
  const std::string path = rc::testing::data_dir() + "/h36m/S5/walking_1.txt";
  RC_REQUIRE_PATH(path);
  const Clip c = load_clip(path);
  EXPECT_EQ(c.frames, 3000);
  EXPECT_EQ(c.num_joints(), 32);
  const ExpmapSequence s = read_expmap_text(path, 99);
  EXPECT_EQ(clip_to_expmap(c).data, s.data);
}

TEST(Clip, FromBvhReproducesBvhForwardKinematics) {
  const std::string path = rc::testing::shared_dir() + "/data/bvh/131_01.bvh";
  RC_REQUIRE_PATH(path);
  const BvhFile b = read_bvh(path);
  const Clip c = clip_from_bvh(b);
  EXPECT_EQ(c.num_joints(), 31);
  EXPECT_EQ(c.frames, 994);
  EXPECT_NEAR(c.fps, 1 / 0.0083333, 1e-9);
  EXPECT_EQ(c.skeleton.names[0], "Hips");
  double worst = 0, worst_rot = 0;
  for (int64_t f = 0; f < c.frames; f += 13) {
    // Rotations: exp(r) is the transposed local matrix (row-vector convention).
    for (int j = 0; j < c.num_joints(); ++j) {
      const Mat3 want = transpose(bvh_local_rotation(b, j, f));
      const Mat3 got = expmap_to_rotmat(c.rotation(f, j));
      for (size_t i = 0; i < 9; ++i) worst_rot = std::max(worst_rot, std::fabs(got[i] - want[i]));
      EXPECT_LE(std::sqrt(c.rotation(f, j)[0] * c.rotation(f, j)[0] + c.rotation(f, j)[1] * c.rotation(f, j)[1] +
                          c.rotation(f, j)[2] * c.rotation(f, j)[2]),
                3.14159265358979323846 + 1e-12);
    }
    const std::vector<double> r = c.frame_rotations(f);
    const std::vector<Vec3> p = fk_expmap(c.skeleton, r.data(), c.root_position[static_cast<size_t>(f)]);
    const std::vector<Vec3> q = bvh_fk(b, f);
    for (size_t j = 0; j < p.size(); ++j) worst = std::max(worst, dist(p[j], q[j]));
  }
  EXPECT_LT(worst_rot, 1e-13);
  // fk_expmap uses the field's k = r/(|r| + 1.2e-7): each matrix is off by ~1.2e-7/|r|, which
  // over chains of up to ~40 units gives a few 1e-6 units (measured 3.3e-6); 1e-5 catches any
  // convention error (a wrong transpose moves joints by whole units).
  EXPECT_LT(worst, 1e-5) << worst;
  std::cout << "131_01: worst |fk_expmap(clip) - bvh_fk| = " << worst << " units\n";
  // Expmap text written from a BVH clip: 3 + 3 x 31 values per frame.
  EXPECT_EQ(clip_to_expmap(c).values_per_frame, 96);
}

TEST(Clip, SampleBvhWithSixChannelsOnEveryJoint) {
  const std::string path = rc::testing::shared_dir() + "/data/bvh/sample.bvh";
  RC_REQUIRE_PATH(path);
  const BvhFile b = read_bvh(path);
  const Clip c = clip_from_bvh(b);
  EXPECT_EQ(c.num_joints(), 19);
  EXPECT_NEAR(c.fps, 1 / 0.0333333, 1e-9);
  double worst = 0;
  for (int64_t f = 0; f < c.frames; f += 11) {
    const std::vector<double> r = c.frame_rotations(f);
    const std::vector<Vec3> p = fk_expmap(c.skeleton, r.data(), c.root_position[static_cast<size_t>(f)]);
    const std::vector<Vec3> q = bvh_fk(b, f);
    for (size_t j = 0; j < p.size(); ++j) worst = std::max(worst, dist(p[j], q[j]));
  }
  // Folded print noise (< 1e-6 relative of each position channel) plus the field's epsilon, over
  // a larger skeleton than 131_01 (measured 1.7e-5 units).
  EXPECT_LT(worst, 5e-5) << worst;
  std::cout << "sample: worst |fk_expmap(clip) - bvh_fk| = " << worst << " units\n";
}

TEST(Clip, BvhPositionChannelsOnNonRootJoints) {
  const std::string base =
      "HIERARCHY\nROOT R\n{\n OFFSET 1 0 0\n CHANNELS 3 Xposition Yposition Zposition\n JOINT A\n {\n  OFFSET 0 1 0\n"
      "  CHANNELS 4 Xposition Zrotation Yposition Zposition\n  End Site\n  {\n   OFFSET 0 1 0\n  }\n }\n}\nMOTION\nFrames: 2\n"
      "Frame Time: 0.5\n";
  // Constant non-root positions replace the OFFSET axes and become the bone: A's (0.5, 0, 0),
  // not OFFSET + channels = (0.5, 1, 0). The root keeps its OFFSET (rest pose) as offset, and
  // root_position is the displacement from it: channels (5, 6, 8) - OFFSET (1, 0, 0).
  std::string note = "unchanged";
  const Clip c = clip_from_bvh(parse_bvh(base + "5 6 7 0.5 90 0 0\n5 6 8 0.5 0 0 0\n", "c.bvh"), &note);
  EXPECT_EQ(note, "unchanged");  // the ROOT carries the translation: nothing to say
  EXPECT_EQ(c.fps, 2.0);
  EXPECT_EQ(c.skeleton.offsets[0], (Vec3{1, 0, 0}));
  EXPECT_EQ(c.skeleton.offsets[1], (Vec3{0.5, 0, 0}));
  EXPECT_EQ(c.root_position[1], (Vec3{4, 6, 8}));
  // Rotation 90 about z, stored as exp(r) = Rz(90)^T: r = (0, 0, -pi/2).
  EXPECT_NEAR(c.rotation(0, 1)[2], -3.14159265358979323846 / 2, 1e-15);
  // Print noise below 1e-6 relative still counts as constant (first frame's value is kept).
  EXPECT_EQ(clip_from_bvh(parse_bvh(base + "5 6 7 0.5 90 0 0\n5 6 8 0.5000001 0 1e-12 0\n", "n.bvh")).skeleton.offsets[1],
            (Vec3{0.5, 0, 0}));
  // Float32 noise as Blender's exporter prints it is constant: within 1e-4 + 1e-5 S, S the
  // file's largest |position channel|. Spine's Xposition 15.735707 then 15.735682 (S = 15.74):
  EXPECT_EQ(clip_from_bvh(parse_bvh(base + "5 6 7 15.735707 90 0 0\n5 6 8 15.735682 0 -0.00009 0\n", "b.bvh")).skeleton.offsets[1],
            (Vec3{15.735707, 0, 0}));
  // LHipJoint's 0 offset under a root at y ~1250 (S = 1250.5: bound 0.0126), -1.3e-05 then 0.000267:
  EXPECT_EQ(clip_from_bvh(parse_bvh(base + "5 1250 7 0 90 -0.000013 0\n5 1250.5 8 0 0 0.000267 0\n", "l.bvh")).skeleton.offsets[1],
            (Vec3{0, -0.000013, 0}));
  // Just past the bound (1e-4 + 1.5735707e-4 = 2.5735707e-4) it is motion, and refused here;
  // so is a 2e-4 change in a file whose largest position is 8 (bound 1.8e-4).
  EXPECT_TRUE(fails_with([&] { clip_from_bvh(parse_bvh(base + "5 6 7 15.735707 90 0 0\n5 6 8 15.735965 0 0 0\n", "m.bvh")); },
                         {"m.bvh", "varying Xposition", "frame 1: 15.735965"}));
  EXPECT_TRUE(fails_with([&] { clip_from_bvh(parse_bvh(base + "5 6 7 0 90 0 0\n5 6 8 0.0002 0 0 0\n", "z.bvh")); },
                         {"z.bvh", "varying Xposition", "frame 1: 2e-04"}));
  // A second moving joint cannot be represented: the error names joint, channel and frame.
  EXPECT_TRUE(fails_with([&] { clip_from_bvh(parse_bvh(base + "5 6 7 0.5 90 0 0\n5 6 8 0.7 0 0 0\n", "v.bvh")); },
                         {"v.bvh", "joint 'A'", "varying Xposition", "frame 1: 0.7, frame 0: 0.5", "joint 'R' already carries"}));
}

// The field's row-vector FK (fk.hpp) with the exact Rodrigues matrix instead of the field's
// epsilon formula, so a representation error is not hidden under the epsilon's ~1e-7 relative.
std::vector<Vec3> exact_fk(const Clip& c, int64_t f) {
  const int n = c.num_joints();
  std::vector<Vec3> p(static_cast<size_t>(n));
  std::vector<Mat3> g(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    const Mat3 r = expmap_to_rotmat(c.rotation(f, j));
    const int par = c.skeleton.parents[static_cast<size_t>(j)];
    const Vec3& o = c.skeleton.offsets[static_cast<size_t>(j)];
    if (par < 0) {
      const Vec3& t = c.root_position[static_cast<size_t>(f)];
      p[static_cast<size_t>(j)] = {o[0] + t[0], o[1] + t[1], o[2] + t[2]};
      g[static_cast<size_t>(j)] = r;
    } else {
      const Vec3 d = vec_mat(o, g[static_cast<size_t>(par)]);
      const Vec3& pp = p[static_cast<size_t>(par)];
      p[static_cast<size_t>(j)] = {pp[0] + d[0], pp[1] + d[1], pp[2] + d[2]};
      g[static_cast<size_t>(j)] = mat_mul(r, g[static_cast<size_t>(par)]);
    }
  }
  return p;
}

TEST(Clip, BvhWithStaticRootTakesTheFirstMovingJoint) {
  // joint_Root: six constant channels; Hips carries the motion (translation and rotation).
  const std::string text =
      "HIERARCHY\nROOT joint_Root\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      " JOINT Hips\n {\n  OFFSET 0 90 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "  JOINT Leg\n  {\n   OFFSET 10 -40 0\n   CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "   End Site\n   {\n    OFFSET 0 -45 0\n   }\n  }\n }\n}\nMOTION\nFrames: 3\nFrame Time: 0.04\n"
      "0 0 0 0 0 90 0 90 0 0 0 0 10 -40 0 0 0 0\n"
      "0 0 0 0 0 90 5 91 -2 90 0 0 10 -40 0 30 0 0\n"
      "0 0 0 0 0 90 10 89 -4 0 0 0 10 -40 0 0 20 0\n";
  const BvhFile b = parse_bvh(text, "static.bvh");
  std::string note;
  const Clip c = clip_from_bvh(b, &note);
  EXPECT_NE(note.find("ROOT 'joint_Root' has constant position channels"), std::string::npos) << note;
  EXPECT_NE(note.find("joint 'Hips'"), std::string::npos) << note;
  EXPECT_NE(note.find("varying Xposition channel (frame 1"), std::string::npos) << note;
  EXPECT_EQ(c.skeleton.offsets[1], (Vec3{0, 90, 0}));  // Hips' rest OFFSET
  // The ROOT is turned 90 about y, so Hips' local displacement (5, 1, -2) is (-2, 1, -5) in world
  // axes; Hips and everything below it land where bvh_fk puts them.
  EXPECT_LT(dist(c.root_position[1], {-2, 1, -5}), 1e-12);
  for (int64_t f = 0; f < 3; ++f) {
    const std::vector<Vec3> p = exact_fk(c, f);
    const std::vector<Vec3> q = bvh_fk(b, f);
    for (size_t j = 1; j < 3; ++j) EXPECT_LT(dist(p[j], q[j]), 1e-12) << f << " " << j;
    EXPECT_LT(dist(p[0], c.root_position[static_cast<size_t>(f)]), 1e-12);  // the ROOT moves along
  }
}

}  // namespace
}  // namespace rc::motion
