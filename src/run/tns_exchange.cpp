// Checkpoint <-> tns state dict (see tns_exchange.hpp).
#include "run/tns_exchange.hpp"

#include <sstream>

#include "core/error.hpp"
#include "model/reschunk.hpp"
#include "run/checkpoint.hpp"

namespace rc::run {

namespace {
constexpr const char* kConfigComment = "reschunk-config: ";
}

core::Bundle export_to_bundle(const core::Bundle& checkpoint) {
  const RunConfig cfg = checkpoint_config(checkpoint);
  auto model = load_model(checkpoint);
  core::Bundle b = model_to_bundle(*model);
  b.comments.push_back(" ResChunk state_dict exported by reschunk export from " + checkpoint.source);
  std::istringstream in(format_run_config(cfg));
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') b.comments.push_back(std::string(" ") + kConfigComment + line);
  return b;
}

core::Bundle import_from_bundle(const core::Bundle& bundle, const std::string& config_file, const std::string& prefix) {
  RunConfig cfg;
  cfg.train.dataset = "synthetic";  // a weights-only checkpoint is not tied to a data set
  bool have_config = false;
  if (bundle.has("config.num_joints")) {
    cfg.model = model::config_from_bundle(bundle);
    have_config = true;
  }
  std::string text;
  for (const auto& c : bundle.comments) {
    const size_t at = c.find(kConfigComment);
    if (at != std::string::npos) text += c.substr(at + std::string(kConfigComment).size()) + "\n";
  }
  if (!text.empty()) {
    cfg = parse_run_config(text, bundle.source + " (reschunk-config comments)");
    have_config = true;
  }
  if (!config_file.empty()) {
    apply_config_file(config_file, cfg);
    have_config = true;
  }
  if (!have_config)
    rc::fail(bundle.source + ": no model configuration found (no config.* entries or reschunk-config comments); pass --config FILE");
  cfg.model.validate();
  model::ResChunk model(cfg.model, cfg.train.seed);
  try {
    model.load_state(bundle, prefix);
  } catch (const rc::Error& e) {
    rc::fail(bundle.source + ": the state dict does not fit the configuration (" + cfg.model.summary() + "): " + e.what());
  }
  core::Bundle f;
  f.source = bundle.source;
  put_model(f, cfg, model, kKindModel);
  return f;
}

}  // namespace rc::run
