// Paper-vs-code options and the Table 3 ablations: each changes what it should and nothing else.
// Models with the same structure and seed start from the same parameters, so a switch that
// does not touch a quantity must leave it bit-identical.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "model/edge_sampling.hpp"
#include "model/model_test_util.hpp"
#include "model/reschunk.hpp"

namespace rc::model {
namespace {

using testutil::small_config;
using testutil::smooth_motion;

struct ModelRun {
  ResChunk::Output out;
  std::vector<std::string> names;
};

ModelRun run(const Config& c, bool training, const core::Tensor* noise = nullptr, uint64_t data_seed = 1) {
  ResChunk m(c, 11);
  const core::Tensor x = smooth_motion(8, c.nodes(), c.t_in, data_seed), y = smooth_motion(8, c.nodes(), c.t_in, data_seed, c.t_in);
  core::Rng rng(3);
  ad::NoGradGuard no_grad;
  ModelRun r{m.forward(x, &y, training, rng, noise), m.state_names()};
  return r;
}

core::Tensor noise_for(const Config& c, uint64_t seed) {
  core::Rng rng(seed);
  return draw_gumbel({8, c.edges(), 2}, rng, 1e-10);
}

bool same(const ad::Var& a, const ad::Var& b) { return a.value().values() == b.value().values(); }
bool same(const core::Tensor& a, const core::Tensor& b) { return a.values() == b.values(); }

TEST(Options, ChunkLevelResidualChangesOnlyPred1) {
  Config a = small_config(), b = small_config();
  b.residual_mode = ResidualMode::ChunkLevel;
  const core::Tensor g = noise_for(a, 1);
  const ModelRun ra = run(a, true, &g), rb = run(b, true, &g);
  EXPECT_FALSE(same(ra.out.pred_1, rb.out.pred_1));
  EXPECT_FALSE(same(ra.out.nll_1, rb.out.nll_1));
  for (size_t c = 0; c < ra.out.chunk_out.size(); ++c) {
    EXPECT_TRUE(same(ra.out.chunk_out[c], rb.out.chunk_out[c]));  // decoder outputs untouched
    EXPECT_TRUE(same(ra.out.feat[c], rb.out.feat[c]));
  }
  EXPECT_TRUE(same(ra.out.pred_2, rb.out.pred_2));
  EXPECT_TRUE(same(ra.out.kl, rb.out.kl));
  EXPECT_TRUE(same(ra.out.nll_2, rb.out.nll_2));
  EXPECT_EQ(ra.names, rb.names);
}

TEST(Options, DistanceThresholdChangesOnlyTheGrouping) {
  Config a = small_config(), none = small_config(), one = small_config();
  none.grouping = one.grouping = GroupingMode::DistanceThreshold;
  none.distance_threshold = 0.0;   // every merge counts: each joint its own group
  one.distance_threshold = 1e9;    // no merge counts: a single group
  const core::Tensor g = noise_for(a, 2);
  const ModelRun ra = run(a, true, &g), rn = run(none, true, &g), r1 = run(one, true, &g);
  const core::Tensor x = smooth_motion(8, a.nodes(), a.t_in, 1);
  EXPECT_TRUE(same(rn.out.x_scale, x));  // groups of one: the coarse scale is the input itself
  const std::set<int64_t> l1(r1.out.labels.values().begin(), r1.out.labels.values().end());
  EXPECT_EQ(l1, (std::set<int64_t>{0}));
  const std::set<int64_t> l2(ra.out.labels.values().begin(), ra.out.labels.values().end());
  EXPECT_EQ(l2, (std::set<int64_t>{0, 1}));
  EXPECT_FALSE(same(ra.out.pred_2, rn.out.pred_2));
  for (const ModelRun* r : {&rn, &r1}) {
    EXPECT_TRUE(same(ra.out.pred_1, r->out.pred_1));
    EXPECT_TRUE(same(ra.out.kl, r->out.kl));
    EXPECT_TRUE(same(ra.out.rel, r->out.rel));
    EXPECT_TRUE(same(ra.out.nll_1, r->out.nll_1));
  }
}

TEST(Options, NoiseFreeInferenceIgnoresNoiseAndKeepsPred1) {
  Config a = small_config(), b = small_config();
  b.inference_noise = InferenceNoise::NoiseFree;
  const core::Tensor g1 = noise_for(a, 3), g2 = noise_for(a, 4);
  const ModelRun a1 = run(a, false, &g1), a2 = run(a, false, &g2), b1 = run(b, false, &g1), b2 = run(b, false, &g2);
  EXPECT_FALSE(same(a1.out.edges, a2.out.edges));  // fresh noise changes the hard sample
  EXPECT_TRUE(same(b1.out.edges, b2.out.edges));   // noise-free: argmax of the logits
  // the noise-free sample is the one-hot argmax of the logits
  const core::Tensor& l = b1.out.logits.value();
  for (int64_t e = 0; e < l.numel() / 2; ++e)
    EXPECT_EQ(b1.out.edges[2 * e], l[2 * e] >= l[2 * e + 1] ? 1.0f : 0.0f) << e;
  for (const ModelRun* r : {&a2, &b1, &b2}) {
    EXPECT_TRUE(same(a1.out.pred_1, r->out.pred_1));  // pred_1 never depends on the grouping
    EXPECT_TRUE(same(a1.out.kl, r->out.kl));
  }
  // train mode is not affected by the inference option
  const ModelRun ta = run(a, true, &g1), tb = run(b, true, &g1);
  EXPECT_TRUE(same(ta.out.edges, tb.out.edges));
  EXPECT_TRUE(same(ta.out.loss, tb.out.loss));
}

TEST(Options, EvalSkipUnusedKeepsPred1) {
  Config a = small_config(), b = small_config();
  b.eval_skip_unused = true;
  const core::Tensor g = noise_for(a, 5);
  const ModelRun ra = run(a, false, &g), rb = run(b, false, &g);
  EXPECT_TRUE(same(ra.out.pred_1, rb.out.pred_1));
  EXPECT_FALSE(rb.out.kl.defined());
  EXPECT_FALSE(rb.out.pred_2.defined());
  EXPECT_TRUE(ra.out.kl.defined());
}

bool has_prefix(const std::vector<std::string>& names, const std::string& p) {
  return std::any_of(names.begin(), names.end(), [&](const std::string& n) { return n.rfind(p, 0) == 0; });
}

TEST(Ablations, SingleScaleHasNoEncoderNoCoarseBranchNoKl) {
  Config c = small_config();
  c.single_scale = true;
  const ModelRun r = run(c, true);
  EXPECT_FALSE(has_prefix(r.names, "joint_grouping."));
  EXPECT_FALSE(has_prefix(r.names, "end_gcn_2."));
  EXPECT_FALSE(has_prefix(r.names, "gc_block_4."));  // 3 chunk blocks, no coarse block
  EXPECT_TRUE(has_prefix(r.names, "gc_block_3."));
  EXPECT_FALSE(r.out.kl.defined());
  EXPECT_FALSE(r.out.pred_2.defined());
  EXPECT_TRUE(same(r.out.loss, r.out.nll_1));
  EXPECT_EQ(r.out.feat.size(), 3u);
}

TEST(Ablations, FixedLabelsReplaceTheLearnedGrouping) {
  Config c = small_config();
  c.fixed_labels = {0, 0, 1, 1};
  const ModelRun r = run(c, true);
  EXPECT_FALSE(has_prefix(r.names, "joint_grouping."));
  EXPECT_TRUE(has_prefix(r.names, "end_gcn_2."));
  for (int64_t b = 0; b < 8; ++b)
    for (int j = 0; j < 4; ++j) EXPECT_EQ(r.out.labels[b * 4 + j], c.fixed_labels[size_t(j)]);
  const core::Tensor x = smooth_motion(8, 12, 8, 1);
  // joint 0 and 1 share means: channel 0 of joint 0 == channel 0 of joint 1 == their average
  EXPECT_EQ(r.out.x_scale[0], (x[0] + x[3 * 8]) / 2);
  EXPECT_FALSE(r.out.kl.defined());
  EXPECT_NEAR(r.out.loss.value().item(), r.out.nll_1.value().item() + r.out.nll_2.value().item(),
              1e-6 * r.out.loss.value().item());
}

TEST(Ablations, OneChunkGlobalResidual) {
  Config c = small_config();
  c.one_chunk_global_residual = true;
  const ModelRun r = run(c, true);
  EXPECT_TRUE(has_prefix(r.names, "gc_block_2."));  // one chunk block + the coarse block
  EXPECT_FALSE(has_prefix(r.names, "gc_block_3."));
  ASSERT_EQ(r.out.chunk_out.size(), 1u);
  const core::Tensor x = smooth_motion(8, 12, 8, 1);
  const core::Tensor& o = r.out.chunk_out[0].value();
  for (int64_t i = 0; i < x.numel(); ++i) EXPECT_EQ(r.out.pred_1.value()[i], x[i] + o[i]);  // input + residual
}

TEST(Ablations, ChunkCountsFourAndSeven) {
  for (int n : {4, 7}) {
    Config c = small_config();
    c.n_chunks = n;
    const ModelRun r = run(c, true);
    EXPECT_EQ(r.out.chunk_out.size(), size_t(n));
    EXPECT_TRUE(has_prefix(r.names, "gc_block_" + std::to_string(n + 1) + "."));
    EXPECT_FALSE(has_prefix(r.names, "gc_block_" + std::to_string(n + 2) + "."));
  }
}

TEST(Ablations, NoPonoSumsInsteadOfGating) {
  Config a = small_config(), b = small_config();
  b.use_pono = false;
  const core::Tensor g = noise_for(a, 6);
  const ModelRun ra = run(a, true, &g), rb = run(b, true, &g);
  EXPECT_EQ(ra.names, rb.names);  // no parameters added or removed
  EXPECT_TRUE(same(ra.out.pre, rb.out.pre));
  EXPECT_TRUE(same(ra.out.kl, rb.out.kl));
  EXPECT_FALSE(same(ra.out.feat[0], rb.out.feat[0]));
  // without the gate, chunk 1's features are block(h0) + h0: the skip doubles h0's share,
  // so they differ from the gated ones everywhere, not only in a few entries
  int differ = 0;
  for (int64_t i = 0; i < ra.out.feat[0].numel(); ++i) differ += ra.out.feat[0].value()[i] != rb.out.feat[0].value()[i];
  EXPECT_GT(differ, ra.out.feat[0].numel() / 2);
}

}  // namespace
}  // namespace rc::model
