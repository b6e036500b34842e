// The --model factory (see predictor_factory.hpp).
#include "eval/predictor_factory.hpp"

#include "core/error.hpp"
#include "core/quote.hpp"
#include "eval/zero_velocity.hpp"
#include "motion/dataset.hpp"
#include "eval/checkpoint_predictor.hpp"

namespace rc::eval {

std::unique_ptr<Predictor> make_predictor(const std::string& spec, motion::DatasetId dataset) {
  if (spec == "zero-velocity") return std::make_unique<ZeroVelocity>();  // fits every dataset
  // A trained ResChunk checkpoint: FILE, FILE:deterministic or FILE:seed=N (eval/checkpoint_predictor.hpp).
  if (auto p = eval::try_make_checkpoint_predictor(spec)) {
    const motion::DatasetInfo& info = motion::dataset_info(dataset);
    if (p->config().nodes() != info.channels())
      fail("model " + spec + " has " + std::to_string(p->config().num_joints) + " joints but " + info.name + " has " +
           std::to_string(info.used_joints->size()));
    return p;
  }
  fail("unknown model " + core::quote_untrusted(spec, 200) + " (known: zero-velocity, or a checkpoint file written by reschunk train / import)");
}

}  // namespace rc::eval
