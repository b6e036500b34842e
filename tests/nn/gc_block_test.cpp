// The fused GC block (nn::gc_block_fused: two GC layers and the identity skip as one tape op that
// rebuilds the inner activation in its backward) against the composite chain of the separate ops:
// output, the input's gradient, every parameter gradient, the running statistics and the Rng
// position bit-identical, with and without dropout, in train and eval mode, for 1, 2, 3 and 7
// threads; and the input gradient when the block's input feeds a second op too.
#include "nn/gc_block.hpp"

#include <gtest/gtest.h>

#include "support/gradcheck.hpp"
#include "core/thread_pool.hpp"
#include "nn/elementwise.hpp"

namespace rc::nn {
namespace {

// One block + a weighted sum of its output (and, with `reuse`, of a second use of h) + backward.
std::vector<core::Tensor> run_block(LayerPath path, float p_drop, const core::Tensor& h0, int threads, bool training,
                                    bool reuse = false) {
  const core::ScopedThreads scoped(threads);
  core::Rng init(31);
  GCBlock blk(6, 5, 1e-5f, 0.1);
  blk.init(init);
  blk.bn1.weight.mutable_value() = ad::uniform_tensor({30}, init, 0.5f, 1.5f);
  blk.bn2.bias.mutable_value() = ad::uniform_tensor({30}, init, -0.5f, 0.5f);
  if (!training)
    for (BatchNorm1d* b : {&blk.bn1, &blk.bn2}) {
      b->buffers.running_mean = ad::uniform_tensor({30}, init, -0.5f, 0.5f);
      b->buffers.running_var = ad::uniform_tensor({30}, init, 0.5f, 2.0f);
    }
  ad::Var h(h0, true);
  core::Rng drop(5);
  ad::Var y = blk.forward(h, training, p_drop, drop, path);
  if (reuse) y = nn::add(y, nn::tanh(h));  // h's gradient has two sources
  ad::tape().backward(y, ad::uniform_tensor(y.shape(), init));
  std::vector<core::Tensor> r{y.value(), h.grad()};
  for (GraphConv* g : {&blk.gc1, &blk.gc2})
    for (ad::Var* p : {&g->weight, &g->att, &g->bias}) r.push_back(p->grad());
  for (BatchNorm1d* b : {&blk.bn1, &blk.bn2}) {
    r.push_back(b->weight.grad());
    r.push_back(b->bias.grad());
    r.push_back(b->buffers.running_mean);
    r.push_back(b->buffers.running_var);
  }
  r.push_back(core::Tensor({1}, float(drop.next_u64() >> 40)));  // the Rng's position after the block
  return r;
}

void expect_same(const std::vector<core::Tensor>& a, const std::vector<core::Tensor>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].values(), b[i].values()) << what << ", tensor " << i;
    bool nonzero = false;
    for (float v : a[i].values()) nonzero = nonzero || v != 0.0f;
    EXPECT_TRUE(nonzero) << what << ", tensor " << i << " is all zeros";
  }
}

TEST(GcBlock, FusedEqualsCompositeBitForBit) {
  core::Rng rng(17);
  const core::Tensor h0 = ad::uniform_tensor({6, 5, 6}, rng);
  for (const bool training : {true, false})
    for (const float p : {0.0f, 0.3f})
      for (const bool reuse : {false, true}) {
        const std::string what = std::string(training ? "train" : "eval") + " p " + std::to_string(p) +
                                 (reuse ? " reused input" : "");
        expect_same(run_block(LayerPath::Fused, p, h0, 2, training, reuse),
                    run_block(LayerPath::Composite, p, h0, 2, training, reuse), what);
      }
}

TEST(GcBlock, FusedGivesTheSameNumbersForEveryThreadCount) {
  core::Rng rng(18);
  const core::Tensor h0 = ad::uniform_tensor({64, 5, 6}, rng);
  const auto one = run_block(LayerPath::Fused, 0.3f, h0, 1, true);
  for (const int threads : {2, 3, 7})
    expect_same(one, run_block(LayerPath::Fused, 0.3f, h0, threads, true), std::to_string(threads) + " threads");
}

}  // namespace
}  // namespace rc::nn
