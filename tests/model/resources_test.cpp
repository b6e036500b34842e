// Resource limits of model configurations (model/resources.hpp): each dimension's limit, the
// memory estimate against the real model's state size, and the refusal naming keys and estimate.
#include "model/resources.hpp"

#include <gtest/gtest.h>

#include "core/bundle.hpp"
#include "model/config.hpp"
#include "model/reschunk.hpp"
#include "motion/temp_dir.hpp"

namespace rc::model {
namespace {

using rc::testing::fails_with;

// Restores the library default after each test.
struct MemoryLimitGuard {
  uint64_t old = memory_limit();
  ~MemoryLimitGuard() { set_memory_limit(old); }
};

int64_t state_floats(const ResChunk& m) {
  core::Bundle b;
  m.save_state(b);
  int64_t n = 0;
  for (const auto& name : b.names())
    if (b.has_f32(name)) n += b.f32(name).numel();
  return n;
}

TEST(Resources, ParameterEstimateIsCloseToTheRealModel) {
  // The estimate counts the large tensors analytically; it must stay within 10% of what the
  // model really holds, for the paper configuration and for odd small ones.
  std::vector<Config> configs(4);
  configs[1].num_joints = 5, configs[1].hidden = 12, configs[1].encoder_hidden = 7, configs[1].encoder_mlp_hidden = 9;
  configs[1].t_in = configs[1].t_out = 11, configs[1].n_chunks = 3;
  configs[2].single_scale = true, configs[2].hidden = 16;
  configs[3].num_joints = 24, configs[3].hidden = 32, configs[3].encoder_hidden = 64, configs[3].encoder_mlp_hidden = 16;
  for (const Config& c : configs) {
    const ResChunk m(c, 0);
    const double real = static_cast<double>(state_floats(m));
    const double est = estimate_memory(c, 1, false).parameters;
    EXPECT_NEAR(est / real, 1.0, 0.10) << c.summary() << ": estimate " << est << ", model " << real;
  }
}

TEST(Resources, EstimateGrowsWithBatchAndTraining) {
  const Config c;
  const MemoryEstimate one = estimate_memory(c, 1, false), many = estimate_memory(c, 128, false);
  const MemoryEstimate train = estimate_memory(c, 128, true);
  EXPECT_NEAR(many.batch_bytes, 128 * one.batch_bytes, 1e-6 * many.batch_bytes);
  EXPECT_EQ(many.model_bytes, one.model_bytes);
  EXPECT_EQ(train.model_bytes, 4 * one.model_bytes);  // + gradient and two Adam moments
  EXPECT_GT(train.batch_bytes, many.batch_bytes);
}

TEST(Resources, EachDimensionHasALimit) {
  auto refused = [](const char* key, auto change) {
    Config c;
    change(c);
    EXPECT_TRUE(fails_with([&] { c.validate(); }, {key, "above the limit"})) << key;
  };
  refused("num_joints", [](Config& c) { c.num_joints = kMaxJoints + 1; });
  refused("t_in", [](Config& c) { c.t_in = c.t_out = kMaxFrames + 1; });
  refused("hidden", [](Config& c) { c.hidden = kMaxWidth + 1; });
  refused("encoder_hidden", [](Config& c) { c.encoder_hidden = kMaxWidth + 1; });
  refused("encoder_mlp_hidden", [](Config& c) { c.encoder_mlp_hidden = kMaxWidth + 1; });
  refused("encoder_mlp_num_layers", [](Config& c) { c.encoder_mlp_num_layers = kMaxMlpLayers + 1; });
  refused("num_edge_types", [](Config& c) { c.num_edge_types = kMaxEdgeTypes + 1; });
  const Config c;
  EXPECT_TRUE(fails_with([&] { c.validate(kMaxBatch + 1, true); }, {"batch must be in"}));
}

TEST(Resources, AboveTheMemoryLimitTheMessageNamesKeysAndEstimate) {
  MemoryLimitGuard guard;
  Config c;
  set_memory_limit(uint64_t{1} << 20);  // 1 MiB: the paper model does not fit
  EXPECT_TRUE(fails_with([&] { c.validate(); }, {"num_joints 21", "hidden 256", "batch 1 (inference)", "need an estimated",
                                                  "memory limit of 1.0 MiB", "--memory-limit"}));
  set_memory_limit(uint64_t{64} << 30);
  EXPECT_NO_THROW(c.validate(128, true));
  c.num_joints = 200, c.t_in = c.t_out = 1000;  // over a hundred GiB of activations at batch 128
  EXPECT_TRUE(fails_with([&] { c.validate(128, true); }, {"num_joints 200", "t_in 1000", "(training)", "GiB (model"}));
  set_memory_limit(0);  // no limit
  EXPECT_NO_THROW(c.validate(128, true));
}

TEST(Resources, BytesAreFormattedWithBinaryUnits) {
  EXPECT_EQ(format_bytes(512), "512 bytes");
  EXPECT_EQ(format_bytes(1536), "1.5 KiB");
  EXPECT_EQ(format_bytes(3.0 * (uint64_t{1} << 30)), "3.0 GiB");
}

}  // namespace
}  // namespace rc::model
