// Clip construction from the three motion formats and conversion back (see clip.hpp).
// BVH local rotations are stored in the field's row-vector convention, exp(r_j) = R_local^T, so
// fk_expmap() on a BVH clip reproduces bvh_fk() for the joint that carries the translation and
// everything below it (all joints when that is the ROOT).
#include "motion/clip.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/error.hpp"
#include "core/file_extension.hpp"
#include "core/number_text.hpp"
#include "core/quote.hpp"

namespace rc::motion {

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  for (size_t i = 0; i < suffix.size(); ++i) {
    const char a = static_cast<char>(std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])));
    if (a != suffix[i]) return false;
  }
  return true;
}

}  // namespace

const Vec3& Clip::rotation(int64_t frame, int joint) const {
  RC_ASSERT(frame >= 0 && frame < frames && joint >= 0 && joint < num_joints(), "Clip::rotation: index out of range");
  return rotations[static_cast<size_t>(frame * num_joints() + joint)];
}

std::vector<double> Clip::frame_rotations(int64_t frame) const {
  const int j = num_joints();
  std::vector<double> out(static_cast<size_t>(3 * j));
  for (int k = 0; k < j; ++k)
    for (int c = 0; c < 3; ++c) out[static_cast<size_t>(3 * k + c)] = rotation(frame, k)[static_cast<size_t>(c)];
  return out;
}

Clip clip_from_expmap(const ExpmapSequence& seq, double fps) {
  Clip c;
  if (seq.values_per_frame == 99) {
    c.skeleton = h36m_skeleton();
  } else if (seq.values_per_frame == 117) {
    c.skeleton = cmu_skeleton();
  } else {
    rc::fail(seq.source + ": " + std::to_string(seq.values_per_frame) +
             " values per frame, expected 99 (H3.6M, 32 joints) or 117 (CMU, 38 joints)");
  }
  if (!(fps > 0.0) || !std::isfinite(fps)) rc::fail(seq.source + ": frame rate must be finite and > 0");
  c.fps = fps;
  c.frames = seq.frames;
  const int j = c.num_joints();
  c.root_position.reserve(static_cast<size_t>(seq.frames));
  c.rotations.reserve(static_cast<size_t>(seq.frames * j));
  for (int64_t f = 0; f < seq.frames; ++f) {
    const double* v = seq.frame(f);
    c.root_position.push_back({v[0], v[1], v[2]});
    for (int k = 0; k < j; ++k) c.rotations.push_back({v[3 + 3 * k], v[4 + 3 * k], v[5 + 3 * k]});
  }
  return c;
}

namespace {

struct Varying {
  int joint = -1;
  size_t channel = 0;  // index into the joint's channel list
  int64_t frame = -1;
};

std::string varying_text(const BvhFile& bvh, const Varying& v) {
  const BvhJoint& j = bvh.joints[static_cast<size_t>(v.joint)];
  const int col = j.first_channel + static_cast<int>(v.channel);
  return "joint " + core::quote_untrusted(j.name) + " has a varying " + channel_name(j.channels[v.channel]) + " channel (frame " +
         std::to_string(v.frame) + ": " + core::shortest_text(bvh.frame(v.frame)[col]) + ", frame 0: " +
         core::shortest_text(bvh.frame(0)[col]) + ")";
}

}  // namespace

// First frame (> 0) where motion column `col` differs from frame 0 by more than float32 noise,
// or -1. Exporters compute channels in float32 from world-space matrices and print them
// (Blender: %.6f), so a constant channel carries noise of the file's largest positions, not of
// its own value: in a Blender export of a CMU walk (root y ~1250) a 0 offset reads -1.3e-05 then
// 0.000267 (worst 4.9e-4 = 3.9e-7 of the largest position, ~7 float32 spacings). Constant:
// within 1e-4 + 1e-5 * `scale` (the file's largest |position channel|), 25 times that noise and
// still 1e-5 of the figure's size.
namespace {
constexpr double kConstantRelative = 1e-5, kConstantAbsolute = 1e-4;
}  // namespace

int64_t first_varying_frame(const BvhFile& bvh, int col, double scale) {
  if (bvh.frames == 0) return -1;
  const double v0 = bvh.frame(0)[col];
  const double tolerance = kConstantAbsolute + kConstantRelative * scale;
  for (int64_t f = 1; f < bvh.frames; ++f)
    if (std::fabs(bvh.frame(f)[col] - v0) > tolerance) return f;
  return -1;
}

double largest_position_channel(const BvhFile& bvh) {
  double m = 0.0;
  for (const BvhJoint& j : bvh.joints)
    for (size_t k = 0; k < j.channels.size(); ++k) {
      if (static_cast<int>(j.channels[k]) > 2) continue;  // rotation
      for (int64_t f = 0; f < bvh.frames; ++f) m = std::max(m, std::fabs(bvh.frame(f)[j.first_channel + static_cast<int>(k)]));
    }
  return m;
}

Clip clip_from_bvh(const BvhFile& bvh, std::string* note) {
  if (bvh.joints.empty()) rc::fail(bvh.source + ": BVH has no joints");
  for (size_t j = 1; j < bvh.joints.size(); ++j)
    if (bvh.joints[j].parent < 0)
      rc::fail(bvh.source + ": joint " + core::quote_untrusted(bvh.joints[j].name) + " is a second ROOT; a clip holds one root");
  // Every position channel that varies over the frames, in file order.
  std::vector<Varying> varying;
  const double scale = largest_position_channel(bvh);
  for (size_t j = 0; j < bvh.joints.size(); ++j) {
    const BvhJoint& bj = bvh.joints[j];
    for (size_t k = 0; k < bj.channels.size(); ++k) {
      if (static_cast<int>(bj.channels[k]) > 2) continue;  // rotation
      const int64_t f = first_varying_frame(bvh, bj.first_channel + static_cast<int>(k), scale);
      if (f >= 0) varying.push_back({static_cast<int>(j), k, f});
    }
  }
  // The joint whose translation becomes the clip's root translation: the ROOT if any of its
  // position channels varies, else the first joint with a varying one (files with six channels
  // everywhere often animate `Hips` under a static ROOT). A clip has one translation per frame,
  // so a varying position channel on any other joint cannot be represented.
  const int mover = varying.empty() ? 0 : varying.front().joint;
  for (const Varying& v : varying)
    if (v.joint != mover)
      rc::fail(bvh.source + ": " + varying_text(bvh, v) + ", and joint " + core::quote_untrusted(bvh.joints[static_cast<size_t>(mover)].name) +
               " already carries the clip's root translation; a clip holds one translation per frame (fk and BVH -> BVH convert "
               "keep every joint's translation)");
  if (mover != 0 && note)
    *note = bvh.source + ": ROOT " + core::quote_untrusted(bvh.joints[0].name) +
            " has constant position channels; the clip's root translation is that of joint " +
            core::quote_untrusted(bvh.joints[static_cast<size_t>(mover)].name) + " (the first joint with varying position channels: " +
            varying_text(bvh, varying.front()) + "), so the joints above it move with it in the clip";

  Clip c;
  c.fps = 1.0 / bvh.frame_time;
  c.fps_stated = true;
  c.frames = bvh.frames;
  for (size_t j = 0; j < bvh.joints.size(); ++j) {
    const BvhJoint& bj = bvh.joints[j];
    c.skeleton.names.push_back(bj.name);
    c.skeleton.parents.push_back(bj.parent);
    // Constant translations (OFFSET with position channels replacing axes, first frame's value)
    // become the bone; the mover keeps its OFFSET (rest pose) and moves by root_position.
    const bool rest = static_cast<int>(j) == mover || bvh.frames == 0;
    c.skeleton.offsets.push_back(rest ? bj.offset : bvh_local_translation(bvh, static_cast<int>(j), 0));
  }
  c.skeleton.validate();
  // The H3.6M / CMU skeleton's names: the dataset's clip, whose root translation is stored in
  // 1 / root_scale of the file's (offset) unit.
  const Skeleton* dataset = dataset_skeleton(c.skeleton.names);
  c.skeleton.root_scale = dataset ? dataset->root_scale : 1.0;
  if (dataset) c.skeleton.length_unit = dataset->length_unit;
  const int nj = c.num_joints();
  const Vec3& rest = bvh.joints[static_cast<size_t>(mover)].offset;
  const int mover_parent = bvh.joints[static_cast<size_t>(mover)].parent;
  c.root_position.reserve(static_cast<size_t>(bvh.frames));
  c.rotations.reserve(static_cast<size_t>(bvh.frames * nj));
  std::vector<Mat3> world;
  for (int64_t f = 0; f < bvh.frames; ++f) {
    const Vec3 t = bvh_local_translation(bvh, mover, f);
    Vec3 d{t[0] - rest[0], t[1] - rest[1], t[2] - rest[2]};  // displacement from the rest pose
    if (mover_parent >= 0) {  // in world axes: the parent's rotation turns the local displacement
      bvh_fk(bvh, f, &world);
      d = mat_vec(world[static_cast<size_t>(mover_parent)], d);
    }
    if (c.skeleton.root_scale != 1.0)
      for (double& v : d) v /= c.skeleton.root_scale;
    c.root_position.push_back(d);
    for (int j = 0; j < nj; ++j) c.rotations.push_back(rotmat_to_expmap(transpose(bvh_local_rotation(bvh, j, f))));
  }
  return c;
}

Clip clip_from_bvh(const BvhFile& bvh) { return clip_from_bvh(bvh, nullptr); }

std::vector<std::string> clip_csv_columns(const Skeleton& s) {
  std::vector<std::string> cols = {"root_x", "root_y", "root_z"};
  for (const std::string& n : s.names) {
    cols.push_back(n + "_rx");
    cols.push_back(n + "_ry");
    cols.push_back(n + "_rz");
  }
  return cols;
}

Clip clip_from_csv(const CsvTable& t, double fps) {
  const size_t nc = t.columns.size();
  if (nc < 6 || nc % 3 != 0)
    rc::fail("csv clip: " + std::to_string(nc) + " columns, expected root_x,root_y,root_z then 3 per joint");
  const char* root[3] = {"root_x", "root_y", "root_z"};
  for (int k = 0; k < 3; ++k)
    if (t.columns[static_cast<size_t>(k)] != root[k])
      rc::fail("csv clip: column " + std::to_string(k + 1) + " is " + core::quote_untrusted(t.columns[static_cast<size_t>(k)]) + ", expected '" + root[k] + "'");
  std::vector<std::string> names;
  for (size_t i = 3; i < nc; i += 3) {
    const std::string& a = t.columns[i];
    if (a.size() < 4 || !ends_with(a, "_rx"))
      rc::fail("csv clip: column " + std::to_string(i + 1) + " is " + core::quote_untrusted(a) + ", expected <joint>_rx");
    const std::string name = a.substr(0, a.size() - 3);
    for (int k = 1; k < 3; ++k) {
      const std::string want = name + (k == 1 ? "_ry" : "_rz");
      if (t.columns[i + static_cast<size_t>(k)] != want)
        rc::fail("csv clip: column " + std::to_string(i + 1 + static_cast<size_t>(k)) + " is " + core::quote_untrusted(t.columns[i + static_cast<size_t>(k)]) +
                 ", expected " + core::quote_untrusted(want));
    }
    names.push_back(name);
  }
  Clip c;
  if (names == h36m_skeleton().names) {
    c.skeleton = h36m_skeleton();
  } else if (names == cmu_skeleton().names) {
    c.skeleton = cmu_skeleton();
  } else {
    c.skeleton.names = names;
    c.skeleton.parents.assign(names.size(), -1);
    c.skeleton.offsets.assign(names.size(), Vec3{0.0, 0.0, 0.0});
  }
  if (!(fps > 0.0) || !std::isfinite(fps)) rc::fail("csv clip: frame rate must be finite and > 0");
  c.fps = fps;
  c.frames = t.rows;
  for (int64_t r = 0; r < t.rows; ++r) {
    const double* v = t.data.data() + static_cast<size_t>(r) * nc;
    c.root_position.push_back({v[0], v[1], v[2]});
    for (size_t k = 3; k < nc; k += 3) c.rotations.push_back({v[k], v[k + 1], v[k + 2]});
  }
  return c;
}

Clip load_clip(const std::string& path, ClipFormat format, std::string* note) {
  if (format == ClipFormat::Auto) {
    if (core::has_extension(path, ".bvh")) {
      format = ClipFormat::Bvh;
    } else if (core::has_extension(path, ".csv")) {
      format = ClipFormat::Csv;
    } else if (core::has_extension(path, ".txt")) {
      format = ClipFormat::ExpmapText;
    } else {
      rc::fail(core::shown_path(path) + ": cannot tell the format from the extension, expected .txt (expmap text), .bvh or .csv");
    }
  }
  switch (format) {
    case ClipFormat::Bvh: return clip_from_bvh(read_bvh(path), note);
    case ClipFormat::Csv: {
      try {
        const CsvTable t = read_csv_motion(path);
        Clip c = clip_from_csv(t, t.fps > 0.0 ? t.fps : 50.0);  // the stated rate, else 50 Hz as for the datasets' text
        c.fps_stated = t.fps > 0.0;
        return c;
      } catch (const rc::Error& e) {
        const std::string msg = e.what();
        if (msg.rfind(core::shown_path(path), 0) == 0) throw;
        rc::fail(core::shown_path(path) + ": " + msg);
      }
    }
    case ClipFormat::ExpmapText:
    case ClipFormat::Auto: break;
  }
  const ExpmapSequence seq = read_expmap_text(path, 0);
  Clip c = clip_from_expmap(seq, seq.fps > 0.0 ? seq.fps : 50.0);  // the stated rate, else the datasets' 50 Hz
  c.fps_stated = seq.fps > 0.0;
  return c;
}

void override_frame_rate(Clip& clip, double fps, const std::string& what) {
  if (!(fps > 0.0) || !std::isfinite(fps)) rc::fail(what + ": --fps must be finite and > 0, got " + core::shortest_text(fps));
  if (clip.fps_stated && fps != clip.fps)
    rc::fail(what + ": --fps " + core::shortest_text(fps) + " but the file states " + core::shortest_text(clip.fps) +
             " Hz; drop --fps (the file's rate is used)");
  clip.fps = fps;
}

ExpmapSequence clip_to_expmap(const Clip& clip) {
  ExpmapSequence s;
  const int j = clip.num_joints();
  s.frames = clip.frames;
  s.values_per_frame = 3 + 3 * static_cast<int64_t>(j);
  s.fps = clip.fps;  // written as the file's "# frame rate" line
  s.data.reserve(static_cast<size_t>(s.frames * s.values_per_frame));
  for (int64_t f = 0; f < clip.frames; ++f) {
    const Vec3& r = clip.root_position[static_cast<size_t>(f)];
    s.data.insert(s.data.end(), r.begin(), r.end());
    for (int k = 0; k < j; ++k) {
      const Vec3& q = clip.rotation(f, k);
      s.data.insert(s.data.end(), q.begin(), q.end());
    }
  }
  return s;
}

CsvTable clip_to_csv(const Clip& clip) {
  CsvTable t;
  t.columns = clip_csv_columns(clip.skeleton);
  const ExpmapSequence s = clip_to_expmap(clip);
  t.rows = s.frames;
  t.data = s.data;
  t.fps = clip.fps;  // written as the file's "# frame rate" line
  return t;
}

}  // namespace rc::motion
