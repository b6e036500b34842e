// Run configuration: authors' defaults, config-file overrides, exact round trip through the
// checkpoint text, symbolic fixed groups, and errors naming file and line.
#include "run/run_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "core/error.hpp"

namespace rc::run {
namespace {

TEST(RunConfig, AuthorsDefaults) {
  const RunConfig c = default_run_config("cmu");
  EXPECT_EQ(c.model.num_joints, 24);
  EXPECT_EQ(c.model.stack_blocks, 3);  // gc_block_c.0..2 and end_gcn_1.0..2 in the authors' code
  EXPECT_EQ(c.train.batch, 128);
  EXPECT_DOUBLE_EQ(c.train.lr, 2e-4);
  EXPECT_DOUBLE_EQ(c.train.beta1, 0.9);
  EXPECT_DOUBLE_EQ(c.train.beta2, 0.9999);
  EXPECT_DOUBLE_EQ(c.train.adam_eps, 1e-8);
  EXPECT_DOUBLE_EQ(c.train.weight_decay, 5e-4);
  EXPECT_DOUBLE_EQ(c.train.grad_clip_value, 0.25);
  EXPECT_FLOAT_EQ(c.model.gcn_dropout, 0.3f);
  EXPECT_FLOAT_EQ(c.model.encoder_dropout, 0.3f);
  EXPECT_EQ(c.train.patience, 5);
  EXPECT_EQ(default_run_config("h36m").model.num_joints, 21);
  EXPECT_THROW(default_run_config("mnist"), rc::Error);
}

TEST(RunConfig, RoundTripThroughText) {
  RunConfig c = default_run_config("h36m");
  c.model.hidden = 17;
  c.model.n_chunks = 4;
  c.model.stack_blocks = 5;
  c.model.gumbel_tau = 0.3f;
  c.model.use_pono = false;
  c.model.fixed_labels.assign(21, 1);
  c.model.fixed_labels[3] = 0;
  c.model.residual_mode = model::ResidualMode::ChunkLevel;
  c.train.lr = 1.0 / 3.0;
  c.train.seed = 123456789012345ull;
  c.train.protocol = "authors";
  const std::string text = format_run_config(c);
  const RunConfig d = parse_run_config(text, "ckpt:config");
  EXPECT_EQ(format_run_config(d), text);
  EXPECT_EQ(d.model.hidden, 17);
  EXPECT_EQ(d.model.stack_blocks, 5);
  EXPECT_EQ(d.model.fixed_labels, c.model.fixed_labels);
  EXPECT_EQ(d.model.gumbel_tau, 0.3f);
  EXPECT_EQ(d.train.lr, 1.0 / 3.0);
  EXPECT_EQ(d.train.seed, 123456789012345ull);
  EXPECT_FALSE(d.model.use_pono);
  EXPECT_EQ(d.model.residual_mode, model::ResidualMode::ChunkLevel);
}

TEST(RunConfig, FileOverridesAndSymbolicGroups) {
  const auto path = (std::filesystem::temp_directory_path() / "rc_run_config_test.cfg").string();
  {
    std::ofstream(path) << "# Fixed ablation\nnum_joints = 24\nfixed_labels = limbs_torso\nhidden = 32\n";
  }
  RunConfig c = default_run_config("cmu");
  apply_config_file(path, c);
  EXPECT_EQ(c.model.hidden, 32);
  ASSERT_EQ(c.model.fixed_labels.size(), 24u);
  EXPECT_EQ(c.model.fixed_labels[0], 0);
  EXPECT_EQ(c.model.fixed_labels[2], 1);
  std::filesystem::remove(path);
}

// The message of applying config `text` (read as `source`) to `dataset`'s defaults; "" if accepted.
std::string config_error(const std::string& text, const std::string& dataset, const std::string& source) {
  try {
    RunConfig c = default_run_config(dataset);
    io::KeyValueReader r(io::parse_key_values(text, source), source);
    apply_config(r, c);
  } catch (const rc::Error& e) {
    return e.what();
  }
  return "";
}

TEST(RunConfig, ErrorsNameFileAndLine) {
  auto error_of = [](const std::string& text) { return config_error(text, "h36m", "bad.cfg"); };
  EXPECT_EQ(error_of("hidden = 8\nwidth = 3\n"), "bad.cfg:2: unknown key 'width'");
  EXPECT_EQ(error_of("\nbatch = 1\n"), "bad.cfg:2: key 'batch': expected an integer in [2, 65536], found '1'");
  EXPECT_EQ(error_of("use_pono = maybe\n"), "bad.cfg:1: key 'use_pono': expected true or false, found 'maybe'");
  EXPECT_EQ(error_of("stack_blocks = 0\n"), "bad.cfg:1: key 'stack_blocks': expected an integer in [1, 256], found '0'");
  EXPECT_EQ(error_of("fixed_labels = 0,1\n"), "bad.cfg:1: fixed_labels has 2 labels, num_joints is 21");
  EXPECT_NE(error_of("num_joints = 5\nfixed_labels = limbs_torso\n").find("bad.cfg:2: fixed_labels = limbs_torso is defined for"),
            std::string::npos);
}

TEST(RunConfig, ProductOfEpochsAndStepsPerEpochMustFitInt64) {
  auto error_of = [](const std::string& text) { return config_error(text, "synthetic", "steps.cfg"); };
  // 2 x (2^62 - 1) fits; 2 x 2^62 is 2^63, one above int64's maximum ("up to -... steps" before).
  EXPECT_EQ(error_of("epochs = 2\nsteps_per_epoch = 4611686018427387903\n"), "");
  EXPECT_EQ(error_of("epochs = 2\nsteps_per_epoch = 4611686018427387904\n"),
            "steps.cfg: epochs x steps_per_epoch = 2 x 4611686018427387904 steps, above the limit of 9223372036854775807");
  EXPECT_NE(error_of("epochs = 2147483647\nsteps_per_epoch = 9223372036854775807\n").find("epochs x steps_per_epoch"), std::string::npos);
  TrainOptions t = default_run_config("synthetic").train;
  t.epochs = 3;
  t.steps_per_epoch = std::numeric_limits<int64_t>::max() / 2;
  EXPECT_THROW(validate_train_options(t, "flags: "), rc::Error);
}

}  // namespace
}  // namespace rc::run
