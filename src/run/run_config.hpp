// Everything a training run is configured by: the model's Config (model/config.hpp) and the
// training options below, read from and written to the `key = value` format (config_file.hpp).
// The key list, defaults and meaning are documented in docs/training.md; a checkpoint stores
// the run's full configuration in this format. Defaults are the authors' code (docs/model.md
// "Training step"): Adam(lr 2e-4, betas 0.9 / 0.9999, eps 1e-8, L2 5e-4), gradient value clip
// 0.25, batch 128, dropout 0.3; data protocol "paper" (3 s windows, stride 10, random 2 s
// sub-window, H3.6M validation on S11) or "authors" (stride 1, S11 trained, validation on S5).
#pragma once

#include <cstdint>
#include <string>

#include "model/config.hpp"
#include "io/config_file.hpp"

namespace rc::run {

struct TrainOptions {
  std::string dataset = "synthetic";  // h36m | cmu | synthetic
  std::string protocol = "paper";     // paper | authors
  int64_t epochs = 1000;              // upper bound; early stopping normally ends the run
  int64_t batch = 128;
  double lr = 2e-4, beta1 = 0.9, beta2 = 0.9999, adam_eps = 1e-8, weight_decay = 5e-4;
  double grad_clip_value = 0.25;      // every gradient element clamped to [-c, c]; 0 = off
  uint64_t seed = 0;                  // model init, dropout / Gumbel noise, data order
  int patience = 5;                   // early stopping on validation nll_1; 0 = off
  int64_t max_steps = 0;              // stop after this many optimiser steps; 0 = no limit
  int64_t steps_per_epoch = 0;        // 0 = one pass over the training windows
  int64_t val_samples = 0;            // validation windows used per epoch; 0 = all
  double time_limit_s = 0;            // stop (and checkpoint) after this much training time; 0 = none
  int64_t checkpoint_every = 0;       // also write last.ckpt every N steps; 0 = at epoch ends only
  int64_t log_every = 10;             // progress line every N steps
  // dataset = synthetic (train_command / demo): sequences per split and their length (25 Hz).
  int synthetic_train = 48, synthetic_val = 12, synthetic_test = 12;
  int64_t synthetic_frames = 150;
};

// Synthetic sequences x frames generated for one run (2e6 frames of 33 floats: ~260 MB).
inline constexpr int64_t kMaxSyntheticFrames = 2000000;

struct RunConfig {
  model::Config model;
  TrainOptions train;
};

// Dataset-dependent model defaults: num_joints 21 (h36m), 24 (cmu), 11 (synthetic).
RunConfig default_run_config(const std::string& dataset);

// Applies every key the reader holds (model and training keys) to cfg, then finish()es the
// reader (unknown keys are errors) and validates. `fixed_labels = limbs_torso` resolves with the
// final num_joints. Errors name file and line.
void apply_config(io::KeyValueReader& reader, RunConfig& cfg);
// Reads a config file on top of cfg.
void apply_config_file(const std::string& path, RunConfig& cfg);
// Every key with its value, one per line (the checkpoint's "config" entry); round-trips exactly.
std::string format_run_config(const RunConfig& cfg);
RunConfig parse_run_config(const std::string& text, const std::string& source);
// Checks the training options (ranges, names); rc::Error naming `where`.
void validate_train_options(const TrainOptions& t, const std::string& where);

}  // namespace rc::run
