// BatchNorm1d and dropout: finite-difference checks (train w.r.t. x, weight, bias; eval), torch
// reference numbers, running statistics computed by hand, dropout masks and errors.
#include <gtest/gtest.h>

#include "autodiff/ops.hpp"
#include "core/error.hpp"
#include "core/thread_pool.hpp"
#include "gradcheck_util.hpp"

namespace rc::ad {
namespace {

using testing::expect_same_function;
using testing::expect_values;
using testing::grad_ok;
using testing::rand;

BatchNormBuffers fresh_buffers(int64_t c) {
  BatchNormBuffers b;
  b.running_mean = Tensor({c}, 0.0f);
  b.running_var = Tensor({c}, 1.0f);
  return b;
}

TEST(AutodiffNorm, BatchNormTrainGradients) {
  const Tensor x = rand({6, 4}, 1, -2.0f, 2.0f), w = rand({4}, 2, 0.5f, 1.5f), b = rand({4}, 3);
  EXPECT_TRUE(grad_ok(
      [](const std::vector<Var>& v) {
        BatchNormBuffers buf = fresh_buffers(4);
        return batch_norm1d(v[0], v[1], v[2], buf, true);
      },
      {x, w, b}));
}

TEST(AutodiffNorm, BatchNormEvalGradients) {
  const Tensor x = rand({5, 3}, 4, -2.0f, 2.0f), w = rand({3}, 5, 0.5f, 1.5f), b = rand({3}, 6);
  BatchNormBuffers buf;
  buf.running_mean = Tensor({3}, {0.3f, -0.2f, 0.1f});
  buf.running_var = Tensor({3}, {0.5f, 2.0f, 1.5f});
  EXPECT_TRUE(grad_ok(
      [&buf](const std::vector<Var>& v) { return batch_norm1d(v[0], v[1], v[2], buf, false); }, {x, w, b}));
  EXPECT_EQ(buf.num_batches_tracked, 0);  // eval never updates
  expect_values(buf.running_mean, {0.3f, -0.2f, 0.1f}, 0.0f);
}

// Reference numbers from torch 1.13-style BatchNorm1d(3) on a fixed input, printed by
//   /usr/bin/python3 -c '
//   import torch
//   x = torch.tensor([[0.5,-1.0,2.0],[1.5,0.0,-2.0],[-0.5,3.0,1.0],[2.5,1.0,0.0]], requires_grad=True)
//   bn = torch.nn.BatchNorm1d(3)
//   with torch.no_grad(): bn.weight.copy_(torch.tensor([1.0,2.0,-0.5])); bn.bias.copy_(torch.tensor([0.0,0.5,1.0]))
//   gw = torch.tensor([[1.0,-2.0,0.5],[0.25,1.0,-1.0],[2.0,0.5,1.5],[-1.0,0.75,0.25]])
//   y = bn(x); (y*gw).sum().backward()
//   print(y.flatten().tolist(), bn.running_mean.tolist(), bn.running_var.tolist(), int(bn.num_batches_tracked))
//   print(x.grad.flatten().tolist(), bn.weight.grad.tolist(), bn.bias.grad.tolist())
//   bn.eval(); print(bn(x).flatten().tolist())'
TEST(AutodiffNorm, BatchNormMatchesTorch) {
  Var x(Tensor({4, 3}, {0.5f, -1.0f, 2.0f, 1.5f, 0.0f, -2.0f, -0.5f, 3.0f, 1.0f, 2.5f, 1.0f, 0.0f}), true);
  Var w(Tensor({3}, {1.0f, 2.0f, -0.5f}), true);
  Var b(Tensor({3}, {0.0f, 0.5f, 1.0f}), true);
  Tensor gw({4, 3}, {1.0f, -2.0f, 0.5f, 0.25f, 1.0f, -1.0f, 2.0f, 0.5f, 1.5f, -1.0f, 0.75f, 0.25f});
  BatchNormBuffers buf = fresh_buffers(3);
  Var y = batch_norm1d(x, w, b, buf, true);
  // Tolerance: a few float32 ulps of values of size ~1-4 (different summation/rounding order).
  const float tol = 2e-6f;
  expect_values(y.value(), {-0.4472118020057678f, -1.8664264678955078f, 0.40839338302612305f, 0.4472118020057678f,
                            -0.5141827464103699f, 1.7606370449066162f, -1.3416354656219482f, 3.542548179626465f,
                            0.7464542984962463f, 1.3416354656219482f, 0.8380609154701233f, 1.0845152139663696f},
                tol);
  // Running statistics, also by hand: column 0 has mean 1 and unbiased variance 5/3, so
  // running_mean = 0.1 * 1 = 0.1 and running_var = 0.9 * 1 + 0.1 * 5/3 = 1.0666667;
  // column 1: mean 0.75, unbiased var 8.75/3 -> 0.075, 1.1916667.
  expect_values(buf.running_mean, {0.10000000149011612f, 0.07500000298023224f, 0.02500000037252903f}, 1e-8f);
  expect_values(buf.running_var, {1.066666603088379f, 1.191666603088379f, 1.191666603088379f}, 1e-7f);
  EXPECT_NEAR(buf.running_var[0], 0.9 + 0.1 * 5.0 / 3.0, 1e-7);
  EXPECT_NEAR(buf.running_var[1], 0.9 + 0.1 * 8.75 / 3.0, 1e-7);
  EXPECT_EQ(buf.num_batches_tracked, 1);
  backward(sum_all(mul(y, Var(gw))));
  expect_values(x.grad(), {-0.04471767321228981f, -1.690309762954712f, 0.21973827481269836f, 0.15652061998844147f,
                           1.7385969161987305f, 0.07968747615814209f, -0.022350067272782326f, -0.82099848985672f,
                           -0.28010818362236023f, -0.08945288509130478f, 0.7727113962173462f, -0.01931757852435112f},
                tol);
  expect_values(w.grad(), {-4.360314846038818f, 2.7467448711395264f, 2.8312602043151855f}, 4e-6f);
  expect_values(b.grad(), {2.25f, 0.25f, 1.25f}, 0.0f);
  Var ye = batch_norm1d(x, w, b, buf, false);
  expect_values(ye.value(), {0.38729655742645264f, -1.4695148468017578f, 0.0953972339630127f, 1.3555378913879395f,
                             0.3625919818878174f, 1.927504062652588f, -0.580944836139679f, 5.858912467956543f,
                             0.5534239411354065f, 2.323779344558716f, 2.1946988105773926f, 1.0114506483078003f},
                4e-6f);
  EXPECT_EQ(buf.num_batches_tracked, 1);
  tape().clear();
}

TEST(AutodiffNorm, BatchNormWideIsThreadIndependent) {
  // 300 columns span two column blocks; results must not depend on the thread count.
  const int saved = core::num_threads();
  const Tensor x = rand({9, 300}, 7, -3.0f, 3.0f), g = rand({9, 300}, 8);
  std::vector<Tensor> ys, dxs;
  for (int threads : {1, 2, 3}) {
    core::set_num_threads(threads);
    BatchNormBuffers buf = fresh_buffers(300);
    Var vx(x, true), vw(Tensor({300}, 1.0f), true), vb(Tensor({300}, 0.0f), true);
    Var y = batch_norm1d(vx, vw, vb, buf, true);
    backward(sum_all(mul(y, Var(g))));
    ys.push_back(y.value());
    dxs.push_back(vx.grad());
  }
  core::set_num_threads(saved);
  for (size_t t = 1; t < ys.size(); ++t) {
    EXPECT_EQ(ys[t].values(), ys[0].values());
    EXPECT_EQ(dxs[t].values(), dxs[0].values());
  }
  // Each column of the output has mean 0 and biased variance 1 - eps-ish.
  for (int64_t c : {0, 150, 299}) {
    double s = 0, ss = 0;
    for (int64_t r = 0; r < 9; ++r) s += ys[0][r * 300 + c];
    for (int64_t r = 0; r < 9; ++r) ss += static_cast<double>(ys[0][r * 300 + c]) * ys[0][r * 300 + c];
    EXPECT_NEAR(s / 9, 0.0, 1e-6);
    EXPECT_NEAR(ss / 9, 1.0, 1e-4);
  }
}

TEST(AutodiffNorm, BatchNormErrors) {
  BatchNormBuffers buf = fresh_buffers(3);
  Var w(Tensor({3}, 1.0f)), b(Tensor({3}, 0.0f));
  EXPECT_THROW(batch_norm1d(Var(Tensor({1, 3})), w, b, buf, true), rc::Error);  // N = 1 in train
  EXPECT_NO_THROW(batch_norm1d(Var(Tensor({1, 3})), w, b, buf, false));         // fine in eval
  EXPECT_THROW(batch_norm1d(Var(Tensor({4, 2})), w, b, buf, true), rc::Error);  // C mismatch
  EXPECT_THROW(batch_norm1d(Var(Tensor({4, 3, 1})), w, b, buf, true), rc::Error);
  BatchNormBuffers empty;
  EXPECT_THROW(batch_norm1d(Var(Tensor({4, 3})), w, b, empty, true), rc::Error);
  EXPECT_EQ(buf.num_batches_tracked, 0);
}

TEST(AutodiffNorm, DropoutWithMaskGradient) {
  Tensor mask({3, 4}, {2, 0, 2, 2, 0, 0, 2, 2, 2, 0, 2, 0});
  EXPECT_TRUE(grad_ok([&mask](const std::vector<Var>& v) { return dropout_with_mask(v[0], mask); }, {rand({3, 4}, 9)}));
  EXPECT_THROW(dropout_with_mask(Var(Tensor({3})), mask), rc::Error);
}

TEST(AutodiffNorm, DropoutMaskFromRng) {
  const float p = 0.25f;
  Var x(Tensor({1000}, 1.0f), true);
  core::Rng rng(42), replay(42);
  Var y = dropout(x, p, true, rng);
  int64_t kept = 0;
  for (int64_t i = 0; i < 1000; ++i) {
    const bool keep = replay.uniform() >= p;  // the documented draw order
    ASSERT_EQ(y.value()[i], keep ? 1.0f / 0.75f : 0.0f) << i;
    kept += keep;
  }
  EXPECT_GT(kept, 700);
  EXPECT_LT(kept, 800);
  backward(sum_all(y));
  for (int64_t i = 0; i < 1000; ++i) ASSERT_EQ(x.grad()[i], y.value()[i]);
  // Eval and p = 0 are the identity and draw nothing.
  core::Rng untouched(7), ref(7);
  EXPECT_EQ(dropout(x, 0.5f, false, untouched).value().values(), x.value().values());
  EXPECT_EQ(dropout(x, 0.0f, true, untouched).value().values(), x.value().values());
  EXPECT_EQ(untouched.next_u64(), ref.next_u64());
  EXPECT_THROW(dropout(x, 1.5f, true, untouched), rc::Error);
  tape().clear();
}

TEST(AutodiffNorm, FusedBatchNormMatchesComposite) {
  // Tolerance: values/gradients of size ~1-3, float32 rounding through ~8 composite ops.
  const Tensor x = rand({7, 5}, 41, -2.0f, 2.0f), w = rand({5}, 42, 0.5f, 1.5f), b = rand({5}, 43);
  expect_same_function(
      [](const std::vector<Var>& v) {
        BatchNormBuffers buf = fresh_buffers(5);
        return batch_norm1d(v[0], v[1], v[2], buf, true);
      },
      [](const std::vector<Var>& v) {
        Var mu = mean(v[0], 0, true);
        Var s2 = var(v[0], 0, false, true);
        Var xhat = div(sub(v[0], mu), sqrt(add_scalar(s2, 1e-5f)));
        return add(mul(xhat, v[1]), v[2]);
      },
      {x, w, b}, 4e-6f);
}

}  // namespace
}  // namespace rc::ad
