// Training loop: resuming continues the identical trajectory (N steps straight == N/2 + save +
// load + N/2, every parameter, buffer and Adam moment bit for bit), and the checks that refuse
// checkpoints that do not fit (wrong shape, inconsistent counters, other configuration).
#include "train/trainer.hpp"

#include <gtest/gtest.h>

#include <limits>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "core/error.hpp"
#include "core/thread_pool.hpp"
#include "motion/temp_dir.hpp"
#include "run/checkpoint.hpp"
#include "train/loss_log.hpp"

namespace rc::train {
namespace {

run::RunConfig small_config() {
  run::RunConfig c = run::default_run_config("synthetic");
  c.model.hidden = 8;
  c.model.encoder_hidden = 8;
  c.model.encoder_mlp_hidden = 8;
  c.train.batch = 8;
  c.train.seed = 3;
  c.train.synthetic_train = 6;
  c.train.synthetic_val = 2;
  c.train.synthetic_frames = 100;
  c.train.steps_per_epoch = 3;
  c.train.log_every = 100;
  return c;
}

// Bit-level equality of every model state entry and Adam moment; names the first difference.
std::string first_state_difference(const core::Bundle& a, const core::Bundle& b) {
  for (const auto& name : a.names()) {
    if (name.rfind("model/", 0) != 0 && name.rfind("adam/", 0) != 0 && name.rfind("rng/", 0) != 0) continue;
    if (!b.has(name)) return name + " missing";
    if (a.type(name) == core::EntryType::F32) {
      const auto& x = a.f32(name);
      const auto& y = b.f32(name);
      if (x.shape() != y.shape() || std::memcmp(x.data(), y.data(), sizeof(float) * static_cast<size_t>(x.numel())) != 0)
        return name;
    } else if (a.type(name) == core::EntryType::I64) {
      if (a.i64(name).values() != b.i64(name).values()) return name;
    } else if (a.type(name) == core::EntryType::U64) {
      if (a.u64(name) != b.u64(name)) return name;
    }
  }
  return "";
}

TEST(Trainer, ResumeGivesTheIdenticalTrajectory) {
  const run::RunConfig cfg = small_config();
  const TrainData data = load_train_data(cfg, "");
  const int n = 8;  // crosses two epoch boundaries (3 steps per epoch) and a sampler reshuffle
  Trainer straight(cfg, data);
  std::vector<double> losses_straight;
  for (int i = 0; i < n; ++i) losses_straight.push_back(straight.step().loss);

  std::vector<double> losses_resumed;
  std::vector<uint8_t> bytes;
  {
    Trainer first(cfg, data);
    for (int i = 0; i < n / 2; ++i) losses_resumed.push_back(first.step().loss);
    first.validate();  // must not disturb the trajectory
    bytes = io::encode_checkpoint(first.save());
  }
  Trainer second(cfg, data);
  second.load(io::decode_checkpoint(bytes, "half.ckpt"));
  EXPECT_EQ(second.steps_done(), n / 2);
  for (int i = n / 2; i < n; ++i) losses_resumed.push_back(second.step().loss);

  EXPECT_EQ(losses_resumed, losses_straight);
  const core::Bundle a = straight.save(), b = second.save();
  EXPECT_EQ(first_state_difference(a, b), "");
  EXPECT_EQ(a.i64_scalar("sampler/samples_drawn"), b.i64_scalar("sampler/samples_drawn"));
  EXPECT_EQ(a.u64("sampler/fingerprint"), b.u64("sampler/fingerprint"));
  // The run really moved: the parameters differ from the initial ones.
  Trainer fresh(cfg, data);
  EXPECT_NE(first_state_difference(a, fresh.save()), "");
  EXPECT_GT(losses_straight.front(), 0);
}

// A resume may change the learning rate (one stage of a step schedule). From the same state the
// first step's Adam update is lr * m_hat / (sqrt(v_hat) + eps) with moments that do not depend on
// lr (L2 decay is coupled into the gradient), so halving lr must halve every parameter's update.
TEST(Trainer, ResumeWithAnotherLearningRateScalesTheUpdate) {
  run::RunConfig cfg = small_config();
  cfg.train.lr = 1e-2;
  const TrainData data = load_train_data(cfg, "");
  std::vector<uint8_t> bytes;
  {
    Trainer first(cfg, data);
    for (int i = 0; i < 2; ++i) first.step();
    bytes = io::encode_checkpoint(first.save());
  }
  const core::Bundle start = io::decode_checkpoint(bytes, "run/last.ckpt");
  run::RunConfig half = cfg;
  half.train.lr = 5e-3;
  Trainer same_lr(cfg, data), half_lr(half, data);
  same_lr.load(start);
  half_lr.load(start);
  EXPECT_EQ(same_lr.resumed_from_lr(), 1e-2);
  EXPECT_EQ(half_lr.resumed_from_lr(), 1e-2);
  EXPECT_EQ(same_lr.step().loss, half_lr.step().loss);  // same state, same batch, same noise
  const core::Bundle a = same_lr.save(), b = half_lr.save();
  int64_t moved = 0;
  for (auto& [param, var] : same_lr.model().named_parameters()) {  // parameters, not BatchNorm buffers
    const std::string name = "model/" + param;
    const core::Tensor &p0 = start.f32(name), &pa = a.f32(name), &pb = b.f32(name);
    for (int64_t i = 0; i < p0.numel(); ++i) {
      const double da = static_cast<double>(pa[i]) - p0[i], db = static_cast<double>(pb[i]) - p0[i];
      // Each new value is rounded to float once: half an ulp of a value below 4 in magnitude.
      ASSERT_NEAR(db, 0.5 * da, 1e-6) << name << "[" << i << "]";
      moved += std::abs(da) > 1e-4;
    }
  }
  EXPECT_GT(moved, 1000);  // the step really moved the parameters
}

TEST(Trainer, SameNumbersForAnyThreadCount) {
  const run::RunConfig cfg = small_config();
  const TrainData data = load_train_data(cfg, "");
  auto three_steps = [&](int threads) {
    const core::ScopedThreads scoped(threads);
    Trainer t(cfg, data);
    for (int i = 0; i < 3; ++i) t.step();
    return t.save();
  };
  const core::Bundle one = three_steps(1);
  for (const int threads : {2, 3, 7}) EXPECT_EQ(first_state_difference(one, three_steps(threads)), "") << threads;
}

std::string load_error(const run::RunConfig& cfg, const TrainData& data, const core::Bundle& f) {
  try {
    Trainer t(cfg, data);
    t.load(f);
  } catch (const rc::Error& e) {
    return e.what();
  }
  return "";
}

TEST(Trainer, RefusesCheckpointsThatDoNotFit) {
  const run::RunConfig cfg = small_config();
  const TrainData data = load_train_data(cfg, "");
  Trainer t(cfg, data);
  t.step();
  t.step();
  const core::Bundle good = io::decode_checkpoint(io::encode_checkpoint(t.save()), "run/last.ckpt");
  EXPECT_EQ(load_error(cfg, data, good), "");

  core::Bundle shape = good;
  shape.set("model/start_gcn.gcn.weight", core::Tensor({3, 3}));
  EXPECT_NE(load_error(cfg, data, shape).find("start_gcn.gcn.weight"), std::string::npos) << load_error(cfg, data, shape);

  core::Bundle missing = good;
  missing.erase("model/end_gcn_2.gcn.bias");
  EXPECT_NE(load_error(cfg, data, missing).find("lacks 'model/end_gcn_2.gcn.bias'"), std::string::npos);

  core::Bundle extra = good;
  extra.set("model/gc_block_99.0.gc1.weight", core::Tensor({1}));
  EXPECT_NE(load_error(cfg, data, extra).find("'model/gc_block_99.0.gc1.weight' is not a state of the configured model"),
            std::string::npos);

  core::Bundle steps = good;
  steps.set_i64_scalar("adam/step_count", 5);
  EXPECT_NE(load_error(cfg, data, steps).find("adam/step_count = 5 but progress/step = 2"), std::string::npos);

  core::Bundle moment = good;
  moment.set("adam/exp_avg/end_gcn_2.gcn.bias", core::Tensor({2}));
  EXPECT_NE(load_error(cfg, data, moment).find("'adam/exp_avg/end_gcn_2.gcn.bias' has shape [2]"), std::string::npos);

  core::Bundle drawn = good;
  drawn.set_i64_scalar("sampler/samples_drawn", 17);
  EXPECT_NE(load_error(cfg, data, drawn).find("sampler/samples_drawn = 17"), std::string::npos);

  core::Bundle rng = good;
  rng.set_u64("rng/noise", {0, 0, 0, 0});
  EXPECT_NE(load_error(cfg, data, rng).find("rng/noise"), std::string::npos);

  run::RunConfig other = cfg;
  other.model.hidden = 16;
  EXPECT_NE(load_error(other, data, good).find("another configuration: checkpoint 'hidden = 8' vs requested 'hidden = 16'"),
            std::string::npos)
      << load_error(other, data, good);
  run::RunConfig longer = cfg;
  longer.train.epochs = 7;  // run-length options may change on resume
  longer.train.max_steps = 99;
  EXPECT_EQ(load_error(longer, data, good), "");

  // A crafted training state behind a valid CRC: each refused with the entry named.
  auto with_double = [&](const std::string& entry, double v) {
    core::Bundle b = good;
    uint64_t bits = 0;
    std::memcpy(&bits, &v, 8);
    b.set_u64(entry, {bits});
    return load_error(cfg, data, b);
  };
  for (double v : {std::nan(""), std::numeric_limits<double>::infinity(), -1e300})
    EXPECT_NE(with_double("progress/elapsed_s", v).find("progress/elapsed_s"), std::string::npos) << v;
  EXPECT_NE(with_double("early_stopping/best", std::nan("")).find("early_stopping/best"), std::string::npos);
  core::Bundle best_epoch = good;
  best_epoch.set_i64_scalar("early_stopping/best_epoch", -5);
  EXPECT_NE(load_error(cfg, data, best_epoch).find("early_stopping/best_epoch = -5"), std::string::npos) << load_error(cfg, data, best_epoch);
  int crafted = 0;
  for (const std::string& name : good.names()) {
    const bool var = name.size() > 11 && name.compare(name.size() - 11, 11, "running_var") == 0;
    if (!(var || name.rfind("adam/exp_avg_sq/", 0) == 0) || crafted >= 2) continue;
    core::Bundle b = good;
    core::Tensor t = b.f32(name);
    t[0] = -1.0f;
    b.set(name, t);
    EXPECT_NE(load_error(cfg, data, b).find(name + "' element 0 is -1"), std::string::npos) << load_error(cfg, data, b);
    crafted += var ? 1 : 0;
  }
  EXPECT_GE(crafted, 1) << "no running_var entry in the checkpoint";
  for (const std::string& name : good.names()) {
    if (name.rfind("model/", 0) != 0 || !good.has_i64(name)) continue;
    core::Bundle b = good;
    core::IntTensor t = b.i64(name);
    t[0] = -3;
    b.set(name, t);
    EXPECT_NE(load_error(cfg, data, b).find("expected a non-negative count"), std::string::npos) << name;
    break;
  }

  core::Bundle weights_only;
  weights_only.source = "w.ckpt";
  run::put_model(weights_only, cfg, t.model(), run::kKindModel);
  EXPECT_NE(load_error(cfg, data, weights_only).find("cannot be resumed"), std::string::npos);
}

TEST(Trainer, RunWritesLogCurveAndCheckpoints) {
  run::RunConfig cfg = small_config();
  cfg.train.epochs = 2;
  const TrainData data = load_train_data(cfg, "");
  // A folder of its own: a fixed name under /tmp collides with another run of the suite at the
  // same time (e.g. a cross-target suite under qemu next to the native one).
  const rc::testing::TempDir tmp;
  const std::string dir = tmp.file("run");
  std::ostringstream out;
  Trainer t(cfg, data);
  const RunSummary s = run_training(t, dir, out, false);
  EXPECT_EQ(s.steps, 6);
  EXPECT_EQ(s.stop_reason, "epoch limit reached");
  const auto rows = read_log(dir + "/log.csv");
  ASSERT_EQ(rows.size(), 8u);  // 6 train + 2 val
  EXPECT_EQ(rows[3].kind, "val");
  EXPECT_EQ(rows[3].step, 3);
  EXPECT_TRUE(std::filesystem::exists(dir + "/loss.svg"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/best.ckpt"));
  const core::Bundle last = io::read_checkpoint_file(dir + "/last.ckpt");
  EXPECT_EQ(last.i64_scalar("progress/step"), 6);
  EXPECT_NE(out.str().find("samples/s"), std::string::npos);
  EXPECT_NE(out.str().find("ETA"), std::string::npos);
  // Resume with a longer budget: continues from step 6 and keeps the earlier log rows.
  run::RunConfig more = cfg;
  more.train.epochs = 3;
  Trainer r(more, data);
  r.load(last);
  std::ostringstream out2;
  const RunSummary s2 = run_training(r, dir, out2, true);
  EXPECT_EQ(s2.steps, 9);
  EXPECT_EQ(read_log(dir + "/log.csv").size(), 12u);
}

}  // namespace
}  // namespace rc::train
