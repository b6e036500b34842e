// The interface every motion predictor offers the evaluator: a batch of observed windows in, a
// batch of predicted future frames out, at 25 Hz, in the layout the training windows use
// ([B, C, T], time last, channel k = 3 j + c of used joint j; windows.hpp).
// The evaluator (evaluator.hpp) cuts the observed frames from the protocol's windows, hands over
// the last observed_frames() of them, and rebuilds full frames from the prediction: values the
// predictor does not produce (unused joints, root position) are copied from the last observed frame.
// No training, no model code here.
#pragma once

#include <cstdint>
#include <string>

#include "core/tensor.hpp"

namespace rc::eval {

enum class PredictorInput {
  used_channels,  // C = K = 3 x used joints (63 H3.6M, 72 CMU): what ResChunk reads and writes
  full_frames,    // C = the file's values per frame (99 / 117), root position included
};

class Predictor {
 public:
  virtual ~Predictor() = default;

  virtual std::string name() const = 0;
  virtual PredictorInput input() const { return PredictorInput::used_channels; }
  // How many observed frames it reads (the last ones; frame n_obs - 1 is the last observed frame).
  // 0 = all the protocol offers (50 for srnn8, 25 for all-windows).
  virtual int64_t observed_frames() const = 0;
  // Windows per predict() call the evaluator aims for (the last call of an action may be smaller).
  virtual int64_t preferred_batch() const { return 256; }

  // observed: [B, C, n_obs] float32. Returns [B, C, n_future]: slice t is the frame (t + 1) * 40 ms
  // after the last observed one. A wrong output shape is an rc::Error raised by the evaluator.
  virtual core::Tensor predict(const core::Tensor& observed, int64_t n_future) = 0;
};

// The first n frames of a prediction [B, C, T] (n <= T): what a model that predicts T frames
// returns when asked for fewer.
inline core::Tensor first_frames(const core::Tensor& pred, int64_t n) {
  const int64_t B = pred.dim(0), C = pred.dim(1), T = pred.dim(2);
  if (n == T) return pred;
  core::Tensor out({B, C, n});
  for (int64_t b = 0; b < B; ++b)
    for (int64_t c = 0; c < C; ++c)
      for (int64_t t = 0; t < n; ++t) out[(b * C + c) * n + t] = pred[(b * C + c) * T + t];
  return out;
}

}  // namespace rc::eval
