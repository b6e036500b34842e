// Crosscheck of the model against an oracle bundle (docs/model.md
// "Crosscheck" states the rule).
//
// compute_bundle_results(): from the bundle's config, initial state, x, y and Gumbel noise,
// computes every expected quantity under the bundle's names: the train-mode forward with its
// intermediates (fwd.*), the buffers after it, all gradients (grad.*), one clip + Adam step
// from the bundle's gradients (opt1.*), `steps` training steps (train.loss, after.*), and the
// eval predictions from the bundle's after.* state (eval.pred [B,T,K], eval.kl) and from the
// initial state (eval_init.pred).
// compare_bundle_results(): the oracle's compare_bundle.py rule, one line per quantity.
#pragma once

#include <string>
#include <vector>

#include "core/bundle.hpp"
#include "nn/gc_block.hpp"

namespace rc::crosscheck {

core::Bundle compute_bundle_results(const core::Bundle& bundle, nn::LayerPath path = nn::LayerPath::Fused);

struct CrosscheckLine {
  std::string name;
  double max_abs = 0.0, tol = 0.0;
  bool ok = false;
  std::string note;   // worst index and both values, or why it failed
};

struct CrosscheckReport {
  std::vector<CrosscheckLine> lines;
  int failed = 0, missing = 0;
  bool pass() const { return failed == 0 && missing == 0 && !lines.empty(); }
  std::string summary;  // "crosscheck NAME: N quantities, F failed, M missing: PASS|FAIL (worst ...)"
};

// factor 20, rtol 1e-6 as compare_bundle.py; labels pass if equal or the same partition with
// the group numbers swapped (noted in the line).
CrosscheckReport compare_bundle_results(const core::Bundle& expected, const core::Bundle& actual,
                                        double factor = 20.0, double rtol = 1e-6);

}  // namespace rc::crosscheck
