// Run configuration: authors' defaults, config-file overrides, exact round trip through the
// checkpoint text, symbolic fixed groups, and errors naming file and line.
#include "run/run_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.hpp"

namespace rc::run {
namespace {

TEST(RunConfig, AuthorsDefaults) {
  const RunConfig c = default_run_config("cmu");
  EXPECT_EQ(c.model.num_joints, 24);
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

TEST(RunConfig, ErrorsNameFileAndLine) {
  auto error_of = [](const std::string& text) {
    try {
      RunConfig c = default_run_config("h36m");
      io::KeyValueReader r(io::parse_key_values(text, "bad.cfg"), "bad.cfg");
      apply_config(r, c);
    } catch (const rc::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error_of("hidden = 8\nwidth = 3\n"), "bad.cfg:2: unknown key 'width'");
  EXPECT_EQ(error_of("\nbatch = 1\n"), "bad.cfg:2: key 'batch': expected an integer in [2, 65536], found '1'");
  EXPECT_EQ(error_of("use_pono = maybe\n"), "bad.cfg:1: key 'use_pono': expected true or false, found 'maybe'");
  EXPECT_EQ(error_of("fixed_labels = 0,1\n"), "bad.cfg:1: fixed_labels has 2 labels, num_joints is 21");
  EXPECT_NE(error_of("num_joints = 5\nfixed_labels = limbs_torso\n").find("bad.cfg:2: fixed_labels = limbs_torso is defined for"),
            std::string::npos);
}

}  // namespace
}  // namespace rc::run
