// The --model factory (see predictor_factory.hpp).
#include "eval/predictor_factory.hpp"

#include <filesystem>

#include "core/error.hpp"
#include "core/quote.hpp"
#include "eval/blob_predictor.hpp"
#include "eval/checkpoint_predictor.hpp"
#include "eval/zero_velocity.hpp"
#include "motion/dataset.hpp"

namespace rc::eval {

namespace {

void require_joints(const std::string& spec, int model_joints, int64_t model_nodes, motion::DatasetId dataset) {
  const motion::DatasetInfo& info = motion::dataset_info(dataset);
  if (model_nodes != info.channels())
    fail("model " + core::shown_path(spec) + " has " + std::to_string(model_joints) + " joints but " + info.name + " has " +
         std::to_string(info.used_joints->size()) + " (a " + std::to_string(info.used_joints->size()) + "-joint model is needed: " +
         "use --dataset " + (model_joints == 21 ? "h36m" : model_joints == 24 ? "cmu" : "matching the model") + " or another model)");
}

}  // namespace

std::unique_ptr<Predictor> make_predictor(const std::string& spec, motion::DatasetId dataset) {
  if (spec == "zero-velocity") return std::make_unique<ZeroVelocity>();  // fits every dataset
  // A trained ResChunk checkpoint: FILE, FILE:deterministic or FILE:seed=N (eval/checkpoint_predictor.hpp).
  if (auto p = eval::try_make_checkpoint_predictor(spec)) {
    require_joints(spec, p->config().num_joints, p->config().nodes(), dataset);
    return p;
  }
  // A weights blob for the inference core (eval/blob_predictor.hpp).
  if (auto p = eval::try_make_blob_predictor(spec)) {
    require_joints(spec, p->info().joints, p->info().nodes, dataset);
    return p;
  }
  std::error_code ec;
  if (std::filesystem::is_regular_file(spec, ec))
    fail("model " + core::shown_path(spec) + ": neither a checkpoint (reschunk train / import) nor a weights blob "
         "(.rcb, reschunk export --format blob): its first bytes are not either format's magic");
  fail("unknown model " + core::quote_untrusted(spec, 200) +
       " (known: zero-velocity, a checkpoint file written by reschunk train / import, or a weights blob .rcb)");
}

}  // namespace rc::eval
