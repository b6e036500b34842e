// `reschunk train`: trains ResChunk (docs/training.md). Configuration precedence: the authors'
// defaults for the dataset < --config FILE (key = value) < the flags below. Writes
// RUN_DIR/log.csv, RUN_DIR/loss.svg, RUN_DIR/last.ckpt and RUN_DIR/best.ckpt; --resume continues
// RUN_DIR/last.ckpt exactly where it stopped (only run-length flags may change then).
// SIGINT / SIGTERM / SIGHUP / SIGPIPE during training: the handler only records the signal; the
// training loop sees it between steps, writes last.ckpt at the step reached and the command exits
// 128 + the signal (app/interrupt_guard.hpp). A refused command writes nothing: everything it
// reads (checkpoint, config, log.csv) is validated before the first write.
//   reschunk train --dataset cmu --data build/data --out runs/cmu
#include <filesystem>
#include <iostream>

#include "app/commands.hpp"
#include "app/flags.hpp"
#include "app/heap_policy.hpp"
#include "app/interrupt_guard.hpp"
#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/quote.hpp"
#include "io/atomic_file.hpp"
#include "io/config_file.hpp"
#include "run/checkpoint.hpp"
#include "run/run_config.hpp"
#include "train/loss_log.hpp"
#include "train/train_data.hpp"
#include "train/trainer.hpp"

namespace rc::app {

namespace {

// The dataset named by --dataset or, failing that, by the config file's `dataset` key.
std::string dataset_of(const Flags& flags) {
  if (flags.has("dataset")) return flags.str("dataset");
  if (flags.has("config")) {
    for (const auto& kv : io::read_key_value_file(flags.str("config")))
      if (kv.key == "dataset") return kv.value;
  }
  fail("--dataset is required (h36m, cmu or synthetic)");
}

void apply_flags(const Flags& flags, run::RunConfig& cfg) {
  run::TrainOptions& t = cfg.train;
  if (flags.has("dataset")) t.dataset = flags.str("dataset");
  if (flags.has("protocol")) t.protocol = flags.str("protocol");
  if (flags.has("epochs")) t.epochs = flags.integer("epochs");
  if (flags.has("batch")) t.batch = flags.integer("batch");
  if (flags.has("lr")) t.lr = flags.number("lr");
  if (flags.has("seed")) {
    const int64_t s = flags.integer("seed");
    if (s < 0) fail("--seed must be >= 0");
    t.seed = static_cast<uint64_t>(s);
  }
  if (flags.has("max-steps")) t.max_steps = flags.integer("max-steps");
  if (flags.has("time-limit")) t.time_limit_s = flags.number("time-limit");
  if (flags.has("val-samples")) t.val_samples = flags.integer("val-samples");
  if (flags.has("steps-per-epoch")) t.steps_per_epoch = flags.integer("steps-per-epoch");
  if (flags.has("checkpoint-every")) t.checkpoint_every = flags.integer("checkpoint-every");
  if (flags.has("log-every")) t.log_every = flags.integer("log-every");
  if (t.max_steps < 0 || t.val_samples < 0 || t.steps_per_epoch < 0 || t.checkpoint_every < 0 || t.log_every < 1 ||
      t.time_limit_s < 0)
    fail("--max-steps, --val-samples, --steps-per-epoch, --checkpoint-every, --time-limit must be >= 0 and --log-every >= 1");
  run::validate_train_options(t, "reschunk train: ");
}

}  // namespace

int cmd_train(const Args& args) {
  Flags flags("reschunk train");
  flags.add("dataset", "h36m, cmu or synthetic (built-in procedural motion, no files)");
  flags.add("data", "data folder: the unpacked root (holding h36m/ and cmu/) or the dataset folder", "");
  flags.add("out", "run folder for log.csv, loss.svg, last.ckpt, best.ckpt");
  flags.add("config", "key = value config file (docs/training.md), applied before the flags");
  flags.add("protocol", "paper (stride 10, S11 validation) or authors (stride 1, S11 trained, S5 validation)");
  flags.add("epochs", "maximum number of epochs (default 1000; early stopping usually ends earlier)");
  flags.add("batch", "batch size (default 128)");
  flags.add("lr", "Adam learning rate (default 2e-4)");
  flags.add("seed", "seed of initial weights, noise and data order (default 0)");
  flags.add("max-steps", "stop after this many optimiser steps in total (0 = no limit)");
  flags.add("time-limit", "stop after this many seconds of training in this invocation (0 = no limit)");
  flags.add("val-samples", "validation windows per epoch (0 = all)");
  flags.add("steps-per-epoch", "optimiser steps per epoch (0 = one pass over the training windows)");
  flags.add("checkpoint-every", "also write last.ckpt every N steps (0 = at epoch ends)");
  flags.add("log-every", "progress line every N steps (default 10)");
  add_thread_flag(flags);
  flags.add_bool("resume", "continue RUN_DIR/last.ckpt (same configuration; run-length flags may change)");
  if (!flags.parse(args)) return 0;
  const std::string run_dir = flags.str("out");
  const bool resume = flags.flag("resume");
  // Before anything is read or built: the run folder must be a folder (or not exist yet).
  core::check_output_folder(run_dir, "a run folder for --out");

  run::RunConfig cfg;
  core::Bundle ckpt;
  const std::string last = (std::filesystem::path(run_dir) / "last.ckpt").string();
  if (resume) {
    if (!std::filesystem::exists(last)) fail("--resume: no checkpoint " + core::shown_path(last));
    ckpt = io::read_checkpoint_file(last);
    cfg = run::checkpoint_config(ckpt);
    if (flags.has("config")) run::apply_config_file(flags.str("config"), cfg);
  } else {
    if (std::filesystem::exists(last))
      fail("" + last + " exists; pass --resume to continue that run or choose another --out");
    cfg = run::default_run_config(dataset_of(flags));
    if (flags.has("config")) run::apply_config_file(flags.str("config"), cfg);
  }
  apply_flags(flags, cfg);
  cfg.model.validate(cfg.train.batch, /*training=*/true);

  keep_freed_memory();  // steps reuse the heap pages of the previous one, as in `bench train`
  const train::TrainData data = train::load_train_data(cfg, flags.str("data"));
  std::cout << data.description << "\n";
  train::Trainer trainer(cfg, data);
  if (resume) {
    trainer.load(ckpt);
    // The log is rewritten up to the checkpoint's step once training starts: read it now, so a
    // malformed one is refused before anything in the run folder changes.
    const std::string log = (std::filesystem::path(run_dir) / "log.csv").string();
    if (std::filesystem::exists(log)) train::read_log(log);
    for (const char* name : {"last.ckpt", "best.ckpt", "log.csv", "loss.svg", "config.cfg"})  // what a run writes
      if (const int n = io::remove_stale_temporaries((std::filesystem::path(run_dir) / name).string()))
        std::cout << "removed " << n << " temporary file(s) of " << name << " that an earlier killed run left\n";
  }
  std::filesystem::create_directories(run_dir);
  io::write_file_atomic((std::filesystem::path(run_dir) / "config.cfg").string(), run::format_run_config(cfg));
  // Handlers only from here: before training starts there is nothing to save, and a signal
  // keeps its default effect.
  InterruptGuard guard;
  const train::RunSummary s =
      train::run_training(trainer, run_dir, std::cout, resume, caught_signal);
  if (s.interrupted_by) {
    std::cerr << "reschunk train: interrupted by " << signal_name(s.interrupted_by) << " at step " << s.steps << "; saved "
              << core::shown_path(s.last_checkpoint) << "; resume with: reschunk train --out " << core::shown_path(run_dir)
              << " --resume\n";
    return 128 + s.interrupted_by;  // the shell's convention: 130 SIGINT, 143 SIGTERM, 129 SIGHUP, 141 SIGPIPE
  }
  return 0;
}

}  // namespace rc::app
