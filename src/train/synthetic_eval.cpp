// Held-out synthetic evaluation (see synthetic_eval.hpp).
#include "train/synthetic_eval.hpp"

#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "eval/protocol.hpp"
#include "train/synthetic_motion.hpp"
#include "train/train_data.hpp"

namespace rc::train {

SyntheticWindows synthetic_test_windows(const motion::MotionSet& test, const motion::WindowConfig& windows) {
  motion::WindowSampler s(test, validation_windows(windows), 0x7465737431ull);
  motion::WindowBatch b = s.next(s.num_records());
  return {std::move(b.x), std::move(b.y)};
}

eval::EvalResult evaluate_synthetic(const SyntheticWindows& w, eval::Predictor* predictor) {
  const auto t0 = std::chrono::steady_clock::now();
  const int64_t N = w.x.dim(0), K = w.x.dim(1), T_in = w.x.dim(2), T = w.y.dim(2);
  if (T != eval::kFutureFrames) rc::fail("synthetic evaluation needs 25 future frames, got " + std::to_string(T));
  core::Tensor pred({N, K, T});
  if (predictor) {
    pred = predictor->predict(w.x, T);
    core::check_same_shape(pred.shape(), w.y.shape(), "synthetic evaluation (prediction vs target)");
  } else {
    for (int64_t n = 0; n < N; ++n)
      for (int64_t k = 0; k < K; ++k)
        for (int64_t t = 0; t < T; ++t) pred[(n * K + k) * T + t] = w.x[(n * K + k) * T_in + T_in - 1];
  }
  std::vector<double> per_frame(static_cast<size_t>(T), 0.0);
  std::vector<float> fp(static_cast<size_t>(K)), fg(static_cast<size_t>(K));
  for (int64_t n = 0; n < N; ++n)
    for (int64_t t = 0; t < T; ++t) {
      for (int64_t k = 0; k < K; ++k) {
        fp[static_cast<size_t>(k)] = pred[(n * K + k) * T + t];
        fg[static_cast<size_t>(k)] = w.y[(n * K + k) * T + t];
      }
      const auto pp = synthetic_positions(fp.data());
      const auto pg = synthetic_positions(fg.data());
      double e = 0;
      for (size_t j = 0; j < pp.size(); ++j)
        e += std::sqrt(std::pow(pp[j][0] - pg[j][0], 2) + std::pow(pp[j][1] - pg[j][1], 2) + std::pow(pp[j][2] - pg[j][2], 2));
      per_frame[static_cast<size_t>(t)] += e / static_cast<double>(pp.size());
    }
  for (auto& v : per_frame) v /= static_cast<double>(N);
  eval::EvalResult r;
  r.dataset = "synthetic";
  r.protocol = "held-out windows";
  r.metric = "mpjpe_mm";
  r.model = predictor ? predictor->name() : "zero-velocity";
  r.horizons_ms = eval::horizon_ms(eval::Metric::mpjpe_mm);
  r.horizon_frames = eval::horizon_frames(eval::Metric::mpjpe_mm);
  r.actions = {"synthetic"};
  std::vector<double> row;
  for (int k : r.horizon_frames) row.push_back(per_frame[static_cast<size_t>(k)]);
  r.values = {row};
  r.per_frame = {per_frame};
  r.windows = {N};
  r.average = row;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace rc::train
