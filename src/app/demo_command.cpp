// `reschunk demo` (and `make demo-train`): the synthetic training demo, no files needed. Trains a small
// ResChunk on procedurally generated periodic motion (train/synthetic_motion.hpp) for about a
// minute on two cores, evaluates held-out sequences against zero velocity in mm (FK on the
// synthetic stick figure), prints the tables and writes OUT/prediction.svg (ground truth vs
// prediction), OUT/loss.svg and OUT/log.csv plus the checkpoints (a signal saves the step reached
// and ends the demo as it ends `reschunk train`: app/interrupt_guard.hpp). The last line is
//   demo model_mpjpe_mm=A zero_velocity_mpjpe_mm=Z    (means over 80 ... 1000 ms)
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/commands.hpp"
#include "app/flags.hpp"
#include "app/interrupt_guard.hpp"
#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/quote.hpp"
#include "eval/report.hpp"
#include "model/resources.hpp"
#include "run/checkpoint.hpp"
#include "eval/checkpoint_predictor.hpp"
#include "eval/report.hpp"
#include "io/atomic_file.hpp"
#include "run/checkpoint.hpp"
#include "run/run_config.hpp"
#include "train/synthetic_eval.hpp"
#include "train/synthetic_motion.hpp"
#include "train/train_data.hpp"
#include "train/trainer.hpp"
#include "viz/skeleton_figure.hpp"

namespace rc::app {

namespace {

// The demo's small configuration (docs/training.md "Demo"); flags and --config override it.
run::RunConfig demo_config() {
  run::RunConfig c = run::default_run_config("synthetic");
  c.model.hidden = 32;
  c.model.encoder_hidden = 16;
  c.model.encoder_mlp_hidden = 16;
  c.model.gcn_dropout = 0.1f;      // the authors' 0.3 slows a network this small down
  c.model.encoder_dropout = 0.1f;
  c.train.batch = 32;
  c.train.lr = 3e-3;               // the authors' 2e-4 with clip 0.25 needs far more than a minute
  c.train.max_steps = 200;
  c.train.patience = 0;  // fixed budget: the demo always runs its steps
  c.train.log_every = 20;
  c.train.seed = 1;
  return c;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

}  // namespace

int cmd_demo(const Args& args) {
  Flags flags("reschunk demo");
  flags.add("out", "folder for log.csv, loss.svg, prediction.svg and checkpoints", "build/demo");
  flags.add("config", "key = value file applied on top of the demo configuration");
  flags.add("steps", "optimiser steps (default 200)");
  flags.add("batch", "batch size (default 32)");
  flags.add("lr", "Adam learning rate (default 3e-3)");
  flags.add("hidden", "GCN width (default 32)");
  flags.add("seed", "seed (default 1)");
  add_thread_flag(flags);
  if (!flags.parse(args)) return 0;
  run::RunConfig cfg = demo_config();
  if (flags.has("config")) run::apply_config_file(flags.str("config"), cfg);
  if (flags.has("steps")) cfg.train.max_steps = flags.integer("steps");
  if (flags.has("batch")) cfg.train.batch = flags.integer("batch");
  if (flags.has("lr")) cfg.train.lr = flags.number("lr");
  if (flags.has("hidden")) {
    const int64_t h = flags.integer("hidden");
    if (h < 1 || h > model::kMaxWidth) fail("--hidden must be in [1, " + std::to_string(model::kMaxWidth) + "], got " + std::to_string(h));
    cfg.model.hidden = static_cast<int>(h);
  }
  if (flags.has("seed")) {
    const int64_t s = flags.integer("seed");
    if (s < 0) fail("--seed must be >= 0");
    cfg.train.seed = static_cast<uint64_t>(s);
  }
  if (cfg.train.max_steps < 1) fail("--steps must be >= 1");
  run::validate_train_options(cfg.train, "reschunk demo: ");
  cfg.model.validate(cfg.train.batch, /*training=*/true);

  const std::string out = flags.str("out");
  core::check_output_folder(out, "a folder for --out");
  std::filesystem::create_directories(out);
  for (const char* f : {"last.ckpt", "best.ckpt", "log.csv"}) std::filesystem::remove(std::filesystem::path(out) / f);

  std::cout << "ResChunk demo: built-in synthetic motion (periodic joint rotations of random frequency and phase on a "
               "16-joint stick figure), no files needed\n";
  const train::TrainData data = train::load_train_data(cfg, "");
  std::cout << data.description << "\n";
  train::Trainer trainer(cfg, data);
  const train::RunSummary run = [&] {
    InterruptGuard guard;  // a signal saves the step reached, as in `reschunk train`
    return train::run_training(trainer, out, std::cout, false, caught_signal);
  }();
  if (run.interrupted_by) {
    std::cerr << "reschunk demo: interrupted by " << signal_name(run.interrupted_by) << " at step " << run.steps << "; saved "
              << core::shown_path(run.last_checkpoint) << " (log.csv ends at the same step); no evaluation\n";
    return 128 + run.interrupted_by;
  }

  const std::string ckpt = run.best_checkpoint.empty() ? run.last_checkpoint : run.best_checkpoint;
  eval::CheckpointPredictor model(io::read_checkpoint_file(ckpt), eval::NoisePath::Deterministic);
  const motion::MotionSet test = train::synthetic_test_set(cfg.train);
  const train::SyntheticWindows windows = train::synthetic_test_windows(test, data.windows);
  const eval::EvalResult r_model = train::evaluate_synthetic(windows, &model);
  const eval::EvalResult r_zero = train::evaluate_synthetic(windows, nullptr);
  std::cout << "\nheld-out synthetic motion (" << test.sequences.size() << " unseen sequences, " << windows.x.dim(0)
            << " windows), mpjpe_mm over 16 joints, root rotation zeroed; model " << ckpt << "\n\n"
            << "ResChunk:\n\n" << eval::markdown_table(r_model) << "\nzero-velocity baseline:\n\n"
            << eval::markdown_table(r_zero) << "\n";

  // Figure: window 0, the last observed frames and the predicted ones at the reported horizons.
  core::Tensor pred = model.predict(windows.x.reshaped({windows.x.dim(0), windows.x.dim(1), windows.x.dim(2)}), 25);
  const int64_t K = windows.x.dim(1), T = windows.x.dim(2);
  auto frame_of = [&](const core::Tensor& t, int64_t n, int64_t f) {
    std::vector<float> v(static_cast<size_t>(K));
    for (int64_t k = 0; k < K; ++k) v[static_cast<size_t>(k)] = t[(n * K + k) * t.dim(2) + f];
    return train::synthetic_positions(v.data());
  };
  std::vector<viz::FigureColumn> cols;
  for (int64_t back : {8, 4, 0}) {
    viz::FigureColumn c;
    c.ground_truth = frame_of(windows.x, 0, T - 1 - back);
    c.label = back == 0 ? "0 ms" : "-" + std::to_string(back * 40) + " ms";
    c.observed = true;
    cols.push_back(c);
  }
  for (int k : r_model.horizon_frames) {
    viz::FigureColumn c;
    c.ground_truth = frame_of(windows.y, 0, k);
    c.prediction = frame_of(pred, 0, k);
    c.label = std::to_string((k + 1) * 40) + " ms";
    cols.push_back(c);
  }
  viz::FigureOptions fo;
  fo.title = "demo: held-out synthetic window 0 (ground truth vs ResChunk)";
  const std::string fig = (std::filesystem::path(out) / "prediction.svg").string();
  io::write_file_atomic(fig, viz::render_sequences(train::synthetic_skeleton(), cols, fo));
  std::cout << "wrote " << fig << ", " << (std::filesystem::path(out) / "loss.svg").string() << ", "
            << (std::filesystem::path(out) / "log.csv").string() << "\n";

  const double a = mean(r_model.average), z = mean(r_zero.average);
  std::printf("demo model_mpjpe_mm=%.2f zero_velocity_mpjpe_mm=%.2f\n", a, z);
  return 0;
}

}  // namespace rc::app
