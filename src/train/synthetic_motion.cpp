// Procedural periodic motion on a small stick figure (see synthetic_motion.hpp).
// r_jc(t) = rest_jc + A_jc sin(w t + phi_jc) + 0.3 A_jc sin(2 w t + psi_jc), w = 2 pi f / 25 Hz.
#include "train/synthetic_motion.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "motion/fk.hpp"

namespace rc::train {

namespace {

constexpr double kPi = 3.14159265358979323846;

motion::Skeleton build_skeleton() {
  motion::Skeleton s;
  auto add = [&](const char* name, int parent, double x, double y, double z) {
    s.names.push_back(name);
    s.parents.push_back(parent);
    s.offsets.push_back({x, y, z});
  };
  add("hips", -1, 0, 0, 0);            // 0
  add("spine", 0, 0, 200, 0);          // 1
  add("neck", 1, 0, 250, 0);           // 2
  add("head_end", 2, 0, 150, 0);       // 3
  add("l_shoulder", 1, 170, 220, 0);   // 4
  add("l_elbow", 4, 0, -280, 0);       // 5
  add("l_hand_end", 5, 0, -250, 0);    // 6
  add("r_shoulder", 1, -170, 220, 0);  // 7
  add("r_elbow", 7, 0, -280, 0);       // 8
  add("r_hand_end", 8, 0, -250, 0);    // 9
  add("l_hip", 0, 100, -50, 0);        // 10
  add("l_knee", 10, 0, -440, 0);       // 11
  add("l_foot_end", 11, 0, -430, 0);   // 12
  add("r_hip", 0, -100, -50, 0);       // 13
  add("r_knee", 13, 0, -440, 0);       // 14
  add("r_foot_end", 14, 0, -430, 0);   // 15
  s.validate();
  return s;
}

// Amplitude scale (radians) per rotating joint, and which side it is on (+1 left, -1 right, 0 centre).
struct JointStyle {
  double amplitude;
  int side;
};
const JointStyle kStyle[11] = {
    {0.08, 0},  // hips (root orientation; zeroed by the metric)
    {0.15, 0},  // spine
    {0.20, 0},  // neck
    {0.60, 1},  // l_shoulder
    {0.50, 1},  // l_elbow
    {0.60, -1}, // r_shoulder
    {0.50, -1}, // r_elbow
    {0.55, -1}, // l_hip (swings with the right arm)
    {0.50, -1}, // l_knee
    {0.55, 1},  // r_hip
    {0.50, 1},  // r_knee
};

double uniform(core::Rng& rng, double lo, double hi) { return lo + (hi - lo) * rng.uniform_double(); }

}  // namespace

const motion::Skeleton& synthetic_skeleton() {
  static const motion::Skeleton s = build_skeleton();
  return s;
}

const std::vector<int>& synthetic_used_joints() {
  static const std::vector<int> used = {0, 1, 2, 4, 5, 7, 8, 10, 11, 13, 14};
  return used;
}

motion::MotionSet make_synthetic_motion(const SyntheticOptions& o) {
  if (o.sequences < 1) rc::fail("synthetic motion: sequences must be >= 1, got " + std::to_string(o.sequences));
  if (o.frames < 2) rc::fail("synthetic motion: frames must be >= 2, got " + std::to_string(o.frames));
  const int nj = static_cast<int>(synthetic_used_joints().size());
  const int64_t K = 3 * nj;
  motion::MotionSet set;
  set.fps = 25.0;
  set.channels = K;
  core::Rng rng(o.seed * 0x9E3779B97F4A7C15ull + 0x5EEDull);
  for (int i = 0; i < o.sequences; ++i) {
    motion::MotionSequence seq;
    seq.name = "synthetic/" + std::to_string(o.seed) + "_" + std::to_string(i);
    seq.action = "synthetic";
    seq.subject = "synthetic";
    seq.subaction = i;
    seq.frames = o.frames;
    seq.channels = K;
    seq.data.assign(static_cast<size_t>(o.frames * K), 0.0f);
    const double freq = uniform(rng, 0.6, 1.5);       // Hz
    const double w = 2.0 * kPi * freq / 25.0;         // radians per frame
    const double gait_phase = uniform(rng, 0.0, 2.0 * kPi);
    const double energy = uniform(rng, 0.5, 1.0);     // overall amplitude of this sequence
    for (int j = 0; j < nj; ++j) {
      for (int c = 0; c < 3; ++c) {
        // The main swing is about x (c = 0); the other axes move less.
        const double axis_scale = c == 0 ? 1.0 : 0.3;
        const double amp = energy * kStyle[j].amplitude * axis_scale * uniform(rng, 0.6, 1.0);
        const double side_phase = kStyle[j].side < 0 ? kPi : 0.0;
        const double phi = gait_phase + side_phase + uniform(rng, -0.4, 0.4);
        const double psi = uniform(rng, 0.0, 2.0 * kPi);
        const double rest = uniform(rng, -0.15, 0.15);
        for (int64_t t = 0; t < o.frames; ++t) {
          const double v = rest + amp * std::sin(w * static_cast<double>(t) + phi) +
                           0.3 * amp * std::sin(2.0 * w * static_cast<double>(t) + psi);
          seq.data[static_cast<size_t>(t * K + 3 * j + c)] = static_cast<float>(v);
        }
      }
    }
    set.sequences.push_back(std::move(seq));
  }
  return set;
}

std::vector<motion::Vec3> synthetic_positions(const float* model_frame) {
  const auto& skel = synthetic_skeleton();
  const auto& used = synthetic_used_joints();
  std::vector<double> rot(static_cast<size_t>(3 * skel.num_joints()), 0.0);
  for (size_t j = 0; j < used.size(); ++j)
    for (int c = 0; c < 3; ++c) rot[static_cast<size_t>(3 * used[j] + c)] = model_frame[3 * j + c];
  for (int c = 0; c < 3; ++c) rot[static_cast<size_t>(c)] = 0.0;  // root rotation zeroed (docs/protocols.md §3b)
  return motion::fk_expmap(skel, rot.data());
}

}  // namespace rc::train
