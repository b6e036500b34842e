// Model part of checkpoints: config text + reference-named state dict (see checkpoint.hpp).
#include "run/checkpoint.hpp"

#include <set>

#include "core/error.hpp"
#include "core/quote.hpp"

namespace rc::run {

void put_model(core::Bundle& file, const RunConfig& cfg, const model::ResChunk& model, const char* kind) {
  file.set_text("kind", kind);
  file.set_text("config", format_run_config(cfg));
  core::Bundle state;
  model.save_state(state);
  for (const auto& name : state.names()) {
    const auto& e = state.entry(name);
    if (std::holds_alternative<core::Tensor>(e)) file.set("model/" + name, std::get<core::Tensor>(e));
    else file.set("model/" + name, std::get<core::IntTensor>(e));
  }
}

RunConfig checkpoint_config(const core::Bundle& file) {
  if (!file.has("kind") || !file.has("config"))
    rc::fail(file.source + ": not a ResChunk model checkpoint (no 'kind' / 'config' entries)");
  const std::string& kind = file.text("kind");
  if (kind != kKindTraining && kind != kKindModel)
    rc::fail(file.source + ": unknown checkpoint kind " + core::quote_untrusted(kind) + " (expected training or model)");
  return parse_run_config(file.text("config"), file.source + " (config entry)");
}

core::Bundle model_to_bundle(const model::ResChunk& model) {
  core::Bundle b;
  model.save_state(b);
  return b;
}

void load_model_state(const core::Bundle& file, model::ResChunk& model) {
  const auto names = model.state_names();
  const std::set<std::string> expected(names.begin(), names.end());
  core::Bundle state;
  state.source = file.source;
  for (const auto& entry : file.names()) {
    if (entry.rfind("model/", 0) != 0) continue;
    const std::string name = entry.substr(6);
    if (!expected.count(name))
      rc::fail(file.source + ": checkpoint entry " + core::quote_untrusted(entry, 120) + " is not a state of the configured model (" +
               model.config().summary() + ")");
    const core::EntryType t = file.type(entry);
    if (t == core::EntryType::F32) {
      // Refused here, before the model's own load_state check, so the message has no prefix.
      core::require_finite_state(file.source, name, file.f32(entry));
      state.set(name, file.f32(entry));
    } else if (t == core::EntryType::I64) state.set(name, file.i64(entry));
    else rc::fail(file.source + ": checkpoint entry " + core::quote_untrusted(entry, 80) + " is " + core::entry_type_name(t) + ", expected f32 or i64");
  }
  for (const auto& name : names)
    if (!state.has(name)) rc::fail(file.source + ": checkpoint lacks 'model/" + name + "' needed by the configured model");
  try {
    model.load_state(state);
  } catch (const rc::Error& e) {
    rc::fail(file.source + ": model state does not fit the stored configuration: " + e.what());
  }
}

std::unique_ptr<model::ResChunk> load_model(const core::Bundle& file, const model::Config* override_config) {
  RunConfig cfg = checkpoint_config(file);
  if (override_config) cfg.model = *override_config;
  auto m = std::make_unique<model::ResChunk>(cfg.model, cfg.train.seed);
  load_model_state(file, *m);
  return m;
}

}  // namespace rc::run
