// The training and validation motion of a run (paper Sec. 4.1 "Datasets and Protocols";
// docs/training.md "Data"): which sequences, at which frame rate, cut into which windows.
//   paper    H3.6M: train S1 S6 S7 S8 S9, validation S11, 25 Hz, WindowConfig::paper()
//            (3 s windows at stride 10, a random 2 s sub-window: 1 s observed + 1 s predicted).
//            CMU: train split minus one held-out file per action (the highest-numbered file of
//            every action with at least two), which is the validation set; test is never read.
//   authors  H3.6M: train S1 S6 S7 S8 S9 S11, validation S5; CMU: validation = test split;
//            50 Hz, WindowConfig::authors() (stride 1 + whole sequences, every 2nd frame).
//   synthetic  built-in periodic motion (synthetic_motion.hpp): independent train / validation
//            / test seeds, 25 Hz, WindowConfig::paper().
#pragma once

#include <string>

#include "motion/dataset.hpp"
#include "motion/windows.hpp"
#include "run/run_config.hpp"

namespace rc::train {

struct TrainData {
  motion::MotionSet train, validation;
  motion::WindowConfig windows;   // training windows (random sub-window, shuffled)
  std::string description;        // one line for logs: sets, sequences, windows
};

// data_dir: the unpacked data root or the dataset folder itself (eval::resolve_data_dir rule);
// ignored for synthetic. t_in/t_out of the model must match the windows (25 / 25).
TrainData load_train_data(const run::RunConfig& cfg, const std::string& data_dir);

// The held-out synthetic test sequences (seed independent of training and validation).
motion::MotionSet synthetic_test_set(const run::TrainOptions& t);

// The fixed validation windows: every record once, in order, each with a sub-window offset
// drawn from a fixed seed, so every epoch scores the same samples.
motion::WindowConfig validation_windows(const motion::WindowConfig& train_windows);

}  // namespace rc::train
