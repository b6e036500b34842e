// The training loop of the authors' train.py (docs/model.md "Training
// step"), resumable bit for bit: per step a batch of random 2 s
// sub-windows, zero_grad, train-mode forward (Eq. 8 loss = KL + nll_1 + nll_2), backward, gradient
// value clipping (0.25), Adam with coupled L2 decay. After every epoch an eval-mode pass over the
// fixed validation windows gives the prediction loss nll_1 per sample that early stopping watches
// (early_stopping.hpp).
//
// Randomness: the model's initial weights come from Rng(seed); dropout masks and Gumbel noise from
// a second Rng; the window order and sub-window offsets from motion::WindowSampler with a third
// seed. A checkpoint stores all of it (RNG states, Adam moments and step counts, the number of
// samples drawn, epoch, step, early-stopping state), so N steps straight and N/2 + save + load +
// N/2 give identical parameters. Not here: learning-rate schedules, multi-GPU, mixed precision.
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>

#include "core/recycler.hpp"
#include "core/rng.hpp"
#include "model/reschunk.hpp"
#include "motion/windows.hpp"
#include "nn/optim.hpp"
#include "io/checkpoint_file.hpp"
#include "train/early_stopping.hpp"
#include "run/run_config.hpp"
#include "train/train_data.hpp"

namespace rc::train {

struct StepResult {
  double kl = 0, nll_1 = 0, nll_2 = 0, loss = 0;  // as the model returns them (nll summed over the batch)
  double seconds = 0;
};

struct ValidationResult {
  double nll_1_per_sample = 0;  // eval mode, summed over the samples / samples
  double nll_2_per_sample = 0;
  double kl = 0;                // mean over the batches (the value train.py's early stopping used)
  int64_t samples = 0;
  double seconds = 0;
};

class Trainer {
 public:
  // A fresh run. `data` must outlive the trainer.
  Trainer(const run::RunConfig& cfg, const TrainData& data);
  ~Trainer();

  // One optimiser step. rc::Error if the loss is not finite (the run has diverged).
  StepResult step();
  // Eval-mode pass over the validation windows (at most train.val_samples of them); does not
  // touch the training RNGs, the sampler or the BatchNorm statistics.
  ValidationResult validate();

  // Full state (kind "training"); load() requires a trainer built with the same model config.
  core::Bundle save() const;
  void load(const core::Bundle& file);

  const run::RunConfig& config() const { return cfg_; }
  model::ResChunk& model() { return *model_; }
  const model::ResChunk& model() const { return *model_; }
  const nn::Adam& optimizer() const { return *adam_; }
  EarlyStopping& early_stopping() { return early_; }
  const EarlyStopping& early_stopping() const { return early_; }
  int64_t steps_done() const { return steps_; }
  int64_t steps_per_epoch() const { return steps_per_epoch_; }
  int64_t epoch() const { return steps_ / steps_per_epoch_; }   // completed epochs
  double elapsed_s() const { return elapsed_s_; }               // training time (steps only), kept across resumes
  // The learning rate the loaded checkpoint's run used (0 before load()): a resume may change
  // the learning rate, one stage of a step schedule (docs/training.md "Resume").
  double resumed_from_lr() const { return resumed_from_lr_; }

 private:
  void skip_samples(int64_t n);
  uint64_t sampler_fingerprint() const;

  // Steps after the first reuse the blocks of the one before (no heap call; core/recycler.hpp).
  core::RecyclingScope recycling_;
  run::RunConfig cfg_;
  const TrainData* data_;
  std::unique_ptr<model::ResChunk> model_;
  std::vector<ad::Var> params_;
  std::vector<std::string> param_names_;
  std::unique_ptr<nn::Adam> adam_;
  core::Rng noise_rng_;
  uint64_t sampler_seed_;
  std::unique_ptr<motion::WindowSampler> sampler_;
  int64_t samples_drawn_ = 0;
  int64_t steps_ = 0;
  int64_t steps_per_epoch_ = 1;
  double elapsed_s_ = 0;
  double resumed_from_lr_ = 0;
  EarlyStopping early_;
};

// The whole `reschunk train` job on top of a Trainer: progress lines on `out`, RUN_DIR/log.csv,
// RUN_DIR/loss.svg, RUN_DIR/last.ckpt (every epoch, every checkpoint_every steps and at the end)
// and RUN_DIR/best.ckpt (best validation nll_1). Stops at epochs, max_steps, time_limit_s or
// early stopping, whichever comes first. `resumed`: keep log rows up to the trainer's step.
// `interrupted` (optional) is asked between steps, never inside one: a non-zero answer (the
// signal number the program caught) ends the run after the step in progress and its epoch-end
// validation; last.ckpt is then written at the step reached, as at any other stop, so
// `--resume` continues bit for bit. The summary says what was saved and how to resume.
struct RunSummary {
  std::string stop_reason;
  int interrupted_by = 0;         // the non-zero value `interrupted` returned, else 0
  int64_t steps = 0, epochs = 0;
  double train_seconds = 0;
  double samples_per_s = 0;       // over this invocation's steps (their time alone)
  // Throughput against what the benchmark implies: samples per second of wall clock over the
  // whole loop (data windows, validation, logging and checkpoints included), and batch / the
  // median step time -- the figure `reschunk bench train --batch B` measures (median of steps,
  // first step left out when there are more).
  double wall_samples_per_s = 0;
  double median_step_s = 0;
  double implied_samples_per_s = 0;
  double best_val_nll_1 = 0;      // per sample; inf if no validation ran
  int64_t best_epoch = -1;
  std::string best_checkpoint;    // empty if none was written
  std::string last_checkpoint;
};
RunSummary run_training(Trainer& trainer, const std::string& run_dir, std::ostream& out, bool resumed,
                        const std::function<int()>& interrupted = {});

}  // namespace rc::train
