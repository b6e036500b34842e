// The trained state of the small golden bundle j3_t8_n3.tns ("after." entries: parameters and
// BatchNorm statistics after training steps) as a model state dict, for the blob tests.
#pragma once

#include "io/tns.hpp"
#include "model/reschunk.hpp"
#include "support/paths.hpp"

namespace rc::testing {

struct GoldenState {
  core::Bundle bundle = io::read_tns(golden_dir() + "/j3_t8_n3.tns");
  model::Config cfg = model::config_from_bundle(bundle);
  model::ResChunk m{cfg, 0};
  core::Bundle state;
  GoldenState() {
    m.load_state(bundle, "after.");
    state.source = "state.tns";
    m.save_state(state);
  }
};

}  // namespace rc::testing
