// `reschunk render`: a paper-style skeleton figure (Figures 3/4) of one srnn8 test window:
// observed frames, then ground truth (green) and prediction (red) every N ms up to 1000 ms.
//   reschunk render --dataset h36m --data DIR --action walking --sequence 0 --model zero-velocity
//                   --out fig.svg [--every-ms 160] [--observed 3]
//   reschunk render --bvh FILE [--model M] --out fig.svg [--every-ms 160] [--observed 3]
//     the user's own clip: its last frames, and with --model the predicted second after its last
//     frame (the top row then holds the last observed pose: there is no ground truth after a clip).
// The output's name picks the format: .svg a still figure, .html an animated page playing every
// frame (viz/skeleton_animation.hpp); anything else is refused before any work. Written atomically.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "app/clip_forecast.hpp"
#include "app/commands.hpp"
#include "app/flags.hpp"
#include "app/forecast_figure.hpp"
#include "core/error.hpp"
#include "core/quote.hpp"
#include "eval/evaluator.hpp"
#include "eval/predictor_factory.hpp"
#include "io/atomic_file.hpp"
#include "motion/clip.hpp"
#include "motion/fk.hpp"
#include "motion/skeleton.hpp"
#include "viz/skeleton_animation.hpp"
#include "viz/skeleton_figure.hpp"
#include "viz/srnn8_figure.hpp"

namespace rc::app {

namespace {

std::string render_bvh(const std::string& path, const std::string& model_spec, int every_ms, int observed, FigureFormat format) {
  if (every_ms < 40 || every_ms > 1000 || every_ms % 40 != 0)
    fail("render: --every-ms must be a multiple of 40 between 40 and 1000, got " + std::to_string(every_ms));
  if (observed < 0 || observed > 12) fail("render: --observed must be 0..12, got " + std::to_string(observed));
  std::string note;
  const motion::Clip clip = motion::load_clip(path, motion::ClipFormat::Bvh, &note);
  if (!note.empty()) std::cerr << "render: " << note << "\n";
  if (clip.frames == 0) fail("render: " + core::shown_path(path) + " has no frames to draw");
  viz::FigureOptions options;
  std::vector<viz::FigureColumn> columns;
  const std::string file = std::filesystem::path(path).filename().string();
  const bool html = format == FigureFormat::Html;
  if (model_spec.empty()) {  // the clip alone: one row of its last frames, every_ms apart (nearest frame); the page plays it all
    const std::string rate = std::to_string(clip.frames) + " frames at " + viz::rate_text(clip.fps) + " Hz";
    if (html) {
      viz::Animation a;
      a.title = file + " (" + rate + ")";
      a.fps = clip.fps;
      a.zero_frame = 0;
      a.observed_label = "the clip";
      for (int64_t f = 0; f < clip.frames; ++f) a.observed.push_back(clip_pose(clip, f));
      return viz::render_animation_html(clip.skeleton, a);
    }
    for (int m = std::max(observed, 1) - 1; m >= 0; --m) {
      const int64_t back = static_cast<int64_t>(std::llround(m * every_ms * clip.fps / 1000.0));
      if (back >= clip.frames) continue;
      viz::FigureColumn c;
      c.observed = true;
      c.ground_truth = clip_pose(clip, clip.frames - 1 - back);
      c.label = ms_label(-m * every_ms);
      columns.push_back(std::move(c));
    }
    options.title = file + ": the last frames of the clip (" + rate + ")";
    options.truth_label = "the clip, 0 ms = its last frame";
    return svg_document(viz::render_sequences(clip.skeleton, columns, options));
  }
  motion::DatasetId dataset = motion::DatasetId::h36m;
  if (clip.skeleton.names == motion::h36m_skeleton().names) dataset = motion::DatasetId::h36m;
  else if (clip.skeleton.names == motion::cmu_skeleton().names) dataset = motion::DatasetId::cmu;
  else
    fail("render: " + core::shown_path(path) + ": the clip's skeleton (" + std::to_string(clip.num_joints()) + " joints, first " +
         core::quote_untrusted(clip.skeleton.names[0]) + ") is neither the H3.6M (32 joints) nor the CMU (38 joints) skeleton a model "
         "predicts; --model needs a BVH with one of those skeletons' joint names in order (as `reschunk convert` writes from expmap "
         "text); without --model the clip itself is drawn");
  const ModelSkeleton target = model_skeleton(dataset == motion::DatasetId::h36m ? 21 : 24, model_spec);
  auto predictor = eval::make_predictor(model_spec, dataset);
  const int64_t n_obs = predictor->observed_frames() > 0 ? predictor->observed_frames() : 25;
  const ClipForecast fc = forecast_clip(*predictor, clip, target, n_obs, 25, path);
  const std::string title = file + ": the second after the clip, " + predictor->name().substr(0, predictor->name().find(" ["));
  if (html) return forecast_figure(fc, nullptr, title, format);
  const int64_t step = every_ms / 40;
  for (int m = observed - 1; m >= 0; --m) {
    const int64_t f = fc.observed.frames - 1 - m * step;
    if (f < 0) continue;
    viz::FigureColumn c;
    c.observed = true;
    c.ground_truth = clip_pose(fc.observed, f);
    c.label = ms_label(-m * every_ms);
    columns.push_back(std::move(c));
  }
  const viz::Pose held = clip_pose(fc.observed, fc.observed.frames - 1);
  for (int ms = every_ms; ms <= 1000; ms += every_ms) {
    viz::FigureColumn c;
    c.ground_truth = held;
    c.prediction = clip_pose(fc.predicted, ms / 40 - 1);
    c.label = std::to_string(ms) + " ms";
    columns.push_back(std::move(c));
  }
  options.truth_label = "last observed frame (no ground truth after the clip)";
  options.title = title;
  return svg_document(viz::render_sequences(clip.skeleton, columns, options));
}

}  // namespace

int cmd_render(const Args& args) {
  Flags flags("reschunk render");
  flags.add("bvh", "draw this BVH clip (its last frames; with --model also the predicted second after it) instead of a test window");
  flags.add("dataset", "h36m or cmu", "h36m");
  flags.add("data", "data folder: the unpacked root (holding h36m/ and cmu/) or the dataset folder itself");
  flags.add("action", "action name", "walking");
  flags.add("sequence", "srnn8 test sequence 0..7 (draw order)", "0");
  flags.add("model", "zero-velocity, a checkpoint FILE[:deterministic|:seed=N] or a weights blob M.rcb (docs/training.md); default zero-velocity, "
            "or none with --bvh", "");
  flags.add("every-ms", "spacing of the shown frames (multiple of 40)", "160");
  flags.add("observed", "observed frames shown before the prediction", "3");
  flags.add_output("out", "output file: .svg (still figure) or .html (animated page playing every frame)");
  add_thread_flag(flags);
  if (!flags.parse(args)) return 0;
  const std::string out = flags.str("out");
  const FigureFormat format = figure_format(out, "--out");
  if (flags.has("bvh")) {
    const std::string doc = render_bvh(flags.str("bvh"), flags.str("model"), static_cast<int>(flags.integer("every-ms", 1, 1 << 20)),
                                       static_cast<int>(flags.integer("observed", 0, 1 << 20)), format);
    io::write_file_atomic(out, doc);
    std::cout << "wrote " << out << "\n";
    return 0;
  }

  viz::Srnn8FigureSpec spec;
  spec.dataset = motion::parse_dataset(flags.str("dataset"), "--dataset");
  spec.data_dir = eval::resolve_data_dir(flags.str("data"), spec.dataset);
  spec.action = flags.str("action");
  spec.sequence = static_cast<int>(flags.integer("sequence", 0, 1 << 20));
  spec.every_ms = static_cast<int>(flags.integer("every-ms", 1, 1 << 20));
  spec.observed_columns = static_cast<int>(flags.integer("observed", 0, 1 << 20));
  const std::string model = flags.str("model").empty() ? std::string("zero-velocity") : flags.str("model");
  auto predictor = eval::make_predictor(model, spec.dataset);
  const std::string doc = viz::render_srnn8_figure(spec, *predictor, format == FigureFormat::Html);
  io::write_file_atomic(out, format == FigureFormat::Html ? doc : svg_document(doc));
  std::cout << "wrote " << out << "\n";
  return 0;
}

}  // namespace rc::app
