// matmul (the four batched forms) and torch.nn.Linear, forward and backward through core::gemm.
//
// Every product, including the transposed ones of the backward pass, is a (batched) GEMM call;
// nothing here loops over K itself. The one reduction over the batch (dA of a shared left operand)
// is summed over a fixed number of batch groups in a fixed order, so it is thread-independent.
// Broadcasting beyond these forms (e.g. [B1,B2,M,K]) is not supported: reshape first.
#include <algorithm>
#include <string>
#include <vector>

#include "autodiff/op_util.hpp"
#include "autodiff/ops.hpp"
#include "core/gemm.hpp"

namespace rc::ad {

using detail::NodePtr;
using detail::record;

namespace {

// C[m,n] (+)= op(A) op(B) for row-major contiguous operands. A is [m,k] (or [k,m] if ta),
// B is [k,n] (or [n,k] if tb).
core::GemmArgs gemm_args(bool ta, bool tb, int64_t m, int64_t n, int64_t k, const float* a,
                         const float* b, float* c, float beta) {
  core::GemmArgs g;
  g.trans_a = ta;
  g.trans_b = tb;
  g.m = m;
  g.n = n;
  g.k = k;
  g.a = a;
  g.lda = ta ? m : k;
  g.b = b;
  g.ldb = tb ? k : n;
  g.c = c;
  g.ldc = n;
  g.beta = beta;
  return g;
}

void gemm(bool ta, bool tb, int64_t m, int64_t n, int64_t k, const float* a, const float* b, float* c,
          float beta) {
  if (m == 0 || n == 0) return;
  core::gemm(gemm_args(ta, tb, m, n, k, a, b, c, beta));
}

void gemm_batched(bool ta, bool tb, int64_t m, int64_t n, int64_t k, const float* a, int64_t sa,
                  const float* b, int64_t sb, float* c, int64_t sc, float beta, int64_t count) {
  if (m == 0 || n == 0 || count == 0) return;
  core::gemm_batched(gemm_args(ta, tb, m, n, k, a, b, c, beta), count, sa, sb, sc);
}

// Batch items per group when summing dA = sum_b dC_b B_b^T over the batch. A fixed constant (not
// the thread count) so the summation order never changes.
constexpr int64_t kBatchGroup = 8;

// dA[m,k] += sum_b dC_b [m,n] * B_b^T ([n,k] stored as B_b [k,n]).
void shared_left_grad(int64_t batch, int64_t m, int64_t n, int64_t k, const float* dc,
                      const float* bmat, float* da) {
  if (batch == 0 || m == 0 || k == 0) return;
  const int64_t groups = (batch + kBatchGroup - 1) / kBatchGroup;
  std::vector<float> partial(static_cast<size_t>(groups * m * k), 0.0f);
  // Each group's partial sum is a GEMM chain over its batch items (beta = 1 after the first).
  core::parallel_for(groups, 1, [&](int64_t g0, int64_t g1) {
    for (int64_t g = g0; g < g1; ++g) {
      float* p = partial.data() + g * m * k;
      const int64_t b1 = std::min(batch, (g + 1) * kBatchGroup);
      for (int64_t bi = g * kBatchGroup; bi < b1; ++bi)
        gemm(false, true, m, k, n, dc + bi * m * n, bmat + bi * k * n, p, bi == g * kBatchGroup ? 0.0f : 1.0f);
    }
  });
  const int64_t mk = m * k;
  for (int64_t g = 0; g < groups; ++g) {
    const float* p = partial.data() + g * mk;
    for (int64_t i = 0; i < mk; ++i) da[i] += p[i];
  }
}

}  // namespace

// Eq. 1 building block (GraphConv uses att [K,K] x h [B,K,F]).
//   2D x 2D: C [M,N] = A [M,K] B [K,N];           dA = dC B^T,  dB = A^T dC
//   2D x 3D: C_b = A B_b (A shared);               dA = sum_b dC_b B_b^T,  dB_b = A^T dC_b
//   3D x 2D: C = A B with A viewed as [B M, K];     dA = dC B^T,  dB = A^T dC (one GEMM each)
//   3D x 3D: C_b = A_b B_b;                         dA_b = dC_b B_b^T,  dB_b = A_b^T dC_b
Var matmul(const Var& a, const Var& b) {
  const Shape& sa = a.shape();
  const Shape& sb = b.shape();
  const int na = a.ndim(), nb = b.ndim();
  auto bad = [&](const std::string& why) { detail::shape_fail("matmul", sa, sb, why); };
  if (na < 2 || na > 3 || nb < 2 || nb > 3) bad("supported: [M,K]x[K,N], [M,K]x[B,K,N], [B,M,K]x[K,N], [B,M,K]x[B,K,N]");
  const int64_t m = sa[static_cast<size_t>(na - 2)], k = sa[static_cast<size_t>(na - 1)];
  const int64_t k2 = sb[static_cast<size_t>(nb - 2)], n = sb[static_cast<size_t>(nb - 1)];
  if (k != k2) bad("inner dimensions differ: " + std::to_string(k) + " vs " + std::to_string(k2));
  int64_t batch = 1;
  if (na == 3 && nb == 3) {
    if (sa[0] != sb[0]) bad("batch sizes differ");
    batch = sa[0];
  } else if (na == 3) {
    batch = sa[0];
  } else if (nb == 3) {
    batch = sb[0];
  }
  Shape out_shape = (na == 2 && nb == 2) ? Shape{m, n} : Shape{batch, m, n};
  Tensor out(out_shape);
  const float* pa = a.value().data();
  const float* pb = b.value().data();
  if (na == 2 && nb == 2) {
    gemm(false, false, m, n, k, pa, pb, out.data(), 0.0f);
  } else if (na == 3 && nb == 2) {
    gemm(false, false, batch * m, n, k, pa, pb, out.data(), 0.0f);
  } else {
    gemm_batched(false, false, m, n, k, pa, na == 3 ? m * k : 0, pb, k * n, out.data(), m * n, 0.0f, batch);
  }
  const bool rec = needs_grad({&a, &b});
  Var res = make_result(std::move(out), rec, "matmul");
  if (!rec) return res;
  NodePtr an = a.node(), bn = b.node();
  const bool ga = a.requires_grad(), gb = b.requires_grad();
  record(res, [an, bn, ga, gb, na, nb, batch, m, n, k](const Node& o) {
    const float* dc = o.grad.data();
    const float* av = an->value.data();
    const float* bv = bn->value.data();
    if (na == 2 && nb == 2) {
      if (ga) gemm(false, true, m, k, n, dc, bv, an->grad_buffer().data(), 1.0f);
      if (gb) gemm(true, false, k, n, m, av, dc, bn->grad_buffer().data(), 1.0f);
    } else if (na == 3 && nb == 2) {
      if (ga) gemm(false, true, batch * m, k, n, dc, bv, an->grad_buffer().data(), 1.0f);
      if (gb) gemm(true, false, k, n, batch * m, av, dc, bn->grad_buffer().data(), 1.0f);
    } else if (na == 2 && nb == 3) {
      if (ga) shared_left_grad(batch, m, n, k, dc, bv, an->grad_buffer().data());
      if (gb) gemm_batched(true, false, k, n, m, av, 0, dc, m * n, bn->grad_buffer().data(), k * n, 1.0f, batch);
    } else {
      if (ga) gemm_batched(false, true, m, k, n, dc, m * n, bv, k * n, an->grad_buffer().data(), m * k, 1.0f, batch);
      if (gb) gemm_batched(true, false, k, n, m, av, m * k, dc, m * n, bn->grad_buffer().data(), k * n, 1.0f, batch);
    }
  });
  return res;
}

// torch.nn.Linear: y [R, out] = x [R, in] W^T + bias, rows R = all leading axes of x.
//   dx = dy W;  dW = dy^T x;  dbias = sum over rows of dy (double)
Var linear(const Var& x, const Var& weight, const Var& bias) {
  const Shape& sx = x.shape();
  const Shape& sw = weight.shape();
  if (weight.ndim() != 2) detail::shape_fail("linear", sx, sw, "weight must be [out, in]");
  if (x.ndim() < 1 || sx.back() != sw[1])
    detail::shape_fail("linear", sx, sw, "x must be [..., in] with in = weight.shape[1]");
  const int64_t in = sw[1], outf = sw[0];
  if (bias.defined() && bias.shape() != Shape{outf})
    detail::shape_fail("linear", bias.shape(), sw, "bias must be [out]");
  const int64_t rows = in == 0 ? (x.numel() == 0 ? 0 : 1) : x.numel() / in;
  Shape out_shape = sx;
  out_shape.back() = outf;
  Tensor out(out_shape);
  gemm(false, true, rows, outf, in, x.value().data(), weight.value().data(), out.data(), 0.0f);
  if (bias.defined()) {
    const float* pb = bias.value().data();
    float* po = out.data();
    detail::parallel_range(rows, std::max<int64_t>(1, detail::kParallelGrain / std::max<int64_t>(outf, 1)),
                           [&](int64_t r0, int64_t r1) {
                             for (int64_t r = r0; r < r1; ++r)
                               for (int64_t j = 0; j < outf; ++j) po[r * outf + j] += pb[j];
                           });
  }
  const bool rec = needs_grad({&x, &weight, &bias});
  Var res = make_result(std::move(out), rec, "linear");
  if (!rec) return res;
  NodePtr xn = x.node(), wn = weight.node(), bn = bias.node();
  const bool gx = x.requires_grad(), gw = weight.requires_grad(), gbias = bias.requires_grad();
  record(res, [xn, wn, bn, gx, gw, gbias, rows, in, outf](const Node& o) {
    const float* dy = o.grad.data();
    if (gx) gemm(false, false, rows, in, outf, dy, wn->value.data(), xn->grad_buffer().data(), 1.0f);
    if (gw) gemm(true, false, outf, in, rows, dy, xn->value.data(), wn->grad_buffer().data(), 1.0f);
    if (gbias) {
      std::vector<double> acc(static_cast<size_t>(outf), 0.0);
      for (int64_t r = 0; r < rows; ++r)
        for (int64_t j = 0; j < outf; ++j) acc[static_cast<size_t>(j)] += dy[r * outf + j];
      float* db = bn->grad_buffer().data();
      for (int64_t j = 0; j < outf; ++j) db[j] += static_cast<float>(acc[static_cast<size_t>(j)]);
    }
  });
  return res;
}

}  // namespace rc::ad
