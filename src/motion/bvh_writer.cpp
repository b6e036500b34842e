// BVH text out of a BvhFile, and a Clip's conversion into the writer's fixed layout (see
// bvh_writer.hpp). Numbers are printed with core::shortest_text, so reading the text back
// returns the same doubles; indentation is one tab per level, as Blender's exporter writes.
#include "motion/bvh_writer.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/number_text.hpp"
#include "core/quote.hpp"
#include "io/atomic_file.hpp"

namespace rc::motion {

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

bool writable_name(const std::string& n) {
  if (n.empty() || n.front() == ' ' || n.front() == '\t' || n.back() == ' ' || n.back() == '\t' || n.back() == '{') return false;
  for (const char ch : n) {
    const auto b = static_cast<unsigned char>(ch);
    if (b < 0x20 || b == 0x7f) return false;  // line breaks would end the name early
  }
  return true;
}

void put_vec(std::string& out, const Vec3& v) {
  for (int k = 0; k < 3; ++k) {
    out += ' ';
    out += core::shortest_text(v[static_cast<size_t>(k)]);
  }
}

}  // namespace

Vec3 rotmat_to_euler_zyx_degrees(const Mat3& r) {
  // R = Rz(a) Ry(b) Rx(c): R[2][0] = -sin b, R[1][0]/R[0][0] = tan a, R[2][1]/R[2][2] = tan c.
  const double cb = std::hypot(r[0], r[3]);
  const double b = std::atan2(-r[6], cb);
  double a = 0.0, c = 0.0;
  if (cb > 1e-12) {
    a = std::atan2(r[3], r[0]);
    c = std::atan2(r[7], r[8]);
  } else {  // gimbal lock: with c = 0, R[0][1] = -sin a and R[1][1] = cos a
    a = std::atan2(-r[1], r[4]);
  }
  return {a * kRadToDeg, b * kRadToDeg, c * kRadToDeg};
}

std::string format_bvh(const BvhFile& bvh, const std::string& what) {
  if (bvh.joints.empty()) rc::fail(what + ": no joints to write");
  if (!(bvh.frame_time >= kMinBvhFrameTime && bvh.frame_time <= kMaxBvhFrameTime))  // what parse_bvh reads back
    rc::fail(what + ": frame time " + core::shortest_text(bvh.frame_time) + " s, expected 1e-06 to 3600 s");
  int64_t channels = 0;
  for (const BvhJoint& j : bvh.joints) {
    if (!writable_name(j.name))
      rc::fail(what + ": joint name " + core::quote_untrusted(j.name) +
               " cannot be written to BVH (expected a non-empty name without control bytes, outer blanks or a final '{')");
    RC_ASSERT(j.first_channel == channels, "format_bvh: channel columns out of order");
    channels += static_cast<int64_t>(j.channels.size());
  }
  RC_ASSERT(channels == bvh.channels_per_frame && static_cast<int64_t>(bvh.motion.size()) == bvh.frames * channels,
            "format_bvh: motion size does not match the channels");
  for (const BvhJoint& j : bvh.joints)
    for (double v : j.offset)
      if (!std::isfinite(v)) rc::fail(what + ": joint " + core::quote_untrusted(j.name) + " has a non-finite OFFSET");
  for (size_t i = 0; i < bvh.motion.size(); ++i)
    if (!std::isfinite(bvh.motion[i]))
      rc::fail(what + ": non-finite motion value at frame " + std::to_string(static_cast<int64_t>(i) / channels) + ", channel " +
               std::to_string(static_cast<int64_t>(i) % channels + 1));

  std::vector<std::vector<int>> sites(bvh.joints.size());
  for (size_t e = 0; e < bvh.end_sites.size(); ++e) sites.at(static_cast<size_t>(bvh.end_sites[e].parent)).push_back(static_cast<int>(e));
  std::string out = "HIERARCHY\n";
  if (!bvh.comment.empty()) {
    RC_ASSERT(bvh.comment.find_first_of("\r\n") == std::string::npos, "format_bvh: the comment must be one line");
    out += "# " + bvh.comment + "\n";
  }
  std::vector<int> open;  // joints whose '}' is still to be written: the chain to the current one
  auto close_one = [&]() {
    open.pop_back();
    out.append(open.size(), '\t');
    out += "}\n";
  };
  for (size_t j = 0; j < bvh.joints.size(); ++j) {
    const BvhJoint& bj = bvh.joints[j];
    while (!open.empty() && open.back() != bj.parent) close_one();
    if (bj.parent >= 0 && open.empty())
      rc::fail(what + ": joint " + core::quote_untrusted(bj.name) + " does not follow its parent depth-first; cannot nest it in BVH");
    const std::string ind(open.size(), '\t');
    out += ind;
    out += bj.parent < 0 ? "ROOT " : "JOINT ";
    out += bj.name;
    out += '\n';
    out += ind + "{\n";
    out += ind + "\tOFFSET";
    put_vec(out, bj.offset);
    out += '\n';
    out += ind + "\tCHANNELS " + std::to_string(bj.channels.size());
    for (BvhChannel c : bj.channels) {
      out += ' ';
      out += channel_name(c);
    }
    out += '\n';
    for (int e : sites[j]) {
      out += ind + "\tEnd Site\n" + ind + "\t{\n" + ind + "\t\tOFFSET";
      put_vec(out, bvh.end_sites[static_cast<size_t>(e)].offset);
      out += '\n';
      out += ind + "\t}\n";
    }
    open.push_back(static_cast<int>(j));
  }
  while (!open.empty()) close_one();
  out += "MOTION\nFrames: " + std::to_string(bvh.frames) + "\nFrame Time: " + core::shortest_text(bvh.frame_time) + "\n";
  for (int64_t f = 0; f < bvh.frames; ++f) {
    const double* row = bvh.motion.data() + f * channels;
    for (int64_t k = 0; k < channels; ++k) {
      if (k) out += ' ';
      out += core::shortest_text(row[k]);
    }
    out += '\n';
  }
  return out;
}

void write_bvh(const std::string& path, const BvhFile& bvh) { io::write_file_atomic(path, format_bvh(bvh, path)); }

BvhFile bvh_from_clip(const Clip& clip, const std::string& what) {
  const Skeleton& s = clip.skeleton;
  const int n = s.num_joints();
  if (n == 0) rc::fail(what + ": the clip has no joints");
  int roots = 0;
  for (int p : s.parents) roots += p < 0 ? 1 : 0;
  if (roots != 1)
    rc::fail(what + ": the clip's skeleton has " + std::to_string(roots) +
             " roots, expected one hierarchy (a CSV clip needs the H3.6M or CMU joint names for its bones); cannot write BVH");
  if (!(clip.fps > 0.0) || !std::isfinite(clip.fps)) rc::fail(what + ": frame rate must be finite and > 0 to write BVH");
  // Depth-first order, children in index order (the identity for the H3.6M and CMU skeletons).
  std::vector<std::vector<int>> children(static_cast<size_t>(n));
  int root = 0;
  for (int j = 0; j < n; ++j) {
    if (s.parents[static_cast<size_t>(j)] < 0) root = j;
    else children[static_cast<size_t>(s.parents[static_cast<size_t>(j)])].push_back(j);
  }
  std::vector<int> order, stack = {root};
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    order.push_back(j);
    const std::vector<int>& ch = children[static_cast<size_t>(j)];
    for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back(*it);
  }
  std::vector<int> position(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) position[static_cast<size_t>(order[static_cast<size_t>(i)])] = i;

  BvhFile b;
  b.source = what;
  b.frames = clip.frames;
  b.frame_time = 1.0 / clip.fps;
  b.comment = "written by reschunk: " + (s.length_unit.empty() ? std::string("lengths (OFFSET, root position) in the source clip's unit")
                                                                : "lengths (OFFSET, root position) in " + s.length_unit);
  const std::vector<BvhChannel> root_channels = {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition,
                                                 BvhChannel::Zrotation, BvhChannel::Yrotation, BvhChannel::Xrotation};
  const std::vector<BvhChannel> joint_channels = {BvhChannel::Zrotation, BvhChannel::Yrotation, BvhChannel::Xrotation};
  int col = 0;
  for (int j : order) {
    BvhJoint bj;
    bj.name = s.names.at(static_cast<size_t>(j));
    const int p = s.parents[static_cast<size_t>(j)];
    bj.parent = p < 0 ? -1 : position[static_cast<size_t>(p)];
    bj.offset = s.offsets[static_cast<size_t>(j)];
    bj.channels = p < 0 ? root_channels : joint_channels;
    bj.first_channel = col;
    col += static_cast<int>(bj.channels.size());
    if (children[static_cast<size_t>(j)].empty()) {
      const Vec3& o = bj.offset;
      b.end_sites.push_back({position[static_cast<size_t>(j)], {0.25 * o[0], 0.25 * o[1], 0.25 * o[2]}});
    }
    b.joints.push_back(std::move(bj));
  }
  b.channels_per_frame = col;
  b.motion.reserve(static_cast<size_t>(clip.frames * col));
  for (int64_t f = 0; f < clip.frames; ++f) {
    for (int j : order) {
      if (s.parents[static_cast<size_t>(j)] < 0) {
        const Vec3& o = s.offsets[static_cast<size_t>(j)];
        const Vec3& t = clip.root_position.at(static_cast<size_t>(f));
        for (int k = 0; k < 3; ++k) b.motion.push_back(o[static_cast<size_t>(k)] + s.root_scale * t[static_cast<size_t>(k)]);
      }
      const Vec3 zyx = rotmat_to_euler_zyx_degrees(transpose(expmap_to_rotmat(clip.rotation(f, j))));
      b.motion.insert(b.motion.end(), zyx.begin(), zyx.end());
    }
  }
  return b;
}

}  // namespace rc::motion
