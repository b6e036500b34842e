// The model's state dict (names, order, shapes, counts of the paper configuration),
// initialisation distributions, save/load, input validation, determinism across threads.
#include "model/reschunk.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "core/thread_pool.hpp"
#include "io/tns.hpp"
#include "model/model_test_util.hpp"
#include "support/paths.hpp"

namespace rc::model {
namespace {

using testutil::small_config;
using testutil::smooth_motion;

TEST(ResChunkState, PaperConfigCounts) {
  const ResChunk m(Config{}, 1);
  const std::vector<std::string> names = m.state_names();
  EXPECT_EQ(names.size(), 441u);  // docs/parameters.md: 441 state_dict entries
  EXPECT_EQ(m.named_parameters().size(), 281u);
  EXPECT_EQ(m.num_parameters(), 5771239);  // docs/parameters.md: 5,771,239 trainable (+ 8,820 in edge2node_mat)
  EXPECT_EQ(names.front(), "joint_grouping.edge2node_mat");
  EXPECT_EQ(names[1], "joint_grouping.mlp1.model.0.weight");
  EXPECT_EQ(names.back(), "end_gcn_2.gcn.bias");
}

TEST(ResChunkState, NamesAndOrderEqualTheOracleStateDict) {
  const std::string path = rc::testing::shared_dir() + "/oracle/bundles/tiny.tns";
  RC_REQUIRE_PATH(path);
  const core::Bundle b = io::read_tns(path);
  const ResChunk m(config_from_bundle(b), 1);
  std::vector<std::string> want;  // the bundle stores the initial state right after the inputs
  bool in_state = false;
  for (const std::string& n : b.names()) {
    if (n == "gumbel_noise") { in_state = true; continue; }
    if (n.rfind("fwd.", 0) == 0) break;
    if (in_state) want.push_back(n);
  }
  EXPECT_EQ(m.state_names(), want);
}

TEST(ResChunkState, InitialisationDistributions) {
  Config c = small_config();
  ResChunk m(c, 7);
  core::Bundle s;
  m.save_state(s);
  const core::Tensor& w = s.f32("gc_block_1.0.gc1.weight");  // U(-1/sqrt(F), 1/sqrt(F))
  const float bound = 1.0f / std::sqrt(float(c.hidden));
  float lo = 1, hi = -1;
  for (float v : w.values()) lo = std::min(lo, v), hi = std::max(hi, v);
  EXPECT_GE(lo, -bound);
  EXPECT_LE(hi, bound);
  EXPECT_LT(lo, 0.0f);
  const core::Tensor& ob = s.f32("end_gcn_1.3.gcn.bias");  // U(-1/sqrt(T), 1/sqrt(T))
  for (float v : ob.values()) EXPECT_LE(std::fabs(v), 1.0f / std::sqrt(8.0f));
  EXPECT_EQ(s.f32("joint_grouping.mlp2.model.0.bias")[0], 0.1f);
  EXPECT_EQ(s.f32("start_gcn.bn1d.weight")[3], 1.0f);
  EXPECT_EQ(s.f32("start_gcn.bn1d.running_var")[3], 1.0f);
  EXPECT_EQ(s.i64_scalar("start_gcn.bn1d.num_batches_tracked"), 0);
}

TEST(ResChunkState, SaveLoadRoundTripAndErrors) {
  const Config c = small_config();
  ResChunk a(c, 1), b(c, 2);
  core::Bundle s;
  a.save_state(s, "m.");
  b.load_state(s, "m.");
  core::Bundle t;
  b.save_state(t, "m.");
  EXPECT_EQ(io::format_tns(s), io::format_tns(t));

  core::Bundle missing = s;
  core::Bundle dropped;
  for (const std::string& n : s.names())
    if (n != "m.gc_block_2.1.bn2.running_var") {
      const auto& e = s.entry(n);
      if (std::holds_alternative<core::Tensor>(e)) dropped.set(n, std::get<core::Tensor>(e));
      else dropped.set(n, std::get<core::IntTensor>(e));
    }
  EXPECT_THROW(b.load_state(dropped, "m."), rc::Error);
  core::Bundle wrong = s;
  wrong.set("m.start_gcn.gcn.att", core::Tensor({3, 3}));
  EXPECT_THROW(b.load_state(wrong, "m."), rc::Error);
  core::Bundle mat = s;
  core::Tensor e = s.f32("m.joint_grouping.edge2node_mat");
  e[0] = 1 - e[0];
  mat.set("m.joint_grouping.edge2node_mat", e);
  EXPECT_THROW(b.load_state(mat, "m."), rc::Error);
}

TEST(ResChunkForward, ShapesTrainAndEvalBatchOne) {
  const Config c = small_config();
  ResChunk m(c, 3);
  const core::Tensor x = smooth_motion(8, 12, 8, 1), y = smooth_motion(8, 12, 8, 1, 8);
  core::Rng rng(4);
  ResChunk::Output o = m.forward(x, &y, true, rng);
  EXPECT_EQ(o.pred_1.shape(), (core::Shape{8, 12, 8}));
  EXPECT_EQ(o.pred_2.shape(), (core::Shape{8, 12, 8}));
  EXPECT_EQ(o.logits.shape(), (core::Shape{8, 12, 2}));
  EXPECT_EQ(o.rel.shape(), (core::Shape{8, 4, 4}));
  EXPECT_EQ(o.feat.size(), 3u);
  EXPECT_NEAR(o.loss.value().item(), o.kl.value().item() + o.nll_1.value().item() + o.nll_2.value().item(),
              1e-3 * o.loss.value().item());
  ad::backward(o.loss);
  for (auto& [n, p] : m.named_parameters()) EXPECT_TRUE(p.has_grad()) << n;
  const core::Tensor one = smooth_motion(1, 12, 8, 5);
  const core::Tensor p = m.predict(one);
  EXPECT_EQ(p.shape(), (core::Shape{1, 12, 8}));
  EXPECT_EQ(ad::tape().size(), 0u) << "predict must not record";
}

TEST(ResChunkForward, BadInputsAreErrors) {
  ResChunk m(small_config(), 3);
  core::Rng rng(1);
  const core::Tensor x = smooth_motion(4, 12, 8, 1);
  EXPECT_THROW(m.forward(x, nullptr, true, rng), rc::Error);               // train needs y
  const core::Tensor bad = smooth_motion(4, 12, 7, 1);
  EXPECT_THROW(m.forward(bad, nullptr, false, rng), rc::Error);            // wrong T
  core::Tensor nan = x;
  nan[5] = std::nanf("");
  EXPECT_THROW(m.predict(nan), rc::Error);
  EXPECT_THROW(m.predict(bad), rc::Error);
  const core::Tensor one = smooth_motion(1, 12, 8, 1);
  EXPECT_THROW(m.forward(one, &one, true, rng), rc::Error);                // BN needs >= 2
  const core::Tensor noise({4, 3, 2});
  EXPECT_THROW(m.forward(x, &x, true, rng, &noise), rc::Error);            // noise shape
  ad::tape().clear();
}

TEST(ResChunkForward, SameNumbersForAnyThreadCount) {
  const Config c = small_config();
  const core::Tensor x = smooth_motion(8, 12, 8, 1), y = smooth_motion(8, 12, 8, 1, 8);
  const int thread_counts[] = {1, 2, 3, 7};
  std::vector<core::Tensor> got[4];
  for (int run = 0; run < 4; ++run) {
    const core::ScopedThreads scoped(thread_counts[run]);
    ResChunk m(c, 5);
    core::Rng rng(6);
    ResChunk::Output o = m.forward(x, &y, true, rng);
    ad::backward(o.loss);
    got[run].push_back(o.pred_1.value());
    got[run].push_back(o.pred_2.value());
    for (auto& [n, p] : m.named_parameters()) got[run].push_back(p.grad());
  }
  for (int run = 1; run < 4; ++run) {
    ASSERT_EQ(got[0].size(), got[run].size());
    for (size_t i = 0; i < got[0].size(); ++i) {
      EXPECT_EQ(got[0][i].values(), got[run][i].values()) << i << " threads " << thread_counts[run];
    }
  }
}

}  // namespace
}  // namespace rc::model
