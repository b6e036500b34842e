// `reschunk predict`: one clip in, the next second of motion out (docs/training.md "predict").
// Convention: the model observes the LAST second of the clip at 25 Hz: at 50 Hz that is clip
// frames N-49, N-47, ..., N-1 (every second frame, ending on the last one), at 25 Hz frames
// N-25 .. N-1. It predicts 25 frames at 25 Hz, the first 40 ms after the clip's last frame.
// Output frames (25 Hz): the used joints from the prediction, every other value (root position,
// joints the model does not predict) copied from the clip's last frame, as the evaluator does.
// Input: expmap text (.txt, 50 Hz unless --fps), BVH (its Frame Time), CSV (.csv, 50 Hz unless
// --fps); output: expmap text for .txt, BVH for .bvh (the observed second at 25 Hz, then the
// predicted second, with the input's skeleton: the transition is visible in a viewer), else CSV;
// no --out = CSV on stdout. The forecast itself is app/clip_forecast.hpp.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/clip_forecast.hpp"
#include "app/commands.hpp"
#include "app/flags.hpp"
#include "core/error.hpp"
#include "core/quote.hpp"
#include "motion/bvh_writer.hpp"
#include "motion/clip.hpp"
#include "motion/dataset.hpp"
#include "run/checkpoint.hpp"
#include "eval/checkpoint_predictor.hpp"
#include "train/synthetic_motion.hpp"

namespace rc::app {

namespace {

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

}  // namespace

int cmd_predict(const Args& args) {
  Flags flags("reschunk predict");
  flags.add("checkpoint", "a checkpoint from reschunk train or reschunk import");
  flags.add("input", "the observed clip: expmap text (.txt), BVH (.bvh) or CSV (.csv)");
  flags.add("out", "output file: .bvh = BVH (observed + predicted second), .txt = expmap text, anything else CSV (default: CSV on stdout)", "");
  flags.add("fps", "frame rate of a .txt / .csv input (25 or 50; BVH files carry their own)", "50");
  flags.add("threads", "worker threads (default RESCHUNK_THREADS or all cores)");
  flags.add_bool("deterministic", "skip the encoder / Gumbel noise / grouping (same pred_1, faster)");
  if (!flags.parse(args)) return 0;
  apply_thread_flag(flags);
  const std::string ckpt_path = flags.str("checkpoint"), in_path = flags.str("input");
  eval::CheckpointPredictor model(io::read_checkpoint_file(ckpt_path),
                                   flags.flag("deterministic") ? eval::NoisePath::Deterministic : eval::NoisePath::SeededGumbel);
  const model::Config& mc = model.config();
  const ModelSkeleton target = model_skeleton(mc.num_joints, ckpt_path);

  std::string note;
  motion::Clip clip = motion::load_clip(in_path, motion::ClipFormat::Auto, &note);
  if (!note.empty()) std::cerr << "predict: " << note << "\n";
  const std::string ext = std::filesystem::path(in_path).extension().string();
  if (ext != ".bvh") clip.fps = flags.number("fps");
  require_skeleton(clip, target, in_path, ckpt_path);
  const ClipForecast fc = forecast_clip(model, clip, target, mc.t_in, mc.t_out, in_path);
  const motion::Clip& out = fc.predicted;
  const std::string out_path = flags.str("out");
  std::cerr << "predict: observed the last second of " << core::shown_path(in_path) << " (" << clip.frames << " frames at " << clip.fps
            << " Hz), predicted " << mc.t_out << " frames at 25 Hz; " << model.inference_note() << "\n";
  if (out_path.empty()) {
    std::cout << motion::format_csv_motion(motion::clip_to_csv(out));
  } else if (lower_extension(out_path) == ".bvh") {
    const motion::Clip both = join_clips(fc.observed, fc.predicted);
    motion::write_bvh(out_path, motion::bvh_from_clip(both, out_path));
    std::cerr << "wrote " << core::shown_path(out_path) << " (BVH, 25 Hz, " << both.frames << " frames): frames 1-" << fc.observed.frames
              << " are the observed last second of " << in_path << ", frame " << fc.observed.frames + 1 << " (t = "
              << static_cast<double>(fc.observed.frames) / 25.0 << " s; 1-based, as viewers count) is the first predicted frame\n";
  } else if (lower_extension(out_path) == ".txt") {
    motion::write_expmap_text(out_path, motion::clip_to_expmap(out));
    std::cerr << "wrote " << core::shown_path(out_path) << " (expmap text, 25 Hz)\n";
  } else {
    motion::write_csv_motion(out_path, motion::clip_to_csv(out));
    std::cerr << "wrote " << core::shown_path(out_path) << " (CSV, 25 Hz)\n";
  }
  return 0;
}

}  // namespace rc::app
