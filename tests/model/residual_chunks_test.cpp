// Eq. 3 in both forms on hand-checkable numbers, and the gradients of the assembly.
#include "model/residual_chunks.hpp"

#include <gtest/gtest.h>

#include "support/gradcheck.hpp"
#include "core/error.hpp"

namespace rc::model {
namespace {

// One sample, one node, T = 5: x = [10, 20, 30, 40, 50]; two chunks of lengths 3, 2;
// chunk 1 output o1 = [1, 2, 3, x, x], chunk 2 output o2 = [x, x, x, 4, 5] (x = unused).
const core::Tensor kX({1, 1, 5}, {10, 20, 30, 40, 50});
const core::Tensor kO1({1, 1, 5}, {1, 2, 3, 100, 200});
const core::Tensor kO2({1, 1, 5}, {300, 400, 500, 4, 5});

TEST(ResidualChunks, FrameLevelCumulativeResidual) {
  const core::Tensor p = assemble_chunks(kX, {ad::Var(kO1), ad::Var(kO2)}, {3, 2}, ResidualMode::FrameCumulative).value();
  // pred[t] = pred[t-1] + o_chunk(t)[t], pred[-1] = x[T-1] = 50
  EXPECT_EQ(p.values(), (std::vector<float>{51, 53, 56, 60, 65}));
}

TEST(ResidualChunks, ChunkLevelResidualAsEq3) {
  const core::Tensor p = assemble_chunks(kX, {ad::Var(kO1), ad::Var(kO2)}, {3, 2}, ResidualMode::ChunkLevel).value();
  // ch_0 = last 3 input frames [30, 40, 50]; ch_1 = o1[0..3) + ch_0 = [31, 42, 53];
  // ch_2 = o2[3..5) + the last 2 frames of ch_1 [42, 53] = [46, 58]
  EXPECT_EQ(p.values(), (std::vector<float>{31, 42, 53, 46, 58}));
}

TEST(ResidualChunks, OneChunkChunkLevelIsTheGlobalResidual) {
  const core::Tensor p = assemble_chunks(kX, {ad::Var(kO1)}, {5}, ResidualMode::ChunkLevel).value();
  EXPECT_EQ(p.values(), (std::vector<float>{11, 22, 33, 140, 250}));  // x + o
}

TEST(ResidualChunks, Gradients) {
  core::Rng rng(3);
  const core::Tensor x = ad::uniform_tensor({2, 3, 7}, rng);
  const std::vector<core::Tensor> in{ad::uniform_tensor({2, 3, 7}, rng), ad::uniform_tensor({2, 3, 7}, rng),
                                     ad::uniform_tensor({2, 3, 7}, rng)};
  for (ResidualMode m : {ResidualMode::FrameCumulative, ResidualMode::ChunkLevel}) {
    const auto r = ad::gradcheck(
        [&](const std::vector<ad::Var>& v) { return assemble_chunks(x, ad::VarList(v.begin(), v.end()), {3, 2, 2}, m); }, in);
    EXPECT_TRUE(r.ok) << r.message;
  }
}

TEST(ResidualChunks, LengthsMustCoverTheOutput) {
  EXPECT_THROW(assemble_chunks(kX, {ad::Var(kO1), ad::Var(kO2)}, {3, 1}, ResidualMode::FrameCumulative), rc::Error);
  EXPECT_THROW(assemble_chunks(kX, {ad::Var(kO1)}, {3, 2}, ResidualMode::FrameCumulative), rc::Error);
}

}  // namespace
}  // namespace rc::model
