// Edge indexing e(i, j), node2edge / edge2node, the relation matrix and the Gumbel-softmax.
#include "model/edge_sampling.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/gradcheck.hpp"
#include "model/joint_graph.hpp"

namespace rc::model {
namespace {

TEST(JointGraph, RowMajorEdgeIndexing) {
  const JointGraph g(4);
  ASSERT_EQ(g.edges(), 12);
  // e(i, j) = i (nj - 1) + (j < i ? j : j - 1)
  EXPECT_EQ(g.edge(0, 1), 0);
  EXPECT_EQ(g.edge(0, 3), 2);
  EXPECT_EQ(g.edge(1, 0), 3);
  EXPECT_EQ(g.edge(1, 2), 4);
  EXPECT_EQ(g.edge(2, 3), 8);
  EXPECT_EQ(g.edge(3, 2), 11);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (i != j) {
        EXPECT_EQ(g.send[size_t(g.edge(i, j))], i);
        EXPECT_EQ(g.recv[size_t(g.edge(i, j))], j);
      }
  const core::Tensor m = g.edge2node_mat();  // [nj, E], 1 where recv(e) = j
  EXPECT_EQ(m[2 * 12 + g.edge(0, 2)], 1.0f);
  EXPECT_EQ(m[2 * 12 + g.edge(2, 0)], 0.0f);
}

TEST(JointGraph, Node2EdgeAndMeanOfIncomingEdges) {
  const JointGraph g(3);
  const core::Tensor h({1, 3, 1}, {1, 2, 4});
  const core::Tensor e = node2edge(g, ad::Var(h), ad::Var()).value();  // [1, 6, 2]
  EXPECT_EQ(e[2 * g.edge(2, 0)], 4.0f);
  EXPECT_EQ(e[2 * g.edge(2, 0) + 1], 1.0f);
  // edge values 10 e: incoming to joint 0 are e(1,0) = 2 and e(2,0) = 4 -> mean (20 + 40) / 2
  core::Tensor ev({1, 6, 1});
  for (int k = 0; k < 6; ++k) ev[k] = 10.0f * float(k);
  const core::Tensor n = edge2node(g, ad::Var(ev)).value();
  EXPECT_EQ(n[0], 30.0f);
  EXPECT_EQ(n[1], (10.0f * g.edge(0, 1) + 10.0f * g.edge(2, 1)) / 2);
}

TEST(JointGraph, MessagePassingGradients) {
  const JointGraph g(4);
  core::Rng rng(2);
  const auto r1 = ad::gradcheck([&](const std::vector<ad::Var>& v) { return node2edge(g, v[0], v[1]); },
                                {ad::uniform_tensor({2, 4, 3}, rng), ad::uniform_tensor({2, 12, 2}, rng)});
  EXPECT_TRUE(r1.ok) << r1.message;
  const auto r2 = ad::gradcheck([&](const std::vector<ad::Var>& v) { return edge2node(g, v[0]); },
                                {ad::uniform_tensor({2, 12, 3}, rng)});
  EXPECT_TRUE(r2.ok) << r2.message;
}

TEST(RelationMatrix, SigmoidOfTypeZeroAtEdgeIJ) {
  const JointGraph g(3);
  core::Tensor edges({1, 6, 2});
  for (int k = 0; k < 6; ++k) edges[2 * k] = 0.1f * float(k), edges[2 * k + 1] = 1 - 0.1f * float(k);
  const core::Tensor rel = relation_matrix(g, edges);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(rel[i * 3 + i], 0.0f);
    for (int j = 0; j < 3; ++j)
      if (i != j) {
        EXPECT_FLOAT_EQ(rel[i * 3 + j], 1.0f / (1.0f + std::exp(-0.1f * float(g.edge(i, j)))));
      }
  }
}

TEST(GumbelSoftmax, SoftSampleAndHardStraightThrough) {
  const core::Tensor logits({1, 2, 2}, {0.3f, -0.2f, -1.0f, 0.5f});
  const core::Tensor noise({1, 2, 2}, {0.1f, 0.4f, 0.0f, 0.0f});
  const core::Tensor soft = gumbel_softmax(logits, noise, 0.5f, false);
  // row 0: z = (0.4, 0.2) / 0.5 = (0.8, 0.4) -> softmax
  const double p0 = 1.0 / (1.0 + std::exp(0.4 - 0.8));
  EXPECT_NEAR(soft[0], p0, 1e-6);
  EXPECT_NEAR(soft[0] + soft[1], 1.0, 1e-6);
  const core::Tensor hard = gumbel_softmax(logits, noise, 0.5f, true);
  EXPECT_EQ(hard.values(), (std::vector<float>{1, 0, 0, 1}));  // exactly one-hot
}

TEST(GumbelSoftmax, DrawnNoiseIsGumbelDistributed) {
  core::Rng rng(9);
  const core::Tensor g = draw_gumbel({20000}, rng, 1e-10);
  double mean = 0;
  for (float v : g.values()) mean += v;
  EXPECT_NEAR(mean / 20000, 0.5772, 0.03);  // Euler-Mascheroni constant
}

// One key from the Rng, then the counter stream (docs/rng.md); values from
// data_tools/rng_golden.py. Float32 logs: numpy's may differ from the C library's logf by 1 ulp
// per call, two calls -> 4 ulp relative, as Rng.GoldenGumbel allows.
TEST(GumbelSoftmax, DrawnNoiseMatchesTheGoldenValuesAndTakesOneDraw) {
  core::Rng rng(5), replay(5);
  const core::Tensor g = draw_gumbel({4}, rng, 1e-10);
  const float expected[] = {-0.760066032f, 1.78967011f, 1.21075308f, 3.18056583f};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(g[i], expected[i], 4.0f * 1.2e-7f * std::fabs(expected[i])) << i;
  replay.next_u64();
  EXPECT_EQ(rng.next_u64(), replay.next_u64());
}

}  // namespace
}  // namespace rc::model
