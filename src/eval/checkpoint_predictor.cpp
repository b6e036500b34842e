// Checkpoint-backed Predictor (see checkpoint_predictor.hpp).
#include "core/quote.hpp"
#include "eval/checkpoint_predictor.hpp"

#include <cstring>

#include "core/error.hpp"
#include "core/input_file.hpp"
#include "run/checkpoint.hpp"

namespace rc::eval {

CheckpointPredictor::CheckpointPredictor(const core::Bundle& file, NoisePath path, uint64_t noise_seed)
    : source_(file.source), path_(path), seed_(noise_seed), rng_(noise_seed) {
  model::Config cfg = run::checkpoint_config(file).model;
  model_ = run::load_model(file, &cfg);
}

std::string CheckpointPredictor::inference_note() const {
  if (path_ == NoisePath::Deterministic)
    return "deterministic path: the planned trunk-only inference; encoder, Gumbel noise, grouping and coarse branch skipped (pred_1 does not depend on them)";
  return "seeded Gumbel noise (Rng seed " + std::to_string(seed_) + ", as the reference draws it; pred_1 does not depend on it)";
}

std::string CheckpointPredictor::name() const { return "reschunk " + source_ + " [" + inference_note() + "]"; }

int64_t CheckpointPredictor::observed_frames() const { return model_->config().t_in; }

core::Tensor CheckpointPredictor::predict(const core::Tensor& observed, int64_t n_future) {
  const model::Config& c = model_->config();
  if (observed.ndim() != 3 || observed.dim(1) != c.nodes() || observed.dim(2) != c.t_in)
    rc::fail(source_ + ": the model reads [B, " + std::to_string(c.nodes()) + ", " + std::to_string(c.t_in) + "] (" +
             std::to_string(c.num_joints) + " joints x 3, " + std::to_string(c.t_in) + " frames), got " +
             core::shape_str(observed.shape()));
  if (n_future < 1 || n_future > c.t_out)
    rc::fail(source_ + ": the model predicts " + std::to_string(c.t_out) + " frames, " + std::to_string(n_future) + " were asked for");
  // [B, K, t_out]: the core's trunk-only path, or the full reference forward drawing the noise
  const core::Tensor pred =
      path_ == NoisePath::Deterministic ? model_->predict(observed) : model_->predict_reference(observed, rng_);
  return first_frames(pred, n_future);
}

bool looks_like_checkpoint(const std::string& path) {
  const std::string head = core::read_input_head(path, 8);  // never blocks on a FIFO
  return head.size() == 8 && std::memcmp(head.data(), io::kCheckpointMagic, 8) == 0;
}

std::unique_ptr<CheckpointPredictor> try_make_checkpoint_predictor(const std::string& spec) {
  std::string path = spec;
  NoisePath noise = NoisePath::SeededGumbel;
  uint64_t seed = 0;
  const size_t colon = spec.rfind(':');
  if (colon != std::string::npos && colon > 0) {
    const std::string opt = spec.substr(colon + 1);
    if (opt == "deterministic") {
      path = spec.substr(0, colon);
      noise = NoisePath::Deterministic;
    } else if (opt.rfind("seed=", 0) == 0) {
      path = spec.substr(0, colon);
      char* end = nullptr;
      const unsigned long long v = std::strtoull(opt.c_str() + 5, &end, 10);
      if (opt.size() == 5 || *end != '\0') rc::fail("--model " + core::quote_untrusted(spec, core::kShownPathBytes) + ": expected FILE:seed=N with an integer N");
      seed = v;
    }
  }
  if (!looks_like_checkpoint(path)) {
    if (!looks_like_checkpoint(spec)) return nullptr;
    path = spec;  // a file name that itself contains ':'
    noise = NoisePath::SeededGumbel;
    seed = 0;
  }
  return std::make_unique<CheckpointPredictor>(io::read_checkpoint_file(path), noise, seed);
}

}  // namespace rc::eval
