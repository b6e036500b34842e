// Turns the --model argument of `reschunk eval` / `reschunk render` into a Predictor.
// Known: "zero-velocity", trained checkpoints (eval/checkpoint_predictor.hpp) and weights blobs
// run by the inference core (eval/blob_predictor.hpp); a spec that no
// branch recognises is an rc::Error "unknown model". New kinds of model are one more branch.
#pragma once

#include <memory>
#include <string>

#include "eval/checkpoint_predictor.hpp"
#include "eval/predictor.hpp"
#include "motion/dataset.hpp"

namespace rc::eval {

// A trained model read from a file, with what callers show of it.
struct LoadedModel {
  std::unique_ptr<Predictor> predictor;
  int joints = 0;
  int64_t t_in = 0, t_out = 0;
  std::string note;  // which inference path runs
  std::string kind;  // "inference core" or "checkpoint"
};

// The weights blob (run by the inference core) or checkpoint (predicting on `noise`'s path) in
// `path`; an rc::Error naming the file when it is neither.
LoadedModel load_model_file(const std::string& path, NoisePath noise);

// `dataset` tells a model which skeleton / channel count (K = 63 or 72) it must match.
std::unique_ptr<Predictor> make_predictor(const std::string& spec, motion::DatasetId dataset);

}  // namespace rc::eval
