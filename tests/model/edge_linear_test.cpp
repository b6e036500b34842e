// model::node2edge_linear_elu (Eq. 5's v -> e message and the edge MLP's first Linear + ELU as one
// op that gathers the concatenated edge input a chunk at a time) against its composite twin,
// nn::linear_elu(node2edge(...)): output and every gradient bit for bit, for chunks that end
// inside a sample and a ragged last chunk, with and without the extra edge feature, for 1, 2, 3
// and 7 threads; its gradients against finite differences; and its argument errors.
#include "model/edge_linear.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "support/gradcheck.hpp"
#include "core/error.hpp"
#include "core/thread_pool.hpp"

namespace rc::model {
namespace {

struct Case {
  int joints = 5;         // E = 20 edges
  int64_t batch = 31;     // 620 edge rows: chunks of 256 end inside samples 12 and 25, the last has 108
  int64_t width = 3;      // H
  int64_t extra = 2;      // X (0: no extra feature)
  int64_t out = 7;
  int64_t chunk_rows = 256;
};

// Forward, then backward of a fixed random weighting of the output; returns y and the gradients.
std::vector<core::Tensor> run(const Case& c, bool fused, int threads) {
  const core::ScopedThreads scoped(threads);
  const JointGraph g(c.joints);
  core::Rng rng(3);
  ad::Var h(ad::uniform_tensor({c.batch, c.joints, c.width}, rng, -2.0f, 2.0f), true);
  ad::Var extra;
  if (c.extra) extra = ad::Var(ad::uniform_tensor({c.batch, g.edges(), c.extra}, rng, -2.0f, 2.0f), true);
  nn::Linear l(int(2 * c.width + c.extra), int(c.out));
  l.init_xavier(rng, 0.1f);
  const ad::Var y = fused ? node2edge_linear_elu(g, h, extra, l, c.chunk_rows)
                          : nn::linear_elu(node2edge(g, h, extra), l.weight, l.bias);
  ad::tape().backward(y, ad::uniform_tensor(y.shape(), rng));
  std::vector<core::Tensor> r{y.value(), h.grad(), l.weight.grad(), l.bias.grad()};
  if (c.extra) r.push_back(extra.grad());
  return r;
}

void expect_bit_identical(const std::vector<core::Tensor>& a, const std::vector<core::Tensor>& b,
                          const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].shape(), b[i].shape()) << what << ", tensor " << i;
    EXPECT_EQ(std::memcmp(a[i].data(), b[i].data(), sizeof(float) * size_t(a[i].numel())), 0)
        << what << ", tensor " << i;
    bool nonzero = false;
    for (float v : a[i].values()) nonzero = nonzero || v != 0.0f;
    EXPECT_TRUE(nonzero) << what << ", tensor " << i << " is all zeros";
  }
}

TEST(Node2EdgeLinearElu, EqualsCompositeBitForBit) {
  Case with_extra, without_extra, one_chunk, exact_chunks;
  without_extra.extra = 0;
  one_chunk.chunk_rows = 1024;          // all 620 rows in one chunk
  exact_chunks.batch = 64;              // 1280 rows: five whole chunks of 256
  for (const Case& c : {with_extra, without_extra, one_chunk, exact_chunks}) {
    const std::vector<core::Tensor> composite = run(c, false, 1);
    for (int threads : {1, 2, 3, 7}) {
      const std::string what = "batch " + std::to_string(c.batch) + ", X " + std::to_string(c.extra) + ", chunk " +
                               std::to_string(c.chunk_rows) + ", " + std::to_string(threads) + " threads";
      expect_bit_identical(run(c, true, threads), composite, what);
    }
  }
}

TEST(Node2EdgeLinearElu, GradientsMatchFiniteDifferences) {
  const JointGraph g(4);  // 12 edges, 30 samples: 360 rows, two chunks of 256
  core::Rng rng(9);
  const auto r = ad::gradcheck(
      [&](const std::vector<ad::Var>& v) {
        nn::Linear l;
        l.weight = v[2], l.bias = v[3];
        return node2edge_linear_elu(g, v[0], v[1], l, 256);
      },
      {ad::uniform_tensor({30, 4, 2}, rng), ad::uniform_tensor({30, 12, 1}, rng), ad::uniform_tensor({3, 5}, rng),
       ad::uniform_tensor({3}, rng)});
  EXPECT_TRUE(r.ok) << r.message;
}

TEST(Node2EdgeLinearElu, RejectsBadArguments) {
  const JointGraph g(4);
  core::Rng rng(1);
  const ad::Var h(ad::uniform_tensor({2, 4, 3}, rng));
  nn::Linear l(6, 5);
  auto message = [&](auto&& call) {
    try {
      call();
    } catch (const rc::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([&] { node2edge_linear_elu(g, h, ad::Var(), l, 100); }).find("multiple of 256"),
            std::string::npos);
  EXPECT_NE(message([&] { node2edge_linear_elu(g, ad::Var(ad::uniform_tensor({2, 3, 3}, rng)), ad::Var(), l); })
                .find("h must be [B, 4, H]"),
            std::string::npos);
  nn::Linear wide(7, 5);  // expects 2H + X = 7 inputs, gets 6
  EXPECT_NE(message([&] { node2edge_linear_elu(g, h, ad::Var(), wide); }).find("weight must be [out, 6]"),
            std::string::npos);
  EXPECT_NE(message([&] { node2edge_linear_elu(g, h, ad::Var(ad::uniform_tensor({2, 11, 1}, rng)), l); })
                .find("extra edge feature"),
            std::string::npos);
}

}  // namespace
}  // namespace rc::model
