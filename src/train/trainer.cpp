// Training step, validation, checkpoint state and the run loop (see trainer.hpp).
#include "train/trainer.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <ostream>
#include <sstream>
#include <vector>

#include "autodiff/var.hpp"
#include "core/error.hpp"
#include "core/quote.hpp"
#include "core/rng.hpp"
#include "run/checkpoint.hpp"
#include "train/loss_log.hpp"
#include "train/loss_plot.hpp"

namespace rc::train {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

constexpr uint64_t kValidationSeed = 0x76616C6964ull;  // fixed: every epoch scores the same sub-windows

// The first line where two formatted configs differ, for error messages.
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  while (true) {
    const bool ga = static_cast<bool>(std::getline(sa, la));
    const bool gb = static_cast<bool>(std::getline(sb, lb));
    if (!ga && !gb) return "";
    if (la != lb || ga != gb) return "checkpoint " + core::quote_untrusted(la, 80) + " vs requested " + core::quote_untrusted(lb, 80);
  }
}

std::string hms(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--:--";
  const long long t = static_cast<long long>(s + 0.5);
  char b[32];
  std::snprintf(b, sizeof b, "%02lld:%02lld:%02lld", t / 3600, (t / 60) % 60, t % 60);
  return b;
}

std::string g4(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

}  // namespace

// ---- Trainer ----------------------------------------------------------------------------------

Trainer::Trainer(const run::RunConfig& cfg, const TrainData& data)
    : cfg_(cfg), data_(&data), noise_rng_(core::splitmix64_first(cfg.train.seed ^ 0x6E6F697365ull)),
      sampler_seed_(core::splitmix64_first(cfg.train.seed ^ 0x73616D706C6572ull)), early_(cfg.train.patience) {
  run::validate_train_options(cfg_.train, "training options: ");
  cfg_.model.validate(cfg_.train.batch, /*training=*/true);
  model_ = std::make_unique<model::ResChunk>(cfg_.model, cfg_.train.seed);
  for (auto& [name, var] : model_->named_parameters()) {
    param_names_.push_back(name);
    params_.push_back(var);
  }
  nn::AdamConfig ac;
  ac.lr = cfg_.train.lr;
  ac.beta1 = cfg_.train.beta1;
  ac.beta2 = cfg_.train.beta2;
  ac.eps = cfg_.train.adam_eps;
  ac.weight_decay = cfg_.train.weight_decay;
  adam_ = std::make_unique<nn::Adam>(params_, ac);
  if (data.train.channels != cfg_.model.nodes())
    rc::fail("training data have " + std::to_string(data.train.channels) + " channels, the model expects " +
             std::to_string(cfg_.model.nodes()));
  sampler_ = std::make_unique<motion::WindowSampler>(data.train, data.windows, sampler_seed_);
  steps_per_epoch_ = cfg_.train.steps_per_epoch > 0 ? cfg_.train.steps_per_epoch : sampler_->batches_per_epoch(cfg_.train.batch);
}

Trainer::~Trainer() = default;

StepResult Trainer::step() {
  const auto t0 = Clock::now();
  motion::WindowBatch batch = sampler_->next(cfg_.train.batch);
  samples_drawn_ += cfg_.train.batch;
  adam_->zero_grad();
  model::ResChunk::Output out = model_->forward(batch.x, &batch.y, /*training=*/true, noise_rng_);
  StepResult r;
  r.loss = out.loss.value().item();
  r.kl = out.kl.defined() ? out.kl.value().item() : 0.0;
  r.nll_1 = out.nll_1.value().item();
  r.nll_2 = out.nll_2.defined() ? out.nll_2.value().item() : 0.0;
  if (!std::isfinite(r.loss)) {
    ad::tape().clear();
    rc::fail("training diverged at step " + std::to_string(steps_ + 1) + ": loss = " + g4(r.loss) +
             " (last good state: the latest checkpoint)");
  }
  ad::backward(out.loss);
  if (cfg_.train.grad_clip_value > 0) nn::clip_grad_value(params_, static_cast<float>(cfg_.train.grad_clip_value));
  adam_->step();
  ++steps_;
  r.seconds = seconds_since(t0);
  elapsed_s_ += r.seconds;
  return r;
}

ValidationResult Trainer::validate() {
  const auto t0 = Clock::now();
  ad::NoGradGuard no_grad;
  motion::WindowSampler val(data_->validation, validation_windows(data_->windows), kValidationSeed);
  core::Rng rng(kValidationSeed);
  int64_t total = val.num_records();
  if (cfg_.train.val_samples > 0 && cfg_.train.val_samples < total) total = cfg_.train.val_samples;
  ValidationResult r;
  int64_t batches = 0;
  double nll1 = 0, nll2 = 0, kl = 0;
  for (int64_t done = 0; done < total;) {
    const int64_t b = std::min<int64_t>(cfg_.train.batch, total - done);
    motion::WindowBatch batch = val.next(b);
    model::ResChunk::Output out = model_->forward(batch.x, &batch.y, /*training=*/false, rng);
    nll1 += out.nll_1.value().item();
    if (out.nll_2.defined()) nll2 += out.nll_2.value().item();
    if (out.kl.defined()) kl += out.kl.value().item();
    done += b;
    ++batches;
  }
  r.samples = total;
  r.nll_1_per_sample = nll1 / static_cast<double>(total);
  r.nll_2_per_sample = nll2 / static_cast<double>(total);
  r.kl = batches ? kl / static_cast<double>(batches) : 0.0;
  r.seconds = seconds_since(t0);
  return r;
}

uint64_t Trainer::sampler_fingerprint() const {
  uint64_t h = 0xCBF29CE484222325ull;  // FNV-1a over the epoch's record order
  auto mix = [&](int64_t v) {
    for (int i = 0; i < 8; ++i) {
      h ^= static_cast<uint64_t>(v >> (8 * i)) & 0xFF;
      h *= 0x100000001B3ull;
    }
  };
  for (const auto& r : sampler_->records()) {
    mix(r.sequence);
    mix(r.start);
    mix(r.length);
  }
  mix(sampler_->epoch());
  return h;
}

void Trainer::skip_samples(int64_t n) {
  // The sampler's draws depend only on how many samples were taken, not on the batch sizes.
  while (n > 0) {
    const int64_t b = std::min<int64_t>(n, 4096);
    sampler_->next(b);
    n -= b;
  }
}

core::Bundle Trainer::save() const {
  core::Bundle f;
  run::put_model(f, cfg_, *model_, run::kKindTraining);
  f.set_i64_scalar("adam/step_count", adam_->step_count);
  f.set("adam/param_steps", core::IntTensor({static_cast<int64_t>(params_.size())}, adam_->param_steps()));
  for (size_t i = 0; i < params_.size(); ++i) {
    f.set("adam/exp_avg/" + param_names_[i], adam_->exp_avg()[i]);
    f.set("adam/exp_avg_sq/" + param_names_[i], adam_->exp_avg_sq()[i]);
  }
  const auto s = noise_rng_.state();
  f.set_u64("rng/noise", {s[0], s[1], s[2], s[3]});
  f.set_u64("sampler/seed", {sampler_seed_});
  f.set_i64_scalar("sampler/samples_drawn", samples_drawn_);
  f.set_i64_scalar("sampler/epoch", sampler_->epoch());
  f.set_u64("sampler/fingerprint", {sampler_fingerprint()});
  f.set_i64_scalar("progress/step", steps_);
  f.set_i64_scalar("progress/steps_per_epoch", steps_per_epoch_);
  f.set_u64("progress/elapsed_s", {std::bit_cast<uint64_t>(elapsed_s_)});
  f.set_u64("early_stopping/best", {std::bit_cast<uint64_t>(early_.best())});
  f.set_i64_scalar("early_stopping/best_epoch", early_.best_epoch());
  f.set_i64_scalar("early_stopping/bad_epochs", early_.bad_epochs());
  return f;
}

namespace {

// The training state a crafted checkpoint could make absurd behind a valid CRC: every stored
// weight, statistic and moment finite, variances and second moments non-negative, counters
// non-negative. rc::Error names the entry.
void check_training_state(const core::Bundle& f) {
  auto ends_with = [](const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
  };
  for (const std::string& name : f.names()) {
    const bool model = name.rfind("model/", 0) == 0, adam = name.rfind("adam/", 0) == 0;
    if (!model && !adam) continue;
    if (f.has_f32(name)) {
      const bool non_negative = ends_with(name, "running_var") || name.rfind("adam/exp_avg_sq/", 0) == 0;
      const core::Tensor& t = f.f32(name);
      for (int64_t i = 0; i < t.numel(); ++i)
        if (!std::isfinite(t[i]) || (non_negative && t[i] < 0))
          rc::fail(f.source + ": inconsistent checkpoint: " + core::quote_untrusted(name, 120) + " element " + std::to_string(i) + " is " +
                   std::to_string(t[i]) + ", expected a finite" + (non_negative ? " non-negative" : "") + " value");
    } else if (f.has_i64(name)) {
      const core::IntTensor& t = f.i64(name);
      for (int64_t i = 0; i < t.numel(); ++i)
        if (t[i] < 0)
          rc::fail(f.source + ": inconsistent checkpoint: " + core::quote_untrusted(name, 120) + " element " + std::to_string(i) + " is " +
                   std::to_string(t[i]) + ", expected a non-negative count");
    }
  }
}

}  // namespace

void Trainer::load(const core::Bundle& f) {
  const std::string& src = f.source;
  check_training_state(f);
  const run::RunConfig stored = run::checkpoint_config(f);
  if (f.text("kind") != run::kKindTraining)
    rc::fail(src + ": a weights-only checkpoint (kind " + core::quote_untrusted(f.text("kind")) + ") cannot be resumed; use it with predict / eval");
  // Everything that shapes the trajectory must match; run-length options may change, and so
  // may the learning rate: resuming with another --lr is one stage of a step schedule.
  run::RunConfig a = stored, b = cfg_;
  for (run::RunConfig* c : {&a, &b}) {
    c->train.lr = 0;
    c->train.epochs = 1;
    c->train.max_steps = 0;
    c->train.time_limit_s = 0;
    c->train.log_every = 1;
    c->train.checkpoint_every = 0;
    c->train.patience = 0;
  }
  const std::string diff = first_difference(run::format_run_config(a), run::format_run_config(b));
  if (!diff.empty()) rc::fail(src + ": checkpoint was written by a run with another configuration: " + diff);

  run::load_model_state(f, *model_);
  resumed_from_lr_ = stored.train.lr;

  const int64_t step = f.i64_scalar("progress/step");
  const int64_t adam_steps = f.i64_scalar("adam/step_count");
  // Bounded so that step * batch cannot overflow and resuming cannot mean skipping for ever.
  if (step < 0 || step > (int64_t{1} << 40) / cfg_.train.batch)
    rc::fail(src + ": inconsistent checkpoint: progress/step = " + std::to_string(step));
  if (adam_steps != step)
    rc::fail(src + ": inconsistent checkpoint: adam/step_count = " + std::to_string(adam_steps) + " but progress/step = " +
             std::to_string(step));
  const core::IntTensor& ps = f.i64("adam/param_steps");
  if (ps.numel() != static_cast<int64_t>(params_.size()))
    rc::fail(src + ": inconsistent checkpoint: adam/param_steps has " + std::to_string(ps.numel()) + " entries, the model has " +
             std::to_string(params_.size()) + " parameters");
  std::vector<core::Tensor> m, v;
  for (size_t i = 0; i < params_.size(); ++i) {
    if (ps[static_cast<int64_t>(i)] < 0 || ps[static_cast<int64_t>(i)] > step)
      rc::fail(src + ": inconsistent checkpoint: Adam step count " + std::to_string(ps[static_cast<int64_t>(i)]) + " of '" +
               param_names_[i] + "' outside [0, " + std::to_string(step) + "]");
    auto moment = [&](const std::string& entry) {
      const core::Tensor& t = f.f32(entry);
      if (t.shape() != params_[i].shape())
        rc::fail(src + ": inconsistent checkpoint: " + core::quote_untrusted(entry, 80) + " has shape " + core::shape_str(t.shape()) +
                 ", the parameter has " + core::shape_str(params_[i].shape()));
      return t;
    };
    m.push_back(moment("adam/exp_avg/" + param_names_[i]));
    v.push_back(moment("adam/exp_avg_sq/" + param_names_[i]));
  }
  for (const auto& name : f.names())
    if (name.rfind("adam/exp_avg", 0) == 0) {
      const std::string p = name.substr(name.find('/', 5) + 1);
      bool known = false;
      for (const auto& n : param_names_) known = known || n == p;
      if (!known) rc::fail(src + ": checkpoint entry " + core::quote_untrusted(name, 120) + " names no parameter of the model");
    }
  adam_->set_state(std::move(m), std::move(v), std::vector<int64_t>(ps.values().begin(), ps.values().end()), adam_steps);

  const auto& rs = f.u64("rng/noise");
  if (rs.size() != 4 || (rs[0] | rs[1] | rs[2] | rs[3]) == 0)
    rc::fail(src + ": inconsistent checkpoint: rng/noise must hold 4 words, not all zero");
  noise_rng_.set_state({rs[0], rs[1], rs[2], rs[3]});

  const auto& seed = f.u64("sampler/seed");
  if (seed.size() != 1 || seed[0] != sampler_seed_)
    rc::fail(src + ": inconsistent checkpoint: sampler/seed does not derive from the configured seed " + std::to_string(cfg_.train.seed));
  const int64_t drawn = f.i64_scalar("sampler/samples_drawn");
  if (drawn != step * cfg_.train.batch)
    rc::fail(src + ": inconsistent checkpoint: sampler/samples_drawn = " + std::to_string(drawn) + " but " + std::to_string(step) +
             " steps of batch " + std::to_string(cfg_.train.batch) + " draw " + std::to_string(step * cfg_.train.batch));
  const int64_t spe = f.i64_scalar("progress/steps_per_epoch");
  if (spe != steps_per_epoch_)
    rc::fail(src + ": the training data differ from the checkpoint's: " + std::to_string(spe) + " steps per epoch then, " +
             std::to_string(steps_per_epoch_) + " now (another data folder?)");
  sampler_ = std::make_unique<motion::WindowSampler>(data_->train, data_->windows, sampler_seed_);
  skip_samples(drawn);
  samples_drawn_ = drawn;
  if (sampler_->epoch() != f.i64_scalar("sampler/epoch") || f.u64("sampler/fingerprint").size() != 1 ||
      f.u64("sampler/fingerprint")[0] != sampler_fingerprint())
    rc::fail(src + ": the training windows differ from the checkpoint's (sampler position fingerprint mismatch): another data folder or changed files?");
  steps_ = step;

  const auto& el = f.u64("progress/elapsed_s");
  elapsed_s_ = el.size() == 1 ? std::bit_cast<double>(el[0]) : 0.0;
  if (!std::isfinite(elapsed_s_) || elapsed_s_ < 0)
    rc::fail(src + ": inconsistent checkpoint: progress/elapsed_s = " + std::to_string(elapsed_s_) + ", expected finite seconds >= 0");
  const auto& best = f.u64("early_stopping/best");
  const int64_t bad = f.i64_scalar("early_stopping/bad_epochs"), best_epoch = f.i64_scalar("early_stopping/best_epoch");
  const int64_t epochs_done = step / steps_per_epoch_;
  if (best.size() != 1 || bad < 0 || bad > epochs_done)
    rc::fail(src + ": inconsistent checkpoint: early_stopping/bad_epochs = " + std::to_string(bad) + ", expected 0 .. " +
             std::to_string(epochs_done) + " (the epochs done)");
  // Before the first validation the best is +inf at epoch -1; after it, a finite value at an epoch done.
  const double best_value = std::bit_cast<double>(best[0]);
  const bool none_yet = best_epoch == -1 && best_value == std::numeric_limits<double>::infinity();
  if (!none_yet && (!std::isfinite(best_value) || best_epoch < 0 || best_epoch > epochs_done))
    rc::fail(src + ": inconsistent checkpoint: early_stopping/best = " + std::to_string(best_value) + " at early_stopping/best_epoch = " +
             std::to_string(best_epoch) + ", expected a finite value at an epoch in 0 .. " + std::to_string(epochs_done) +
             " (or +inf at -1 before any validation)");
  early_.restore(best_value, best_epoch, static_cast<int>(bad));
}

// ---- run loop ---------------------------------------------------------------------------------

namespace {

// The run folder's files and when they are written: last.ckpt and loss.svg after every
// validation, every checkpoint_every steps and at the end; best.ckpt on a new best validation.
class RunFiles {
 public:
  RunFiles(const std::string& run_dir, bool resumed, RunSummary& summary)
      : dir_(run_dir), log_(path("log.csv")), svg_(path("loss.svg")), last_(path("last.ckpt")), best_(path("best.ckpt")),
        s_(summary) {
    std::filesystem::create_directories(run_dir);
    if (resumed && std::filesystem::exists(best_)) s_.best_checkpoint = best_;
  }
  void save_last(const Trainer& tr, const LossLog& log_rows, const std::string& title) {
    io::write_checkpoint_file(last_, tr.save());
    write_loss_curve_svg(svg_, log_rows.rows(), title);
    s_.last_checkpoint = last_;
    saved_now_ = true;
  }
  void save_best(const Trainer& tr) {
    io::write_checkpoint_file(best_, tr.save());
    s_.best_checkpoint = best_;
  }
  // Whether the newest state is on disk as last.ckpt (so the end of the run need not save again).
  bool saved_now() const { return saved_now_; }
  void stepped() { saved_now_ = false; }
  const std::string& log_path() const { return log_; }

 private:
  std::string path(const char* name) const { return (std::filesystem::path(dir_) / name).string(); }
  std::string dir_, log_, svg_, last_, best_;
  RunSummary& s_;
  bool saved_now_ = false;
};

// Why the run stops before its next step, or "" to go on; sets s.interrupted_by on a signal.
std::string stop_before_step(const Trainer& tr, const run::TrainOptions& opt, double session_train_s,
                             const std::function<int()>& interrupted, RunSummary& s) {
  if (opt.max_steps > 0 && tr.steps_done() >= opt.max_steps) return "max_steps reached";
  if (tr.epoch() >= opt.epochs) return "epoch limit reached";
  if (opt.time_limit_s > 0 && session_train_s >= opt.time_limit_s) return "time limit reached";
  if (interrupted) {
    if (const int sig = interrupted()) {
      s.interrupted_by = sig;
      return "interrupted";
    }
  }
  return "";
}

// The median of a run's step times without its first step (which fills the heap).
double median_step(std::vector<double> seconds) {
  if (seconds.size() > 1) seconds.erase(seconds.begin());
  if (seconds.empty()) return 0.0;
  std::sort(seconds.begin(), seconds.end());
  const size_t n = seconds.size();
  return n % 2 ? seconds[n / 2] : 0.5 * (seconds[n / 2 - 1] + seconds[n / 2]);
}

void print_start(std::ostream& out, const Trainer& tr, int64_t planned, bool resumed) {
  const run::TrainOptions& opt = tr.config().train;
  out << "training " << opt.dataset << " (" << opt.protocol << " protocol), " << tr.config().model.summary() << "\n"
      << "  batch " << opt.batch << ", " << tr.steps_per_epoch() << " steps per epoch, up to " << planned << " steps"
      << (resumed ? ", resumed at step " + std::to_string(tr.steps_done()) : std::string()) << ", lr " << opt.lr;
  if (resumed && tr.resumed_from_lr() != opt.lr) out << " (the checkpoint's run used lr " << tr.resumed_from_lr() << ")";
  out << "\n";
  out.flush();
}

void print_validation(std::ostream& out, const Trainer& tr, const ValidationResult& v, bool best) {
  out << "epoch " << tr.epoch() << " done | validation nll_1/sample " << g4(v.nll_1_per_sample) << " (kl " << g4(v.kl) << ", "
      << v.samples << " windows, " << g4(v.seconds) << " s)" << (best ? " | new best" : "") << " | no improvement for "
      << tr.early_stopping().bad_epochs();
  const int patience = tr.config().train.patience;
  if (patience > 0) {
    out << "/" << patience << " epochs\n";
  } else {
    out << " epochs (early stopping off)\n";
  }
  out.flush();
}

void print_summary(std::ostream& out, const RunSummary& s, int64_t batch, const std::string& run_dir) {
  out << "stopped: " << s.stop_reason << " after " << s.steps << " steps (" << s.epochs << " epochs), training time "
      << hms(s.train_seconds) << ", " << g4(s.samples_per_s) << " samples/s\n"
      << "  throughput " << g4(s.wall_samples_per_s) << " samples/s of wall clock (data, validation, logging and"
      << " checkpoints included); the median step, " << g4(1e3 * s.median_step_s) << " ms, implies "
      << g4(s.implied_samples_per_s) << " samples/s (as `reschunk bench train --batch " << batch << "` measures)\n"
      << "  last checkpoint " << s.last_checkpoint << "\n";
  if (s.interrupted_by)
    out << "  saved " << s.last_checkpoint << " at step " << s.steps << " (weights, Adam state, RNG and sampler position);"
        << " continue with: reschunk train --out " << run_dir << " --resume\n";
  if (!s.best_checkpoint.empty())
    out << "  best checkpoint " << s.best_checkpoint << " (epoch " << s.best_epoch << ", validation nll_1/sample " << g4(s.best_val_nll_1)
        << ")\n";
  out.flush();
}

// Progress lines: throughput over the steps since the last line, ETA from this invocation's mean.
class ProgressPrinter {
 public:
  ProgressPrinter(std::ostream& out, const Trainer& tr, int64_t planned)
      : out_(out), tr_(tr), planned_(planned), first_step_(tr.steps_done()) {}
  void step(const StepResult& r, int64_t epoch) {
    session_s_ += r.seconds;
    window_s_ += r.seconds;
    ++window_steps_;
    const run::TrainOptions& opt = tr_.config().train;
    if (tr_.steps_done() % opt.log_every != 0 && tr_.steps_done() != first_step_ + 1) return;
    const double sps = static_cast<double>(window_steps_ * opt.batch) / std::max(window_s_, 1e-9);
    const double per_step = session_s_ / static_cast<double>(tr_.steps_done() - first_step_);
    out_ << "epoch " << epoch + 1 << " step " << tr_.steps_done() << "/" << planned_ << " | " << g4(sps) << " samples/s | kl "
         << g4(r.kl) << " nll_1 " << g4(r.nll_1) << " nll_2 " << g4(r.nll_2) << " loss " << g4(r.loss) << " | ETA "
         << hms(per_step * static_cast<double>(planned_ - tr_.steps_done())) << "\n";
    out_.flush();
    window_s_ = 0;
    window_steps_ = 0;
  }
  double session_seconds() const { return session_s_; }

 private:
  std::ostream& out_;
  const Trainer& tr_;
  int64_t planned_, first_step_;
  double session_s_ = 0, window_s_ = 0;
  int64_t window_steps_ = 0;
};

}  // namespace

RunSummary run_training(Trainer& tr, const std::string& run_dir, std::ostream& out, bool resumed,
                        const std::function<int()>& interrupted) {
  const run::TrainOptions& opt = tr.config().train;
  RunSummary s;
  RunFiles files(run_dir, resumed, s);
  LossLog log(files.log_path(), resumed ? tr.steps_done() : -1);
  const std::string title = "ResChunk " + opt.dataset + " (" + tr.config().model.summary() + ")";
  int64_t planned = opt.epochs * tr.steps_per_epoch();
  if (opt.max_steps > 0) planned = std::min(planned, opt.max_steps);
  const int64_t first_step = tr.steps_done();
  print_start(out, tr, planned, resumed);

  ProgressPrinter progress(out, tr, planned);
  std::vector<double> step_seconds;  // this invocation's steps, for the median
  step_seconds.reserve(size_t(std::clamp<int64_t>(planned - first_step, 0, 1 << 20)));
  const auto loop_t0 = Clock::now();
  while ((s.stop_reason = stop_before_step(tr, opt, progress.session_seconds(), interrupted, s)).empty()) {
    files.stepped();
    const StepResult r = tr.step();
    step_seconds.push_back(r.seconds);
    const int64_t epoch = (tr.steps_done() - 1) / tr.steps_per_epoch();
    log.append(LogRow{"train", epoch, tr.steps_done(), opt.batch, tr.elapsed_s(), r.kl, r.nll_1, r.nll_2, r.loss,
                      r.nll_1 / static_cast<double>(opt.batch)});
    progress.step(r, epoch);
    if (tr.steps_done() % tr.steps_per_epoch() == 0) {
      const ValidationResult v = tr.validate();
      log.append(LogRow{"val", tr.epoch(), tr.steps_done(), v.samples, tr.elapsed_s(), v.kl, v.nll_1_per_sample,
                        v.nll_2_per_sample, v.kl + v.nll_1_per_sample + v.nll_2_per_sample, v.nll_1_per_sample});
      const bool best = tr.early_stopping().update(v.nll_1_per_sample, tr.epoch());
      print_validation(out, tr, v, best);
      if (best) files.save_best(tr);
      files.save_last(tr, log, title);
      if (tr.early_stopping().should_stop()) { s.stop_reason = "early stopping"; break; }
    } else if (opt.checkpoint_every > 0 && tr.steps_done() % opt.checkpoint_every == 0) {
      files.save_last(tr, log, title);
    }
  }
  if (!files.saved_now()) files.save_last(tr, log, title);

  const double loop_s = seconds_since(loop_t0);
  const double session_s = progress.session_seconds();
  const double session_samples = static_cast<double>((tr.steps_done() - first_step) * opt.batch);
  s.steps = tr.steps_done();
  s.epochs = tr.epoch();
  s.train_seconds = tr.elapsed_s();
  s.samples_per_s = session_s > 0 ? session_samples / session_s : 0.0;
  s.wall_samples_per_s = loop_s > 0 ? session_samples / loop_s : 0.0;
  s.median_step_s = median_step(std::move(step_seconds));
  s.implied_samples_per_s = s.median_step_s > 0 ? static_cast<double>(opt.batch) / s.median_step_s : 0.0;
  s.best_val_nll_1 = tr.early_stopping().best();
  s.best_epoch = tr.early_stopping().best_epoch();
  print_summary(out, s, opt.batch, run_dir);
  return s;
}

}  // namespace rc::train
