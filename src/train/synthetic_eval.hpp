// Scoring predictors on held-out synthetic motion (the demo's test set; synthetic_motion.hpp):
// every 3 s window of the test sequences once, each with a fixed-seed 2 s sub-window (1 s
// observed, 1 s future), the prediction turned into joint positions by FK on the synthetic stick
// figure with the root rotation zeroed, and the mean per-joint position error in mm over all 16
// joints (the mpjpe_mm convention of docs/protocols.md §3b) at 80, 160, 320, 400, 560, 1000 ms.
// The baseline is zero velocity (the last observed frame repeated). Results come as
// eval::EvalResult so the evaluator's Markdown table prints them.
#pragma once

#include <cstdint>
#include <vector>

#include "eval/evaluator.hpp"
#include "eval/predictor.hpp"
#include "motion/dataset.hpp"
#include "motion/windows.hpp"

namespace rc::train {

struct SyntheticWindows {
  core::Tensor x, y;  // [N, K, 25] observed, [N, K, 25] future
};
SyntheticWindows synthetic_test_windows(const motion::MotionSet& test, const motion::WindowConfig& windows);

// mpjpe_mm per future frame k = 0..24, averaged over the windows; predictor null = zero velocity.
eval::EvalResult evaluate_synthetic(const SyntheticWindows& w, eval::Predictor* predictor);

}  // namespace rc::train
