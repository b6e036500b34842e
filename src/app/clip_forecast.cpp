// forecast_clip and its skeleton checks (see clip_forecast.hpp).
#include "app/clip_forecast.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/quote.hpp"
#include "eval/metrics.hpp"
#include "motion/skeleton.hpp"
#include "train/synthetic_motion.hpp"

namespace rc::app {

ModelSkeleton model_skeleton(int num_joints, const std::string& model_name) {
  if (num_joints == 21) return {"H3.6M", &motion::h36m_skeleton(), &motion::h36m_used_joints()};
  if (num_joints == 24) return {"CMU", &motion::cmu_skeleton(), &motion::cmu_used_joints()};
  if (num_joints == 11) return {"synthetic", &train::synthetic_skeleton(), &train::synthetic_used_joints()};
  fail(core::shown_path(model_name) + ": a model of " + std::to_string(num_joints) +
       " joints fits none of the known skeletons (21 H3.6M, 24 CMU, 11 synthetic)");
}

void require_skeleton(const motion::Clip& clip, const ModelSkeleton& target, const std::string& clip_path,
                      const std::string& model_name) {
  if (clip.skeleton.names == target.skeleton->names) return;
  const motion::Skeleton& t = *target.skeleton;
  std::string what = "the clip's skeleton (" + std::to_string(clip.num_joints()) + " joints";
  if (clip.num_joints() > 0) what += ", first " + core::quote_untrusted(clip.skeleton.names[0]);
  // The first place the names differ says most about what is wrong.
  size_t k = 0;
  while (k < clip.skeleton.names.size() && k < t.names.size() && clip.skeleton.names[k] == t.names[k]) ++k;
  if (k < clip.skeleton.names.size() && k < t.names.size())
    what += "; joint " + std::to_string(k) + " is " + core::quote_untrusted(clip.skeleton.names[k]) + " where " + target.name +
            " has " + core::quote_untrusted(t.names[k]);
  fail(core::shown_path(clip_path) + ": " + what + ") is not the " + target.name + " skeleton (" + std::to_string(t.num_joints()) + " joints, " +
       core::quote_untrusted(t.names[0]) + " to " + core::quote_untrusted(t.names.back()) + ") the model " + core::shown_path(model_name) +
       " was trained on; it needs a clip of that skeleton: its " + std::to_string(t.num_joints()) +
       " joint names in order (expmap text of " + std::to_string(3 + 3 * t.num_joints()) +
       " values, or a BVH such as `reschunk convert` writes from one), or a model trained on this skeleton");
}

ClipForecast forecast_clip(eval::Predictor& predictor, const motion::Clip& clip, const ModelSkeleton& target,
                           int64_t observed_frames, int64_t future_frames, const std::string& clip_path) {
  int64_t step = 0;
  if (std::abs(clip.fps - 50.0) < 1e-6) step = 2;
  else if (std::abs(clip.fps - 25.0) < 1e-6) step = 1;
  else fail(core::shown_path(clip_path) + ": frame rate " + std::to_string(clip.fps) + " Hz; the model needs 25 or 50 Hz input");
  const int64_t T = observed_frames;
  const int64_t need = T * step - (step - 1);
  if (clip.frames < need)
    fail(core::shown_path(clip_path) + ": " + std::to_string(clip.frames) + " frames at " + std::to_string(static_cast<int>(clip.fps)) +
         " Hz; the model observes one second (" + std::to_string(T) + " frames at 25 Hz) and needs at least " +
         std::to_string(need) + " frames");
  const std::vector<int>& used = *target.used;
  const int nj = clip.num_joints();
  const bool full = predictor.input() == eval::PredictorInput::full_frames;
  const int64_t C = full ? 3 + 3 * static_cast<int64_t>(nj) : 3 * static_cast<int64_t>(used.size());

  ClipForecast out;
  out.observed = clip;
  out.observed.fps = 25.0;
  out.observed.frames = T;
  out.observed.root_position.clear();
  out.observed.rotations.clear();
  // Observed [1, C, T]: the last second, ending on the clip's last frame.
  core::Tensor x({1, C, T});
  for (int64_t t = 0; t < T; ++t) {
    const int64_t f = clip.frames - 1 - (T - 1 - t) * step;
    out.observed.root_position.push_back(clip.root_position[static_cast<size_t>(f)]);
    for (int j = 0; j < nj; ++j) out.observed.rotations.push_back(clip.rotation(f, j));
    if (full) {
      for (int c = 0; c < 3; ++c) x[c * T + t] = static_cast<float>(clip.root_position[static_cast<size_t>(f)][static_cast<size_t>(c)]);
      for (int j = 0; j < nj; ++j)
        for (int c = 0; c < 3; ++c)
          x[(3 + 3 * static_cast<int64_t>(j) + c) * T + t] = static_cast<float>(clip.rotation(f, j)[static_cast<size_t>(c)]);
    } else {
      for (size_t j = 0; j < used.size(); ++j) {
        const motion::Vec3& r = clip.rotation(f, used[j]);
        for (int c = 0; c < 3; ++c) x[(static_cast<int64_t>(3 * j) + c) * T + t] = static_cast<float>(r[static_cast<size_t>(c)]);
      }
    }
  }
  const core::Tensor pred = predictor.predict(x, future_frames);  // [1, C, future]
  if (pred.numel() != C * future_frames)
    fail(predictor.name() + ": returned " + std::to_string(pred.numel()) + " values, expected " + std::to_string(C * future_frames));
  // The clip's values are finite (its reader checks), so a non-finite prediction comes from the
  // model (NaN / inf weights, or weights so large that float32 overflows), unless an observed value
  // is itself beyond float32's range (the data).
  for (int64_t i = 0; i < pred.numel(); ++i) {
    if (std::isfinite(pred[i])) continue;
    for (int64_t k = 0; k < x.numel(); ++k)
      if (!std::isfinite(x[k]))
        fail(core::shown_path(clip_path) + ": observed value " + std::to_string(k / T) + " of frame " + std::to_string(k % T) +
             " of the model's input is beyond float32's range (the model computes in float32); the data, not the model, is the cause");
    fail(predictor.name() + ": the prediction (value " + std::to_string(i / future_frames) + " of predicted frame " +
         std::to_string(i % future_frames) + ") is not finite for finite input: the model's weights hold NaN, inf or values that "
         "overflow float32; the model, not the clip " + core::shown_path(clip_path) + ", is the cause");
  }

  motion::Clip& p = out.predicted;
  p = clip;
  p.fps = 25.0;
  p.frames = future_frames;
  const motion::Vec3 root = clip.root_position.empty() ? motion::Vec3{0, 0, 0} : clip.root_position.back();
  p.root_position.assign(static_cast<size_t>(future_frames), root);
  p.rotations.clear();
  const int64_t F = future_frames;
  for (int64_t t = 0; t < F; ++t) {
    for (int j = 0; j < nj; ++j) p.rotations.push_back(clip.rotation(clip.frames - 1, j));
    if (full) {
      for (int j = 0; j < nj; ++j)
        for (int c = 0; c < 3; ++c)
          p.rotations[static_cast<size_t>(t * nj + j)][static_cast<size_t>(c)] = pred[(3 + 3 * static_cast<int64_t>(j) + c) * F + t];
    } else {
      for (size_t j = 0; j < used.size(); ++j) {
        motion::Vec3& r = p.rotations[static_cast<size_t>(t * nj + used[j])];
        for (int c = 0; c < 3; ++c) r[static_cast<size_t>(c)] = pred[(static_cast<int64_t>(3 * j) + c) * F + t];
      }
    }
  }
  return out;
}

motion::Clip join_clips(const motion::Clip& first, const motion::Clip& second) {
  RC_ASSERT(first.skeleton.names == second.skeleton.names && first.fps == second.fps, "join_clips: different clips");
  motion::Clip c = first;
  c.frames = first.frames + second.frames;
  c.root_position.insert(c.root_position.end(), second.root_position.begin(), second.root_position.end());
  c.rotations.insert(c.rotations.end(), second.rotations.begin(), second.rotations.end());
  return c;
}

HeldOutSplit split_held_out(const motion::Clip& clip, int64_t observed_frames, int64_t future_frames, const std::string& clip_path) {
  int64_t step = 0;
  if (std::abs(clip.fps - 50.0) < 1e-6) step = 2;
  else if (std::abs(clip.fps - 25.0) < 1e-6) step = 1;
  else fail(core::shown_path(clip_path) + ": frame rate " + std::to_string(clip.fps) + " Hz; the model needs 25 or 50 Hz input");
  const int64_t held = future_frames * step, need = observed_frames * step - (step - 1);
  if (clip.frames < held + need)
    fail(core::shown_path(clip_path) + ": " + std::to_string(clip.frames) + " frames at " + std::to_string(static_cast<int>(clip.fps)) +
         " Hz; --hold-out keeps the last " + std::to_string(held) + " frames as ground truth and the model observes the " +
         std::to_string(need) + " frames before them: at least " + std::to_string(held + need) + " frames are needed");
  const int64_t M = clip.frames - held;
  const size_t nj = static_cast<size_t>(clip.num_joints());
  HeldOutSplit s;
  s.last_observed = M - 1;
  s.observed_part = clip;
  s.observed_part.frames = M;
  s.observed_part.root_position.resize(static_cast<size_t>(M));
  s.observed_part.rotations.resize(static_cast<size_t>(M) * nj);
  s.truth = clip;
  s.truth.fps = 25.0;
  s.truth.frames = future_frames;
  s.truth.root_position.clear();
  s.truth.rotations.clear();
  for (int64_t k = 0; k < future_frames; ++k) {
    const int64_t f = M - 1 + step * (k + 1);
    s.truth.root_position.push_back(clip.root_position[static_cast<size_t>(f)]);
    for (size_t j = 0; j < nj; ++j) s.truth.rotations.push_back(clip.rotation(f, static_cast<int>(j)));
  }
  return s;
}

std::vector<double> mpjpe_per_frame(const motion::Clip& truth, const motion::Clip& predicted) {
  RC_ASSERT(truth.skeleton.names == predicted.skeleton.names && truth.frames == predicted.frames, "mpjpe_per_frame: different clips");
  const int nj = truth.num_joints();
  auto full_frame = [nj](const motion::Clip& c, int64_t f) {  // root position, then one expmap per joint
    std::vector<double> v(3 + 3 * static_cast<size_t>(nj));
    for (int a = 0; a < 3; ++a) v[static_cast<size_t>(a)] = c.root_position[static_cast<size_t>(f)][static_cast<size_t>(a)];
    for (int j = 0; j < nj; ++j)
      for (int a = 0; a < 3; ++a) v[static_cast<size_t>(3 + 3 * j + a)] = c.rotation(f, j)[static_cast<size_t>(a)];
    return v;
  };
  std::vector<double> e;
  for (int64_t f = 0; f < truth.frames; ++f) {
    const std::vector<double> g = full_frame(truth, f), p = full_frame(predicted, f);
    e.push_back(eval::mean_joint_distance(eval::positions_root_zeroed(truth.skeleton, g.data()),
                                          eval::positions_root_zeroed(truth.skeleton, p.data())));
  }
  return e;
}

}  // namespace rc::app
