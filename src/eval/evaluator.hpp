// Runs a predictor over a protocol's windows and averages a metric (docs/protocols.md §3-7):
// per window the error at future frames k = 0..24, mean over the windows of an action, the
// reported horizons picked from it, and the average row = mean over the evaluated actions.
// What a prediction becomes before it is scored: a full frame that starts as a copy of the last
// observed frame (root position, unused joints: zero velocity, as the field fills them) and then
// takes the predictor's values (the used-joint channels, or every value for full-frame predictors).
// Predictor calls are batched (Predictor::preferred_batch windows per call); the metric runs in
// parallel over windows with per-window outputs summed in window order (thread-count independent).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "eval/predictor.hpp"
#include "eval/protocol.hpp"

namespace rc::eval {

struct EvalConfig {
  motion::DatasetId dataset = motion::DatasetId::h36m;
  Protocol protocol = Protocol::srnn8;
  Metric metric = Metric::euler;
  std::string data_dir;              // the dataset folder (holding S5/ or test/); see resolve_data_dir
  std::vector<std::string> actions;  // empty = all
  int64_t batch_size = 0;            // windows per predictor call; 0 = the predictor's preferred_batch()
};

struct EvalResult {
  std::string dataset, protocol, metric, model;
  std::vector<int> horizons_ms;
  std::vector<int> horizon_frames;           // k of each horizon
  std::vector<std::string> actions;          // evaluated, in dataset order
  std::vector<std::vector<double>> values;   // [action][horizon]
  std::vector<std::vector<double>> per_frame;  // [action][k = 0..24], the full curve
  std::vector<int64_t> windows;              // windows averaged per action
  std::vector<double> average;               // [horizon], mean over actions
  std::vector<SkippedAction> skipped;
  double seconds = 0.0;                      // wall time of evaluate() (loading included)
};

// DIR/<dataset name> if that is a folder (DIR = the unpacked data root), else DIR itself.
std::string resolve_data_dir(const std::string& dir, motion::DatasetId dataset);

EvalResult evaluate(const EvalConfig& config, Predictor& predictor);
// Same on windows already built (lets callers reuse loaded files for several metrics).
EvalResult evaluate_windows(const ProtocolWindows& windows, Metric metric, Predictor& predictor, int64_t batch_size = 0);

// Predicted full frames of windows [begin, end) of one action, in one predictor call:
// (end - begin) x kFutureFrames x values_per_frame doubles (window, frame k, value).
std::vector<double> predict_full_frames(motion::DatasetId dataset, const ActionWindows& action, size_t begin, size_t end,
                                        Predictor& predictor);

// The 25 errors (k = 0..24) of one window given its predicted full frames (kFutureFrames x values).
std::vector<double> window_errors(motion::DatasetId dataset, Metric metric, const ActionWindows& action,
                                  const EvalWindow& window, const double* predicted);

}  // namespace rc::eval
