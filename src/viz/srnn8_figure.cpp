// srnn8 figures (see srnn8_figure.hpp).
#include "viz/srnn8_figure.hpp"

#include "core/error.hpp"
#include "eval/evaluator.hpp"
#include "eval/metrics.hpp"
#include "eval/protocol.hpp"
#include "viz/skeleton_animation.hpp"

namespace rc::viz {

namespace {

// The window, its action and the predictor's full frames for it.
struct Srnn8Window {
  eval::ProtocolWindows pw;
  const eval::ActionWindows* action = nullptr;
  const eval::EvalWindow* w = nullptr;
  std::vector<double> predicted;  // 25 future frames, full values
  const motion::DatasetInfo* info = nullptr;
  const motion::ExpmapSequence* seq = nullptr;
  Pose truth(int64_t frame) const { return eval::positions_root_zeroed(*info->skeleton, seq->frame(frame)); }
  Pose prediction(int64_t k) const { return eval::positions_root_zeroed(*info->skeleton, predicted.data() + k * info->values_per_frame); }
};

Srnn8Window srnn8_window(const Srnn8FigureSpec& spec, eval::Predictor& predictor, std::string* title) {
  const int period = eval::kFramePeriodMs;
  if (spec.every_ms < period || spec.every_ms > 1000 || spec.every_ms % period != 0)
    fail("render: --every-ms must be a multiple of 40 between 40 and 1000, got " + std::to_string(spec.every_ms));
  if (spec.sequence < 0 || spec.sequence > 7) fail("render: --sequence must be 0..7, got " + std::to_string(spec.sequence));
  if (spec.observed_columns < 0 || spec.observed_columns > 12)
    fail("render: --observed must be 0..12, got " + std::to_string(spec.observed_columns));
  Srnn8Window sw;
  sw.pw = eval::build_protocol(spec.dataset, eval::Protocol::srnn8, spec.data_dir, {spec.action});
  if (sw.pw.actions.empty()) fail("render: action " + spec.action + " is not computable: " + sw.pw.skipped.at(0).reason);
  sw.action = &sw.pw.actions[0];
  const size_t index = static_cast<size_t>(spec.sequence);
  sw.w = &sw.action->windows[index];
  sw.predicted = eval::predict_full_frames(spec.dataset, *sw.action, index, index + 1, predictor);
  sw.info = &motion::dataset_info(spec.dataset);
  sw.seq = &sw.action->sequences[static_cast<size_t>(sw.w->sequence)];
  if (title) {
    // The model's name without its bracketed details (inference path), which would overflow the figure.
    const std::string model = predictor.name().substr(0, predictor.name().find(" ["));
    *title = sw.info->name + " " + spec.action + ", srnn8 sequence " + std::to_string(spec.sequence) + " (start frame " +
             std::to_string(sw.w->start) + "), " + model;
  }
  return sw;
}

}  // namespace

std::vector<FigureColumn> srnn8_figure_columns(const Srnn8FigureSpec& spec, eval::Predictor& predictor, std::string* title) {
  const Srnn8Window sw = srnn8_window(spec, predictor, title);
  const eval::EvalWindow& w = *sw.w;
  const int64_t step = spec.every_ms / eval::kFramePeriodMs;
  const int64_t last = w.observed.at(w.observed.count - 1);
  std::vector<FigureColumn> columns;
  for (int m = spec.observed_columns - 1; m >= 0; --m) {
    const int64_t f = last - m * step;
    if (f < w.observed.first) continue;  // older than the observed window
    FigureColumn c;
    c.observed = true;
    c.ground_truth = sw.truth(f);
    c.label = std::to_string(-m * spec.every_ms);  // appended: GCC 12 warns falsely on "literal" + std::string
    c.label += " ms";
    columns.push_back(std::move(c));
  }
  for (int ms = spec.every_ms; ms <= 1000; ms += spec.every_ms) {
    const int64_t k = ms / eval::kFramePeriodMs - 1;  // future frame k lies (k + 1) * 40 ms after the last observed one
    FigureColumn c;
    c.ground_truth = sw.truth(w.future.at(k));
    c.prediction = sw.prediction(k);
    c.label = std::to_string(ms);
    c.label += " ms";
    columns.push_back(std::move(c));
  }
  return columns;
}

std::string render_srnn8_figure(const Srnn8FigureSpec& spec, eval::Predictor& predictor, bool html) {
  const motion::Skeleton& sk = *motion::dataset_info(spec.dataset).skeleton;
  FigureOptions options;
  if (!html) {
    const std::vector<FigureColumn> columns = srnn8_figure_columns(spec, predictor, &options.title);
    return render_sequences(sk, columns, options);
  }
  // Every observed frame of the window, then all 25 future frames: truth and prediction.
  Animation a;
  const Srnn8Window sw = srnn8_window(spec, predictor, &a.title);
  a.fps = 1000.0 / eval::kFramePeriodMs;
  a.observed_label = "observed (its last frame held after 0 ms)";
  for (int64_t i = 0; i < sw.w->observed.count; ++i) a.observed.push_back(sw.truth(sw.w->observed.at(i)));
  AnimationTrack truth{options.truth_label, options.truth_color, {}}, pred{options.prediction_label, options.prediction_color, {}};
  for (int64_t k = 0; k < sw.w->future.count; ++k) {
    truth.frames.push_back(sw.truth(sw.w->future.at(k)));
    pred.frames.push_back(sw.prediction(k));
  }
  a.tracks = {std::move(truth), std::move(pred)};
  return render_animation_html(sk, a);
}

}  // namespace rc::viz
