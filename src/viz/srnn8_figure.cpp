// srnn8 figures (see srnn8_figure.hpp).
#include "viz/srnn8_figure.hpp"

#include "core/error.hpp"
#include "eval/evaluator.hpp"
#include "eval/metrics.hpp"
#include "eval/protocol.hpp"

namespace rc::viz {

std::vector<FigureColumn> srnn8_figure_columns(const Srnn8FigureSpec& spec, eval::Predictor& predictor, std::string* title) {
  const int period = eval::kFramePeriodMs;
  if (spec.every_ms < period || spec.every_ms > 1000 || spec.every_ms % period != 0)
    fail("render: --every-ms must be a multiple of 40 between 40 and 1000, got " + std::to_string(spec.every_ms));
  if (spec.sequence < 0 || spec.sequence > 7) fail("render: --sequence must be 0..7, got " + std::to_string(spec.sequence));
  if (spec.observed_columns < 0 || spec.observed_columns > 12)
    fail("render: --observed must be 0..12, got " + std::to_string(spec.observed_columns));
  const eval::ProtocolWindows pw = eval::build_protocol(spec.dataset, eval::Protocol::srnn8, spec.data_dir, {spec.action});
  if (pw.actions.empty()) fail("render: action " + spec.action + " is not computable: " + pw.skipped.at(0).reason);
  const eval::ActionWindows& action = pw.actions[0];
  const size_t index = static_cast<size_t>(spec.sequence);
  const eval::EvalWindow& w = action.windows[index];
  const std::vector<double> predicted = eval::predict_full_frames(spec.dataset, action, index, index + 1, predictor);

  const motion::DatasetInfo& info = motion::dataset_info(spec.dataset);
  const motion::Skeleton& sk = *info.skeleton;
  const motion::ExpmapSequence& seq = action.sequences[static_cast<size_t>(w.sequence)];
  const int64_t step = spec.every_ms / period;
  const int64_t last = w.observed.at(w.observed.count - 1);
  std::vector<FigureColumn> columns;
  for (int m = spec.observed_columns - 1; m >= 0; --m) {
    const int64_t f = last - m * step;
    if (f < w.observed.first) continue;  // older than the observed window
    FigureColumn c;
    c.observed = true;
    c.ground_truth = eval::positions_root_zeroed(sk, seq.frame(f));
    c.label = "0 ms";
    if (m > 0) {  // appended piecewise: GCC 12 warns falsely on "literal" + std::string temporaries
      c.label = "-";
      c.label += std::to_string(m * spec.every_ms) + " ms";
    }
    columns.push_back(std::move(c));
  }
  for (int ms = spec.every_ms; ms <= 1000; ms += spec.every_ms) {
    const int64_t k = ms / period - 1;  // future frame k lies (k + 1) * 40 ms after the last observed one
    FigureColumn c;
    c.ground_truth = eval::positions_root_zeroed(sk, seq.frame(w.future.at(k)));
    c.prediction = eval::positions_root_zeroed(sk, predicted.data() + k * info.values_per_frame);
    c.label = std::to_string(ms) + " ms";
    columns.push_back(std::move(c));
  }
  if (title) {
    // The model's name without its bracketed details (inference path), which would overflow the figure.
    const std::string model = predictor.name().substr(0, predictor.name().find(" ["));
    *title = info.name + " " + spec.action + ", srnn8 sequence " + std::to_string(spec.sequence) + " (start frame " +
             std::to_string(w.start) + "), " + model;
  }
  return columns;
}

std::string render_srnn8_figure(const Srnn8FigureSpec& spec, eval::Predictor& predictor, bool html) {
  FigureOptions options;
  const std::vector<FigureColumn> columns = srnn8_figure_columns(spec, predictor, &options.title);
  const motion::Skeleton& sk = *motion::dataset_info(spec.dataset).skeleton;
  return html ? render_sequences_html(sk, columns, options) : render_sequences(sk, columns, options);
}

}  // namespace rc::viz
