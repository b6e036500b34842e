// Moving weights between checkpoints and tns bundles under the reference (PyTorch state_dict)
// names, so a model trained here can be loaded by the PyTorch oracle and a PyTorch state_dict
// (written with the oracle's tns.py) can be evaluated here.
// export: every state-dict entry un-prefixed (f32; num_batches_tracked i64), the run
//   configuration as '#' comment lines "reschunk-config: key = value" (ignored by tns readers).
// import: the configuration from, in increasing priority: an oracle bundle's config.* entries,
//   the comment lines of an export, a config file; then every state name is required (shapes
//   checked), other bundle entries are ignored. `prefix` selects e.g. a bundle's "after." state.
#pragma once

#include <string>

#include "core/bundle.hpp"
#include "io/checkpoint_file.hpp"
#include "run/run_config.hpp"

namespace rc::run {

core::Bundle export_to_bundle(const core::Bundle& checkpoint);
// config_file: "" = none. Returns a checkpoint of kind "model".
core::Bundle import_from_bundle(const core::Bundle& bundle, const std::string& config_file, const std::string& prefix = "");

}  // namespace rc::run
