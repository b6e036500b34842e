// A built-in, procedurally generated motion set for the demo and for tests that must not need
// data files: a 16-joint stick figure (11 rotating joints + 5 end sites, offsets in mm) whose
// joints swing with smooth periodic rotations. Each sequence draws its own base frequency
// (0.6-1.5 Hz), per-channel amplitudes, phases, a second harmonic and a rest pose, with
// left/right limbs in anti-phase like a gait; different seeds give unseen motions.
// Output is a motion::MotionSet at 25 Hz in the model layout (channel k = 3 j + c of rotating
// joint j). Not a model of real human motion; no root translation.
#pragma once

#include <cstdint>
#include <vector>

#include "motion/dataset.hpp"
#include "motion/skeleton.hpp"

namespace rc::train {

// 16 joints: hips, spine, neck, head_end, l/r shoulder, elbow, hand_end, l/r hip, knee, foot_end.
const motion::Skeleton& synthetic_skeleton();
// The 11 joints that carry rotations (all but the end sites); model joint j = skeleton joint used[j].
const std::vector<int>& synthetic_used_joints();

struct SyntheticOptions {
  int sequences = 32;
  int64_t frames = 150;   // per sequence, 25 Hz (6 s)
  uint64_t seed = 1;
};

// Sequences named "synthetic/<seed>_<i>", action "synthetic". Same options -> same numbers.
motion::MotionSet make_synthetic_motion(const SyntheticOptions& options);

// Joint positions (mm) of one model-layout frame (3 * 11 values), root rotation zeroed as the
// evaluation protocols do; 16 positions, FK of motion/fk.hpp on synthetic_skeleton().
std::vector<motion::Vec3> synthetic_positions(const float* model_frame);

}  // namespace rc::train
