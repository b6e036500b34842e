// The --model factory (see predictor_factory.hpp).
#include "eval/predictor_factory.hpp"

#include <filesystem>

#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/quote.hpp"
#include "eval/blob_predictor.hpp"
#include "eval/checkpoint_predictor.hpp"
#include "eval/zero_velocity.hpp"
#include "io/checkpoint_file.hpp"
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

// The one message for a file that is neither model format.
[[noreturn]] void fail_not_a_model(const std::string& path, const std::string& prefix) {
  fail(prefix + core::shown_path(path) + ": neither a checkpoint (reschunk train / import) nor a weights blob "
       "(.rcb, reschunk export --format blob): its first bytes are not either format's magic");
}

}  // namespace

LoadedModel load_model_file(const std::string& path, NoisePath noise) {
  if (looks_like_blob(path)) {
    auto p = std::make_unique<BlobPredictor>(path);
    const auto& info = p->info();  // stays valid: the predictor moves into the result, not its object
    std::string note = p->inference_note();
    return {std::move(p), info.joints, info.t_in, info.t_out, std::move(note), "inference core"};
  }
  core::check_input_file(path, "a checkpoint or a weights blob (.rcb)");
  if (!looks_like_checkpoint(path)) fail_not_a_model(path, "");
  auto p = std::make_unique<CheckpointPredictor>(io::read_checkpoint_file(path), noise);
  const model::Config& c = p->config();
  std::string note = p->inference_note();
  return {std::move(p), c.num_joints, c.t_in, c.t_out, std::move(note), "checkpoint"};
}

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
  if (std::filesystem::is_regular_file(spec, ec)) fail_not_a_model(spec, "model ");
  fail("unknown model " + core::quote_untrusted(spec, 200) +
       " (known: zero-velocity, a checkpoint file written by reschunk train / import, or a weights blob .rcb)");
}

}  // namespace rc::eval
