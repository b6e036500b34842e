// Turns the --model argument of `reschunk eval` / `reschunk render` into a Predictor.
// Known: "zero-velocity", trained checkpoints (eval/checkpoint_predictor.hpp) and weights blobs
// run by the inference core (eval/blob_predictor.hpp); a spec that no
// branch recognises is an rc::Error "unknown model". New kinds of model are one more branch.
#pragma once

#include <memory>
#include <string>

#include "eval/predictor.hpp"
#include "motion/dataset.hpp"

namespace rc::eval {

// `dataset` tells a model which skeleton / channel count (K = 63 or 72) it must match.
std::unique_ptr<Predictor> make_predictor(const std::string& spec, motion::DatasetId dataset);

}  // namespace rc::eval
