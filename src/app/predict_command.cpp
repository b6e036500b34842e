// `reschunk predict`: one clip in, the next second of motion out (docs/training.md "predict").
// Convention: the model observes the LAST second of the clip at 25 Hz: at 50 Hz that is clip
// frames N-49, N-47, ..., N-1 (every second frame, ending on the last one), at 25 Hz frames
// N-25 .. N-1. It predicts 25 frames at 25 Hz, the first 40 ms after the clip's last frame.
// Output frames (25 Hz): the used joints from the prediction, every other value (root position,
// joints the model does not predict) copied from the clip's last frame, as the evaluator does.
// Input: expmap text (.txt, 50 Hz unless --fps), BVH (its Frame Time), CSV (.csv, 50 Hz unless
// --fps); output: expmap text for .txt, BVH for .bvh (the observed second at 25 Hz, then the
// predicted second, with the input's skeleton: the transition is visible in a viewer), CSV for
// .csv and standard output, another extension refused (app/motion_output.hpp);
// no --out = CSV on stdout. The model: a checkpoint (the full model) or a weights blob (.rcb, run
// by the inference core). --hold-out keeps the clip's last second as ground truth and prints the
// mpjpe of the prediction against it (and of zero velocity); --figure draws the stick figures
// (.svg still, .html animated).
// The forecast itself is app/clip_forecast.hpp, the figure app/forecast_figure.hpp.
#include <cmath>
#include <filesystem>
#include <iostream>

#include "app/clip_forecast.hpp"
#include "app/forecast_figure.hpp"
#include "app/commands.hpp"
#include "app/flags.hpp"
#include "app/motion_output.hpp"
#include "core/error.hpp"
#include "core/file_extension.hpp"
#include "core/number_text.hpp"
#include "core/quote.hpp"
#include "motion/bvh_writer.hpp"
#include "motion/clip.hpp"
#include "motion/dataset.hpp"
#include "eval/predictor_factory.hpp"
#include "io/atomic_file.hpp"

namespace rc::app {

namespace {

// The held-out second: the model's and zero velocity's mpjpe at the paper's horizons and over all
// predicted frames (stdout, one table).
void print_held_out_errors(const ClipForecast& fc, const motion::Clip& truth, const std::string& units) {
  motion::Clip zero = fc.predicted;  // zero velocity: every frame = the last observed one
  zero.rotations.clear();
  const int nj = truth.num_joints();
  for (int64_t t = 0; t < zero.frames; ++t)
    for (int j = 0; j < nj; ++j) zero.rotations.push_back(fc.observed.rotation(fc.observed.frames - 1, j));
  const std::vector<double> em = mpjpe_per_frame(truth, fc.predicted), ez = mpjpe_per_frame(truth, zero);
  const std::vector<int> horizons = {1, 3, 7, 9, 13, 24};
  std::string head = "| mpjpe (" + units + ") |", rule = "| --- |", rm = "| ResChunk |", rz = "| zero-velocity |";
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.
  auto cell = [](std::string& row, const std::string& text, const char* tail) {
    row += ' ';
    row += text;
    row += tail;
  };
  for (int k : horizons) {
    if (k >= static_cast<int>(em.size())) continue;
    cell(head, std::to_string((k + 1) * 40), " ms |");
    rule += " ---: |";
    cell(rm, core::fixed_text(em[static_cast<size_t>(k)], 1), " |");
    cell(rz, core::fixed_text(ez[static_cast<size_t>(k)], 1), " |");
  }
  cell(head, "mean of " + std::to_string(em.size()), " frames |");
  rule += " ---: |";
  cell(rm, core::fixed_text(mean(em), 1), " |");
  cell(rz, core::fixed_text(mean(ez), 1), " |");
  std::cout << "held-out second: mpjpe = mean over all " << nj << " joints of the 3D joint position error, root position and "
            << "orientation zeroed (the field's mpjpe_mm for these skeletons, docs/evaluation.md)\n";
  std::cout << head << "\n" << rule << "\n" << rm << "\n" << rz << "\n";
  const size_t last = em.size() - 1;
  std::cout << "predict held_out mpjpe_" << (units == "mm" ? "mm" : "units") << "_" << (last + 1) * 40 << "=" << core::fixed_text(em[last], 2)
            << " zero_velocity=" << core::fixed_text(ez[last], 2) << " mean_model=" << core::fixed_text(mean(em), 2) << " mean_zero_velocity=" << core::fixed_text(mean(ez), 2)
            << "\n";
}

}  // namespace

int cmd_predict(const Args& args) {
  Flags flags("reschunk predict");
  flags.add("checkpoint", "the model: a checkpoint from reschunk train / import, or a weights blob (.rcb, reschunk export --format blob; "
                          "run by the inference core)");
  flags.add("input", "the observed clip: expmap text (.txt), BVH (.bvh) or CSV (.csv)");
  flags.add_output("out", "output file: .bvh = BVH (observed + predicted second), .txt = expmap text, .csv = CSV, another extension "
                          "is refused (default: CSV on stdout, none with --hold-out)", "");
  flags.add("fps", "frame rate of a .txt / .csv input (25 or 50; BVH files carry their own; default: the rate a .txt or .csv "
                   "states in its '# frame rate' line, else 50)", "");
  flags.add_bool("hold-out", "keep the clip's last second as ground truth: observe the second before it, predict, and print the "
                             "mpjpe of the prediction and of zero velocity against the held-out second");
  flags.add_output("figure", "also write a figure: .svg = the last observed frames, then prediction vs ground truth (--hold-out) "
                      "or vs the last observed pose at 80 ... 1000 ms; .html = an animated page playing every frame", "");
  add_thread_flag(flags);
  flags.add_bool("deterministic", "checkpoint: skip the encoder / Gumbel noise / grouping (same pred_1, faster); a blob always runs "
                                  "the trunk only");
  if (!flags.parse(args)) return 0;
  const std::string ckpt_path = flags.str("checkpoint"), in_path = flags.str("input");
  const std::string out_path = flags.str("out"), figure_path = flags.str("figure");
  const MotionFormat out_format = out_path.empty() ? MotionFormat::csv : motion_output_format(out_path, "", false);
  const FigureFormat figure_kind = figure_path.empty() ? FigureFormat::Svg : figure_format(figure_path, "--figure");
  const eval::LoadedModel model =
      eval::load_model_file(ckpt_path, flags.flag("deterministic") ? eval::NoisePath::Deterministic : eval::NoisePath::SeededGumbel);
  const ModelSkeleton target = model_skeleton(model.joints, ckpt_path);

  std::string note;
  motion::Clip clip = motion::load_clip(in_path, motion::ClipFormat::Auto, &note);
  if (!note.empty()) std::cerr << "predict: " << note << "\n";
  if (!core::has_extension(in_path, ".bvh") && !flags.str("fps").empty()) motion::override_frame_rate(clip, flags.number("fps"), core::shown_path(in_path));
  require_skeleton(clip, target, in_path, ckpt_path);
  const bool hold_out = flags.flag("hold-out");
  HeldOutSplit split;
  if (hold_out) split = split_held_out(clip, model.t_in, model.t_out, in_path);
  const motion::Clip& observed_clip = hold_out ? split.observed_part : clip;
  const ClipForecast fc = forecast_clip(*model.predictor, observed_clip, target, model.t_in, model.t_out, in_path);
  const motion::Clip& out = fc.predicted;
  const int64_t step = std::abs(clip.fps - 50.0) < 1e-6 ? 2 : 1;
  const int64_t last = observed_clip.frames - 1, first = last - (model.t_in - 1) * step;
  std::cerr << "predict: observed " << (hold_out ? "the second before the held-out last second" : "the last second") << " of "
            << core::shown_path(in_path) << " (" << clip.frames << " frames at " << clip.fps << " Hz; frames " << first << "-" << last
            << ", 0-based, " << (step == 2 ? "every second frame" : "every frame") << "), predicted " << model.t_out
            << " frames at 25 Hz; " << model.note << "\n";
  if (hold_out) {
    std::cerr << "predict: ground truth = frames " << last + step << "-" << last + step * model.t_out << " of " << core::shown_path(in_path)
              << " (held out, every " << (step == 2 ? "second frame" : "frame") << ")\n";
    const bool field_skeleton = (clip.skeleton.names == motion::cmu_skeleton().names && clip.skeleton.offsets == motion::cmu_skeleton().offsets) ||
                                (clip.skeleton.names == motion::h36m_skeleton().names && clip.skeleton.offsets == motion::h36m_skeleton().offsets);
    print_held_out_errors(fc, split.truth, field_skeleton ? "mm" : "skeleton units");
  }
  if (!figure_path.empty()) {
    const std::string file = std::filesystem::path(in_path).filename().string();
    const std::string model_file = std::filesystem::path(ckpt_path).filename().string();
    const std::string title = file + (hold_out ? ": the held-out second after frame " + std::to_string(last) + ", ground truth vs "
                                               : ": the second after the clip, predicted by ") +
                              model_file + " (" + model.kind + ")";
    io::write_file_atomic(figure_path, forecast_figure(fc, hold_out ? &split.truth : nullptr, title, figure_kind));
    std::cerr << "wrote " << core::shown_path(figure_path) << " (figure)\n";
  }
  if (out_path.empty()) {
    if (!hold_out) std::cout << motion::format_csv_motion(motion::clip_to_csv(out));
  } else if (out_format == MotionFormat::bvh) {
    const motion::Clip both = join_clips(fc.observed, fc.predicted);
    motion::write_bvh(out_path, motion::bvh_from_clip(both, out_path));
    std::cerr << "wrote " << core::shown_path(out_path) << " (BVH, 25 Hz, " << both.frames << " frames): frames 1-" << fc.observed.frames
              << (hold_out ? " are the observed second (before the held-out one) of " : " are the observed last second of ") << in_path << ", frame " << fc.observed.frames + 1 << " (t = "
              << static_cast<double>(fc.observed.frames) / 25.0 << " s; 1-based, as viewers count) is the first predicted frame\n";
  } else if (out_format == MotionFormat::expmap) {
    motion::write_expmap_text(out_path, motion::clip_to_expmap(out));
    std::cerr << "wrote " << core::shown_path(out_path) << " (expmap text, 25 Hz)\n";
  } else {
    motion::write_csv_motion(out_path, motion::clip_to_csv(out));
    std::cerr << "wrote " << core::shown_path(out_path) << " (CSV, 25 Hz)\n";
  }
  return 0;
}

}  // namespace rc::app
