// The zero-velocity baseline (Martinez et al. 2017): every future frame equals the last observed
// frame. The reference point every table of the field starts with; it also checks the evaluator,
// since its srnn8 H3.6M Euler errors are published (docs/protocols.md §3.5, 6.4).
#pragma once

#include "eval/predictor.hpp"

namespace rc::eval {

class ZeroVelocity : public Predictor {
 public:
  // `input` selects the representation it is handed (both give the same errors; used_channels is
  // the path a trained model takes, full_frames copies every value exactly).
  explicit ZeroVelocity(PredictorInput input = PredictorInput::used_channels, int64_t observed = 25)
      : input_(input), observed_(observed) {}

  std::string name() const override { return "zero-velocity"; }
  PredictorInput input() const override { return input_; }
  int64_t observed_frames() const override { return observed_; }
  core::Tensor predict(const core::Tensor& observed, int64_t n_future) override;

 private:
  PredictorInput input_;
  int64_t observed_;
};

}  // namespace rc::eval
