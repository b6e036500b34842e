// The Table 3 ablation configs (docs/configs/ablation_*.cfg) load, switch exactly their model
// option, and train one step (width shrunk for speed) with the expected structure.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "support/paths.hpp"
#include "run/run_config.hpp"
#include "train/trainer.hpp"

namespace rc::train {
namespace {

std::string config_path(const std::string& name) { return rc::testing::source_dir() + "/docs/configs/" + name; }

// A smooth random CMU-sized set (72 channels), so the test needs no data files.
TrainData cmu_like_data() {
  TrainData d;
  core::Rng rng(9);
  for (motion::MotionSet* set : {&d.train, &d.validation}) {
    set->channels = 72;
    for (int s = 0; s < 2; ++s) {
      motion::MotionSequence q;
      q.name = "fake_" + std::to_string(s);
      q.action = "fake";
      q.frames = 80;
      q.channels = 72;
      for (int64_t t = 0; t < q.frames; ++t)
        for (int k = 0; k < 72; ++k) q.data.push_back(0.3f * std::sin(0.1f * static_cast<float>(t) * (1 + k % 5) + static_cast<float>(k)));
      set->sequences.push_back(q);
    }
  }
  d.windows = motion::WindowConfig::paper();
  return d;
}

run::RunConfig load_small(const std::string& file) {
  run::RunConfig c = run::default_run_config("cmu");
  run::apply_config_file(config_path(file), c);
  c.model.hidden = 8;
  c.model.encoder_hidden = 8;
  c.model.encoder_mlp_hidden = 8;
  c.train.batch = 8;
  return c;
}

bool has_param(const model::ResChunk& m, const std::string& prefix) {
  for (const auto& [name, v] : m.named_parameters())
    if (name.rfind(prefix, 0) == 0) return true;
  return false;
}

TEST(AblationConfigs, EachLoadsAndTrainsOneStep) {
  RC_REQUIRE_PATH(config_path("paper_cmu.cfg"));
  const TrainData data = cmu_like_data();
  struct Case {
    const char* file;
    void (*check)(const run::RunConfig&, const model::ResChunk&, const StepResult&);
  };
  const Case cases[] = {
      {"paper_cmu.cfg",
       [](const run::RunConfig& c, const model::ResChunk& m, const StepResult& r) {
         EXPECT_EQ(c.model.chunk_lengths(), (std::vector<int>{5, 4, 4, 4, 4, 4}));
         EXPECT_TRUE(has_param(m, "joint_grouping."));
         EXPECT_GT(r.kl, 0);
         EXPECT_GT(r.nll_2, 0);
       }},
      {"ablation_1L.cfg",
       [](const run::RunConfig& c, const model::ResChunk& m, const StepResult& r) {
         EXPECT_TRUE(c.model.single_scale);
         EXPECT_FALSE(has_param(m, "joint_grouping."));
         EXPECT_FALSE(has_param(m, "end_gcn_2."));
         EXPECT_EQ(r.kl, 0);
         EXPECT_EQ(r.nll_2, 0);
       }},
      {"ablation_fixed.cfg",
       [](const run::RunConfig& c, const model::ResChunk& m, const StepResult& r) {
         ASSERT_EQ(c.model.fixed_labels.size(), 24u);
         EXPECT_FALSE(has_param(m, "joint_grouping."));  // no encoder, no KL
         EXPECT_TRUE(has_param(m, "end_gcn_2."));        // the coarse branch stays
         EXPECT_EQ(r.kl, 0);
         EXPECT_GT(r.nll_2, 0);
       }},
      {"ablation_1ch.cfg",
       [](const run::RunConfig& c, const model::ResChunk&, const StepResult&) {
         EXPECT_TRUE(c.model.one_chunk_global_residual);
         EXPECT_EQ(c.model.chunk_lengths(), std::vector<int>{25});
       }},
      {"ablation_4ch.cfg",
       [](const run::RunConfig& c, const model::ResChunk&, const StepResult&) {
         EXPECT_EQ(c.model.chunk_lengths(), (std::vector<int>{7, 6, 6, 6}));
       }},
      {"ablation_7ch.cfg",
       [](const run::RunConfig& c, const model::ResChunk&, const StepResult&) {
         EXPECT_EQ(c.model.chunk_lengths(), (std::vector<int>{7, 3, 3, 3, 3, 3, 3}));
       }},
      {"ablation_nopono.cfg",
       [](const run::RunConfig& c, const model::ResChunk&, const StepResult&) { EXPECT_FALSE(c.model.use_pono); }},
  };
  for (const Case& tc : cases) {
    SCOPED_TRACE(tc.file);
    const run::RunConfig cfg = load_small(tc.file);
    EXPECT_EQ(cfg.train.dataset, "cmu");
    EXPECT_EQ(cfg.model.num_joints, 24);
    Trainer t(cfg, data);
    const StepResult r = t.step();
    EXPECT_TRUE(std::isfinite(r.loss));
    EXPECT_GT(r.nll_1, 0);
    EXPECT_EQ(t.steps_done(), 1);
    tc.check(cfg, t.model(), r);
  }
}

TEST(AblationConfigs, EveryShippedConfigParses) {
  RC_REQUIRE_PATH(config_path("paper_cmu.cfg"));
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(config_path(""))) {
    if (e.path().extension() != ".cfg") continue;
    SCOPED_TRACE(e.path().string());
    run::RunConfig c = run::default_run_config("synthetic");
    EXPECT_NO_THROW(run::apply_config_file(e.path().string(), c));
    ++n;
  }
  EXPECT_GE(n, 10);
}

}  // namespace
}  // namespace rc::train
