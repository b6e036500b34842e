// `reschunk predict`: one clip in, the next second of motion out (docs/training.md "predict").
// Convention: the model observes the LAST second of the clip at 25 Hz: at 50 Hz that is clip
// frames N-49, N-47, ..., N-1 (every second frame, ending on the last one), at 25 Hz frames
// N-25 .. N-1. It predicts 25 frames at 25 Hz, the first 40 ms after the clip's last frame.
// Output frames (25 Hz): the used joints from the prediction, every other value (root position,
// joints the model does not predict) copied from the clip's last frame, as the evaluator does.
// Input: expmap text (.txt, 50 Hz unless --fps), BVH (its Frame Time), CSV (.csv, 50 Hz unless
// --fps); output: expmap text for .txt, else CSV (no BVH writer); no --out = CSV on stdout.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/commands.hpp"
#include "app/flags.hpp"
#include "core/error.hpp"
#include "motion/clip.hpp"
#include "motion/dataset.hpp"
#include "run/checkpoint.hpp"
#include "eval/checkpoint_predictor.hpp"
#include "train/synthetic_motion.hpp"

namespace rc::app {

namespace {

struct Target {
  std::string name;
  const motion::Skeleton* skeleton;
  const std::vector<int>* used;
};

Target target_for(int num_joints, const std::string& ckpt) {
  if (num_joints == 21) return {"H3.6M", &motion::h36m_skeleton(), &motion::h36m_used_joints()};
  if (num_joints == 24) return {"CMU", &motion::cmu_skeleton(), &motion::cmu_used_joints()};
  if (num_joints == 11) return {"synthetic", &train::synthetic_skeleton(), &train::synthetic_used_joints()};
  fail(ckpt + ": a model of " + std::to_string(num_joints) + " joints fits none of the known skeletons (21 H3.6M, 24 CMU, 11 synthetic)");
}

}  // namespace

int cmd_predict(const Args& args) {
  Flags flags("reschunk predict");
  flags.add("checkpoint", "a checkpoint from reschunk train or reschunk import");
  flags.add("input", "the observed clip: expmap text (.txt), BVH (.bvh) or CSV (.csv)");
  flags.add("out", "output file: .txt = expmap text, anything else CSV (default: CSV on stdout)", "");
  flags.add("fps", "frame rate of a .txt / .csv input (25 or 50; BVH files carry their own)", "50");
  flags.add("threads", "worker threads (default RESCHUNK_THREADS or all cores)");
  flags.add_bool("deterministic", "skip the encoder / Gumbel noise / grouping (same pred_1, faster)");
  if (!flags.parse(args)) return 0;
  apply_thread_flag(flags);
  const std::string ckpt_path = flags.str("checkpoint"), in_path = flags.str("input");
  eval::CheckpointPredictor model(io::read_checkpoint_file(ckpt_path),
                                   flags.flag("deterministic") ? eval::NoisePath::Deterministic : eval::NoisePath::SeededGumbel);
  const model::Config& mc = model.config();
  const Target target = target_for(mc.num_joints, ckpt_path);

  motion::Clip clip = motion::load_clip(in_path);
  const std::string ext = std::filesystem::path(in_path).extension().string();
  if (ext != ".bvh") clip.fps = flags.number("fps");
  if (clip.skeleton.names != target.skeleton->names)
    fail(in_path + ": the clip's skeleton (" + std::to_string(clip.num_joints()) + " joints" +
         (clip.num_joints() > 0 ? ", first '" + clip.skeleton.names[0] + "'" : std::string()) + ") is not the " + target.name +
         " skeleton (" + std::to_string(target.skeleton->num_joints()) + " joints) the model " + ckpt_path + " was trained on");
  int64_t step = 0;
  if (std::abs(clip.fps - 50.0) < 1e-6) step = 2;
  else if (std::abs(clip.fps - 25.0) < 1e-6) step = 1;
  else fail(in_path + ": frame rate " + std::to_string(clip.fps) + " Hz; the model needs 25 or 50 Hz input");
  const int64_t need = static_cast<int64_t>(mc.t_in) * step - (step - 1);
  if (clip.frames < need)
    fail(in_path + ": " + std::to_string(clip.frames) + " frames at " + std::to_string(static_cast<int>(clip.fps)) +
         " Hz; the model observes one second (" + std::to_string(mc.t_in) + " frames at 25 Hz) and needs at least " +
         std::to_string(need) + " frames");

  // Observed [1, K, t_in]: the last second, ending on the clip's last frame.
  const int64_t K = mc.nodes(), T = mc.t_in;
  core::Tensor x({1, K, T});
  for (int64_t t = 0; t < T; ++t) {
    const int64_t f = clip.frames - 1 - (T - 1 - t) * step;
    for (size_t j = 0; j < target.used->size(); ++j) {
      const motion::Vec3& r = clip.rotation(f, (*target.used)[j]);
      for (int c = 0; c < 3; ++c) x[(static_cast<int64_t>(3 * j) + c) * T + t] = static_cast<float>(r[static_cast<size_t>(c)]);
    }
  }
  const core::Tensor pred = model.predict(x, mc.t_out);  // [1, K, t_out]

  motion::Clip out = clip;
  out.fps = 25.0;
  out.frames = mc.t_out;
  const int nj = clip.num_joints();
  const motion::Vec3 root = clip.root_position.empty() ? motion::Vec3{0, 0, 0} : clip.root_position.back();
  out.root_position.assign(static_cast<size_t>(mc.t_out), root);
  out.rotations.clear();
  for (int64_t t = 0; t < mc.t_out; ++t) {
    for (int j = 0; j < nj; ++j) out.rotations.push_back(clip.rotation(clip.frames - 1, j));
    for (size_t j = 0; j < target.used->size(); ++j) {
      motion::Vec3& r = out.rotations[static_cast<size_t>(t * nj + (*target.used)[j])];
      for (int c = 0; c < 3; ++c) r[static_cast<size_t>(c)] = pred[(static_cast<int64_t>(3 * j) + c) * mc.t_out + t];
    }
  }
  const std::string out_path = flags.str("out");
  std::cerr << "predict: observed the last second of " << in_path << " (" << clip.frames << " frames at " << clip.fps
            << " Hz), predicted " << mc.t_out << " frames at 25 Hz; " << model.inference_note() << "\n";
  if (out_path.empty()) {
    std::cout << motion::format_csv_motion(motion::clip_to_csv(out));
  } else if (std::filesystem::path(out_path).extension() == ".txt") {
    motion::write_expmap_text(out_path, motion::clip_to_expmap(out));
    std::cerr << "wrote " << out_path << " (expmap text, 25 Hz)\n";
  } else {
    motion::write_csv_motion(out_path, motion::clip_to_csv(out));
    std::cerr << "wrote " << out_path << " (CSV, 25 Hz)\n";
  }
  return 0;
}

}  // namespace rc::app
