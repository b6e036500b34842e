// matmul (all four forms) and linear: finite-difference checks, comparison of the forward with a
// plain triple loop over odd shapes, bit equality across thread counts, shape errors.
#include <gtest/gtest.h>

#include <string>

#include "autodiff/ops.hpp"
#include "core/error.hpp"
#include "core/thread_pool.hpp"
#include "gradcheck_util.hpp"

namespace rc::ad {
namespace {

using testing::grad_ok;
using testing::rand;

// Reference: C[b] = A[b or shared] B[b or shared] by triple loop in double.
Tensor naive_matmul(const Tensor& a, const Tensor& b) {
  const bool a3 = a.ndim() == 3, b3 = b.ndim() == 3;
  const int64_t batch = a3 ? a.dim(0) : (b3 ? b.dim(0) : 1);
  const int64_t m = a.dim(-2), k = a.dim(-1), n = b.dim(-1);
  Tensor c((a3 || b3) ? Shape{batch, m, n} : Shape{m, n});
  for (int64_t bi = 0; bi < batch; ++bi)
    for (int64_t i = 0; i < m; ++i)
      for (int64_t j = 0; j < n; ++j) {
        double s = 0.0;
        for (int64_t q = 0; q < k; ++q)
          s += static_cast<double>(a[(a3 ? bi * m * k : 0) + i * k + q]) * b[(b3 ? bi * k * n : 0) + q * n + j];
        c[bi * m * n + i * n + j] = static_cast<float>(s);
      }
  return c;
}

const std::pair<Shape, Shape> kForms[] = {
    {{3, 5}, {5, 4}},        // [M,K] x [K,N]
    {{3, 5}, {4, 5, 2}},     // [M,K] x [B,K,N]  (shared left, GraphConv's att x h)
    {{4, 3, 5}, {5, 2}},     // [B,M,K] x [K,N]  (shared right: one big GEMM)
    {{2, 3, 5}, {2, 5, 4}},  // [B,M,K] x [B,K,N]
};

TEST(AutodiffLinalg, MatmulGradientsAllForms) {
  uint64_t seed = 100;
  for (const auto& [sa, sb] : kForms) {
    SCOPED_TRACE(core::shape_str(sa) + " x " + core::shape_str(sb));
    EXPECT_TRUE(grad_ok([](const std::vector<Var>& v) { return matmul(v[0], v[1]); },
                        {rand(sa, seed), rand(sb, seed + 1)}));
    seed += 2;
  }
}

TEST(AutodiffLinalg, SharedLeftGradientOverManyBatchGroups) {
  // 19 batch items span three summation groups of the shared-operand gradient.
  EXPECT_TRUE(grad_ok([](const std::vector<Var>& v) { return matmul(v[0], v[1]); },
                      {rand({3, 4}, 7), rand({19, 4, 2}, 8)}));
}

TEST(AutodiffLinalg, MatmulForwardMatchesNaive) {
  const std::pair<Shape, Shape> odd[] = {
      {{1, 1}, {1, 1}}, {{7, 13}, {13, 1}}, {{17, 31}, {3, 31, 19}}, {{5, 37, 29}, {29, 11}}, {{3, 1, 67}, {3, 67, 5}}};
  uint64_t seed = 200;
  for (const auto& [sa, sb] : odd) {
    Tensor a = rand(sa, seed++), b = rand(sb, seed++);
    Tensor c = matmul(Var(a), Var(b)).value();
    Tensor ref = naive_matmul(a, b);
    ASSERT_EQ(c.shape(), ref.shape());
    for (int64_t i = 0; i < c.numel(); ++i)
      ASSERT_NEAR(c[i], ref[i], 1e-5f * (1.0f + std::fabs(ref[i]))) << core::shape_str(sa) << " x " << core::shape_str(sb);
  }
}

TEST(AutodiffLinalg, GradientsIdenticalForAnyThreadCount) {
  const int saved = core::num_threads();
  Tensor a = rand({21, 33}, 1), b = rand({40, 33, 18}, 2), w = rand({40, 21, 18}, 3);
  std::vector<Tensor> ga, gb;
  for (int threads : {1, 2, 3}) {
    core::set_num_threads(threads);
    Var va(a, true), vb(b, true);
    backward(sum_all(mul(matmul(va, vb), Var(w))));
    ga.push_back(va.grad());
    gb.push_back(vb.grad());
  }
  core::set_num_threads(saved);
  for (size_t t = 1; t < ga.size(); ++t) {
    EXPECT_EQ(ga[t].values(), ga[0].values()) << "thread count changed dA";
    EXPECT_EQ(gb[t].values(), gb[0].values()) << "thread count changed dB";
  }
}

TEST(AutodiffLinalg, LinearGradients) {
  EXPECT_TRUE(grad_ok([](const std::vector<Var>& v) { return linear(v[0], v[1], v[2]); },
                      {rand({2, 3, 4}, 1), rand({5, 4}, 2), rand({5}, 3)}));
  EXPECT_TRUE(grad_ok([](const std::vector<Var>& v) { return linear(v[0], v[1], Var()); },
                      {rand({3, 4}, 4), rand({2, 4}, 5)}));
}

TEST(AutodiffLinalg, LinearKnownValues) {
  // y = x W^T + b with x [1,2] = (1, 2), W = [[1, 0], [3, 4], [-1, 1]], b = (0.5, 0, 1).
  Var x(Tensor({1, 2}, {1, 2}));
  Var w(Tensor({3, 2}, {1, 0, 3, 4, -1, 1}));
  Var b(Tensor({3}, {0.5f, 0, 1}));
  testing::expect_values(linear(x, w, b).value(), {1.5f, 11.0f, 2.0f}, 0.0f);
}

TEST(AutodiffLinalg, ShapeErrors) {
  auto expect_msg = [](auto&& fn, const std::string& op, const std::string& s1, const std::string& s2) {
    try {
      fn();
      ADD_FAILURE() << "expected rc::Error";
    } catch (const rc::Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(op), std::string::npos) << msg;
      EXPECT_NE(msg.find(s1), std::string::npos) << msg;
      EXPECT_NE(msg.find(s2), std::string::npos) << msg;
    }
  };
  expect_msg([] { matmul(Var(Tensor({2, 3})), Var(Tensor({4, 5}))); }, "matmul", "[2, 3]", "[4, 5]");
  expect_msg([] { matmul(Var(Tensor({2, 2, 3})), Var(Tensor({3, 3, 5}))); }, "matmul", "[2, 2, 3]", "[3, 3, 5]");
  expect_msg([] { matmul(Var(Tensor({3})), Var(Tensor({3, 5}))); }, "matmul", "[3]", "[3, 5]");
  expect_msg([] { linear(Var(Tensor({2, 3})), Var(Tensor({4, 5})), Var()); }, "linear", "[2, 3]", "[4, 5]");
  expect_msg([] { linear(Var(Tensor({2, 5})), Var(Tensor({4, 5})), Var(Tensor({3}))); }, "linear", "[3]", "[4, 5]");
}

}  // namespace
}  // namespace rc::ad
