// Turns the --model argument of `reschunk eval` / `reschunk render` into a Predictor.
// Known today: "zero-velocity". Every other spec (e.g. a checkpoint path) is an rc::Error
// "unknown model"; trained models are added here as one more branch of make_predictor().
#pragma once

#include <memory>
#include <string>

#include "eval/predictor.hpp"
#include "motion/dataset.hpp"

namespace rc::eval {

// `dataset` tells a model which skeleton / channel count (K = 63 or 72) it must match.
std::unique_ptr<Predictor> make_predictor(const std::string& spec, motion::DatasetId dataset);

}  // namespace rc::eval
