// One clip in, the second after it out: the glue `reschunk predict` and `reschunk render --bvh`
// share (docs/training.md "predict"). The predictor observes the clip's LAST second at 25 Hz
// (at 50 Hz clip frames N-49, N-47, ..., N-1; at 25 Hz frames N-25 .. N-1) and predicts 25
// frames at 25 Hz, the first 40 ms after the clip's last frame. Values it does not produce (root
// position, joints it does not model) are copied from the clip's last frame, as the evaluator does.
#pragma once

#include <string>
#include <vector>

#include "eval/predictor.hpp"
#include "motion/clip.hpp"

namespace rc::app {

// The skeleton a model of `num_joints` modelled joints predicts: H3.6M (21), CMU (24), synthetic (11).
struct ModelSkeleton {
  std::string name;
  const motion::Skeleton* skeleton = nullptr;
  const std::vector<int>* used = nullptr;  // the modelled joints, indices into skeleton
};
ModelSkeleton model_skeleton(int num_joints, const std::string& model_name);

// rc::Error unless the clip has exactly that skeleton's joint names in order. The message names
// both skeletons and what a BVH input would need.
void require_skeleton(const motion::Clip& clip, const ModelSkeleton& target, const std::string& clip_path,
                      const std::string& model_name);

struct ClipForecast {
  motion::Clip observed;   // the observed second at 25 Hz: every joint, the frames the model read
  motion::Clip predicted;  // the predicted second at 25 Hz
};

// clip.fps must be 25 or 50 and the clip at least one observed second long (rc::Error naming
// clip_path otherwise). `observed_frames` is how many 25 Hz frames the predictor reads.
ClipForecast forecast_clip(eval::Predictor& predictor, const motion::Clip& clip, const ModelSkeleton& target,
                           int64_t observed_frames, int64_t future_frames, const std::string& clip_path);

// observed followed by predicted (same skeleton, 25 Hz): what `predict --out X.bvh` writes.
motion::Clip join_clips(const motion::Clip& first, const motion::Clip& second);

// `predict --hold-out`: the clip's last `future_frames` 25 Hz frames become the ground truth and
// the part before them the clip the model observes. At 50 Hz the last 2 x future_frames file frames
// are held out: with M = clip.frames - 2 future_frames, the observed part is frames 0 .. M-1 (its
// last second ends on frame M-1) and truth frame k is file frame M-1 + 2 (k + 1); at 25 Hz frame
// M-1 + k + 1. rc::Error naming clip_path if too little is left to observe `observed_frames`.
struct HeldOutSplit {
  motion::Clip observed_part;  // the clip without its held-out end (input fps)
  motion::Clip truth;          // future_frames frames at 25 Hz, every joint
  int64_t last_observed = 0;   // 0-based file frame of the last observed frame (M - 1)
};
HeldOutSplit split_held_out(const motion::Clip& clip, int64_t observed_frames, int64_t future_frames, const std::string& clip_path);

// Mean 3D joint position error (mpjpe, docs/protocols.md §3b / 4: all joints of the clip's skeleton, root
// position and orientation zeroed, FK on the clip's skeleton) of each predicted frame against the
// truth frame, in the skeleton's units (mm for the H3.6M and CMU skeletons of expmap text).
std::vector<double> mpjpe_per_frame(const motion::Clip& truth, const motion::Clip& predicted);

}  // namespace rc::app
