// Layout ops: finite-difference checks, known values, errors.
#include <gtest/gtest.h>

#include "autodiff/ops.hpp"
#include "core/error.hpp"
#include "gradcheck_util.hpp"

namespace rc::ad {
namespace {

using testing::expect_values;
using testing::grad_ok;
using testing::rand;

TEST(AutodiffShape, Gradients) {
  const Tensor x = rand({2, 3, 4}, 1);
  EXPECT_TRUE(grad_ok([](const std::vector<Var>& v) { return reshape(v[0], {4, -1}); }, {x}));
  EXPECT_TRUE(grad_ok([](const std::vector<Var>& v) { return transpose(v[0], 0, 2); }, {x}));
  EXPECT_TRUE(grad_ok([](const std::vector<Var>& v) { return transpose(v[0], -1, 1); }, {x}));
  EXPECT_TRUE(grad_ok([](const std::vector<Var>& v) { return permute(v[0], {1, 2, 0}); }, {x}));
  EXPECT_TRUE(grad_ok([](const std::vector<Var>& v) { return slice(v[0], 1, 1, 3); }, {x}));
  EXPECT_TRUE(grad_ok([](const std::vector<Var>& v) { return slice(v[0], -1, 0, 1); }, {x}));
  for (int axis : {0, 1, 2}) {
    SCOPED_TRACE("concat axis " + std::to_string(axis));
    Shape s2 = x.shape();
    s2[static_cast<size_t>(axis)] = 2;
    EXPECT_TRUE(grad_ok([axis](const std::vector<Var>& v) { return concat({v[0], v[1], v[0]}, axis); },
                        {x, rand(s2, 2 + static_cast<uint64_t>(axis))}));
  }
  // split: weight the parts differently so a mixed-up order shows up.
  EXPECT_TRUE(grad_ok(
      [](const std::vector<Var>& v) {
        std::vector<Var> p = split(v[0], 2, {1, 2, 1});
        return concat({mul_scalar(p[2], 3.0f), p[0], exp(p[1])}, 2);
      },
      {x}));
}

TEST(AutodiffShape, KnownValues) {
  Var x(Tensor({2, 3}, {1, 2, 3, 4, 5, 6}));
  Var t = transpose(x, 0, 1);
  EXPECT_EQ(t.shape(), (Shape{3, 2}));
  expect_values(t.value(), {1, 4, 2, 5, 3, 6}, 0.0f);
  Var p = permute(Var(Tensor({2, 1, 3}, {1, 2, 3, 4, 5, 6})), {2, 0, 1});
  EXPECT_EQ(p.shape(), (Shape{3, 2, 1}));
  expect_values(p.value(), {1, 4, 2, 5, 3, 6}, 0.0f);
  expect_values(slice(x, 1, 1, 3).value(), {2, 3, 5, 6}, 0.0f);
  Var c = concat({x, Var(Tensor({2, 1}, {7, 8}))}, 1);
  EXPECT_EQ(c.shape(), (Shape{2, 4}));
  expect_values(c.value(), {1, 2, 3, 7, 4, 5, 6, 8}, 0.0f);
  std::vector<Var> parts = split(x, 0, {1, 1});
  ASSERT_EQ(parts.size(), 2u);
  expect_values(parts[1].value(), {4, 5, 6}, 0.0f);
  EXPECT_EQ(reshape(x, {3, 2}).shape(), (Shape{3, 2}));
}

TEST(AutodiffShape, Errors) {
  Var x(Tensor({2, 3}));
  EXPECT_THROW(reshape(x, {4, 2}), rc::Error);
  EXPECT_THROW(permute(x, {0, 0}), rc::Error);
  EXPECT_THROW(permute(x, {0}), rc::Error);
  EXPECT_THROW(transpose(x, 0, 2), rc::Error);
  EXPECT_THROW(slice(x, 1, 2, 4), rc::Error);
  EXPECT_THROW(split(x, 1, {1, 1}), rc::Error);
  EXPECT_THROW(concat({}, 0), rc::Error);
  try {
    concat({x, Var(Tensor({3, 3}))}, 1);
    FAIL() << "expected a shape error";
  } catch (const rc::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("concat"), std::string::npos) << msg;
    EXPECT_NE(msg.find("[2, 3]"), std::string::npos) << msg;
    EXPECT_NE(msg.find("[3, 3]"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace rc::ad
