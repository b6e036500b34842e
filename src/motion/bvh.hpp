// BVH (Biovision hierarchy) reader and its forward kinematics (docs/skeletons.md "BVH skeletons").
//
// A small parser over a position-tracking cursor produces flat arrays: joints in file order
// (parents before children), each with OFFSET and a channel list (0, 3 or 6 channels, any
// order); End Sites are kept separately as offset-only leaves. Every error names
// file:line:col and says what was expected and what was found; file text in a message is
// escaped and cut (core/quote.hpp). The hierarchy is read with an explicit stack (no recursion
// per nesting level), and joint count and depth are bounded before anything is stored.
// FK: R_j = R_par * R_local, p_j = p_par + R_par * t_j, where t_j is the OFFSET (the rest pose)
// for a joint without position channels and the position channels (an axis without one: 0, as
// Blender's importer reads it) for a joint with any, Euler
// degrees composed in listed order (column vectors). Writing: bvh_writer.hpp. No retargeting.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "motion/rotation.hpp"

namespace rc::motion {

// Bounds checked while parsing, before a joint is stored: real rigs (fingers and face included)
// have a few hundred joints and chains of a few dozen.
constexpr int kMaxBvhJoints = 10000;  // ROOT + JOINT blocks in one file (End Sites: as many)
constexpr int kMaxBvhDepth = 1000;    // joints open at once (nesting levels)
// What the frames imply, checked at the Frames/Frame Time lines before the motion is allocated:
// (joints + End Sites) x frames positions for FK, a CSV row per frame (fk, convert, render), and
// a frame rate whose products stay finite. 2^24 joint-frames are 400 MB of positions: 36 points
// (the CMU skeleton with its End Sites) at 120 Hz for 64 minutes.
constexpr uint64_t kMaxBvhJointFrames = uint64_t{1} << 24;
constexpr double kMinBvhFrameTime = 1e-6;  // seconds: 1 MHz
constexpr double kMaxBvhFrameTime = 3600.0;  // one frame per hour

enum class BvhChannel { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };
const char* channel_name(BvhChannel c);

struct BvhJoint {
  std::string name;
  int parent = -1;                   // index into BvhFile::joints, -1 for the root
  Vec3 offset{0.0, 0.0, 0.0};
  std::vector<BvhChannel> channels;  // in file order
  int first_channel = 0;             // column of channels[0] in a motion line
};

struct BvhEndSite {
  int parent = 0;  // the joint it ends
  Vec3 offset{0.0, 0.0, 0.0};
};

struct BvhFile {
  std::vector<BvhJoint> joints;
  std::vector<BvhEndSite> end_sites;
  int64_t frames = 0;
  double frame_time = 0.0;      // seconds per frame
  int64_t channels_per_frame = 0;
  std::vector<double> motion;   // frames x channels_per_frame, row-major, as in the file
  std::string source;
  // Written as "# comment" after HIERARCHY when not empty (one line); '#' lines between the
  // ROOT blocks are skipped when reading (Blender's importer skips them too).
  std::string comment;

  const double* frame(int64_t f) const;  // RC_ASSERT on range
  int find(const std::string& name) const;  // joint index, -1 if absent
};

BvhFile read_bvh(const std::string& path);
// Parses text already in memory; `name` is used in error messages.
BvhFile parse_bvh(const std::string& text, const std::string& name);
// With allow_nonfinite, NaN/Inf motion values are kept (for `reschunk inspect`).
BvhFile parse_bvh(const std::string& text, const std::string& name, bool allow_nonfinite);

// Local rotation of joint j at frame f (its rotation channels composed in listed order; identity
// for a joint without rotation channels) and local translation: the OFFSET for a joint without
// position channels, else the channels' values (an axis without a channel: 0).
Mat3 bvh_local_rotation(const BvhFile& bvh, int joint, int64_t frame);
Vec3 bvh_local_translation(const BvhFile& bvh, int joint, int64_t frame);

// World positions of all joints (End Sites excluded) at frame f, root translation included.
std::vector<Vec3> bvh_fk(const BvhFile& bvh, int64_t frame);
// Same, also returning world rotations (one per joint).
std::vector<Vec3> bvh_fk(const BvhFile& bvh, int64_t frame, std::vector<Mat3>* world_rotations);

// `reschunk fk --bvh`: CSV with a first line "# frame rate: R Hz" (R = 1 / Frame Time), the header
// frame,joint,x,y,z, one row per frame and joint (joint = joint name), shortest exact numbers, written to a temporary file renamed into place.
void write_bvh_positions_csv(const BvhFile& bvh, const std::string& out_path);
// The same CSV text (`what` names the output in errors), for stdout.
std::string format_bvh_positions_csv(const BvhFile& bvh, const std::string& what);

}  // namespace rc::motion
