// What a checkpoint holds and how it maps onto a model and a training run (the byte layout is
// io/checkpoint_file.hpp; both are described in docs/checkpoint_format.md).
//   kind                      text "training" (resumable) or "model" (weights only: import, export)
//   config                    text: the run configuration, key = value (run_config.hpp)
//   model/<state-dict name>   every parameter and buffer under the reference names (f32; the
//                             BatchNorm counters num_batches_tracked as i64 scalars)
// and, for kind "training", the state trainer.hpp restores (Adam moments, RNG, sampler, progress).
// Loading checks that the entries agree with the configuration and with each other and says
// which entry is wrong.
#pragma once

#include <memory>
#include <string>

#include "model/reschunk.hpp"
#include "io/checkpoint_file.hpp"
#include "run/run_config.hpp"

namespace rc::run {

inline constexpr const char* kKindTraining = "training";
inline constexpr const char* kKindModel = "model";

// Adds kind, config and model/<name> entries.
void put_model(core::Bundle& file, const RunConfig& cfg, const model::ResChunk& model, const char* kind);
// The run configuration stored in a checkpoint (rc::Error naming the file if absent or invalid).
RunConfig checkpoint_config(const core::Bundle& file);
// Loads the model/ entries into model: every state name required, no unknown model/ entry,
// every f32 value finite ("FILE: state entry 'NAME' holds NaN at element 3 (of [504]); ..."),
// shapes checked (messages name the checkpoint and the entry).
void load_model_state(const core::Bundle& file, model::ResChunk& model);
// Builds the model described by the checkpoint's config and loads its weights. `override_config`
// (optional) is applied to the stored model config first (e.g. eval_skip_unused).
std::unique_ptr<model::ResChunk> load_model(const core::Bundle& file, const model::Config* override_config = nullptr);

// Reference-name state dict <-> tns bundle (reschunk export / import).
core::Bundle model_to_bundle(const model::ResChunk& model);

}  // namespace rc::run
