// Gather/scatter: finite-difference checks (repeated and missing indices), known values, errors.
#include <gtest/gtest.h>

#include "autodiff/ops.hpp"
#include "core/error.hpp"
#include "gradcheck_util.hpp"

namespace rc::ad {
namespace {

using testing::expect_same_function;
using testing::expect_values;
using testing::grad_ok;
using testing::rand;

TEST(AutodiffIndex, Gradients) {
  // Index 2 repeated, index 1 never used.
  const std::vector<int64_t> idx{2, 0, 2, 3};
  EXPECT_TRUE(grad_ok([&](const std::vector<Var>& v) { return index_select(v[0], 1, idx); }, {rand({2, 4, 3}, 1)}));
  EXPECT_TRUE(grad_ok([&](const std::vector<Var>& v) { return index_select(v[0], 0, idx); }, {rand({5, 3}, 2)}));
  EXPECT_TRUE(grad_ok([&](const std::vector<Var>& v) { return scatter_add(v[0], 1, idx, 5); }, {rand({2, 4, 3}, 3)}));
  EXPECT_TRUE(grad_ok([&](const std::vector<Var>& v) { return scatter_mean(v[0], 1, idx, 5); }, {rand({2, 4, 3}, 4)}));
  EXPECT_TRUE(grad_ok([&](const std::vector<Var>& v) { return scatter_mean(v[0], -1, idx, 4); }, {rand({3, 4}, 5)}));
}

TEST(AutodiffIndex, KnownValues) {
  Var x(Tensor({2, 3}, {1, 2, 3, 4, 5, 6}));
  expect_values(index_select(x, 1, {2, 2, 0}).value(), {3, 3, 1, 6, 6, 4}, 0.0f);
  expect_values(index_select(x, 0, {1}).value(), {4, 5, 6}, 0.0f);
  // Slot 0 gets columns 0 and 2, slot 1 column 1, slot 2 nothing.
  expect_values(scatter_add(x, 1, {0, 1, 0}, 3).value(), {4, 2, 0, 10, 5, 0}, 0.0f);
  expect_values(scatter_mean(x, 1, {0, 1, 0}, 3).value(), {2, 2, 0, 5, 5, 0}, 0.0f);
  // Gradient of scatter_mean: each source element gets g / count of its slot.
  Var s(Tensor({3}, {1, 2, 3}), true);
  backward(sum_all(scatter_mean(s, 0, {0, 1, 0}, 2)));
  expect_values(s.grad(), {0.5f, 1.0f, 0.5f}, 0.0f);
}

TEST(AutodiffIndex, Errors) {
  Var x(Tensor({2, 3}));
  EXPECT_THROW(index_select(x, 1, {3}), rc::Error);
  EXPECT_THROW(index_select(x, 1, {-1}), rc::Error);
  EXPECT_THROW(scatter_add(x, 1, {0, 1}, 2), rc::Error);      // index length != 3
  EXPECT_THROW(scatter_add(x, 1, {0, 1, 2}, 2), rc::Error);   // 2 >= out_size
  EXPECT_THROW(scatter_mean(x, 2, {0, 1, 2}, 3), rc::Error);  // bad axis
}

TEST(AutodiffIndex, ScatterMeanMatchesComposite) {
  // scatter_mean = scatter_add / count, count >= 1 for every slot here.
  const std::vector<int64_t> idx{1, 0, 1, 2, 1};
  expect_same_function([&](const std::vector<Var>& v) { return scatter_mean(v[0], 1, idx, 3); },
                       [&](const std::vector<Var>& v) {
                         Var counts(Tensor({3, 1}, {1.0f, 3.0f, 1.0f}));
                         return div(scatter_add(v[0], 1, idx, 3), reshape(counts, {1, 3, 1}));
                       },
                       {rand({2, 5, 4}, 51)}, 1e-6f);
}

}  // namespace
}  // namespace rc::ad
