// A trained ResChunk checkpoint as an evaluation Predictor (eval/predictor.hpp): observed
// [B, K, t_in] -> pred_1 [B, K, n_future] in eval mode (BatchNorm running statistics, no dropout).
// Inference noise: by default the reference computation (fresh Gumbel noise from Rng(seed), hard
// sample, grouping and coarse branch computed and discarded, ResChunk::predict_reference);
// "deterministic" runs ResChunk::predict, the core's trunk-only path, which never computes the
// encoder, the noise, the grouping or the coarse branch. pred_1 does not depend on any of them
// (docs/model.md "Eval mode"), so both give the same prediction; name() says which path ran.
// Predictions longer than the model's t_out are refused, not extrapolated.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "core/rng.hpp"
#include "eval/predictor.hpp"
#include "model/reschunk.hpp"
#include "io/checkpoint_file.hpp"

namespace rc::eval {

enum class NoisePath { SeededGumbel, Deterministic };

class CheckpointPredictor : public eval::Predictor {
 public:
  CheckpointPredictor(const core::Bundle& file, NoisePath path = NoisePath::SeededGumbel, uint64_t noise_seed = 0);

  std::string name() const override;
  int64_t observed_frames() const override;
  int64_t preferred_batch() const override { return 128; }
  core::Tensor predict(const core::Tensor& observed, int64_t n_future) override;

  const model::Config& config() const { return model_->config(); }
  std::string inference_note() const;  // "seeded Gumbel noise (seed 0; ...)" or "deterministic path (...)"

 private:
  std::string source_;
  NoisePath path_;
  uint64_t seed_;
  std::unique_ptr<model::ResChunk> model_;
  core::Rng rng_;
};

// True if the file starts with the checkpoint magic (how the --model factory recognises one).
bool looks_like_checkpoint(const std::string& path);
// "--model" specs: "FILE" (seeded Gumbel noise, seed 0), "FILE:deterministic", "FILE:seed=N".
// Returns null when the spec's file is not a checkpoint (so the factory can try other models);
// rc::Error when it is one but cannot be loaded.
std::unique_ptr<CheckpointPredictor> try_make_checkpoint_predictor(const std::string& spec);

}  // namespace rc::eval
