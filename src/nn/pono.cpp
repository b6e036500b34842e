// PONO gate on the tape (see pono.hpp); the math is kernels/pono.cpp.
#include "nn/pono.hpp"

#include <memory>
#include <string>

#include "kernels/pono.hpp"
#include "nn/batch_norm.hpp"
#include "nn/op_util.hpp"
#include "nn/pool_exec.hpp"
#include "nn/scratch.hpp"

namespace rc::nn {
ad::Var pono_gate(const ad::Var& a, const ad::Var& b, float eps) {
  const char* op = "nn::pono_gate";
  core::check_same_shape(a.shape(), b.shape(), op);
  detail::check_ndim(a.value(), 3, op, "a");
  const int64_t B = a.dim(0), K = a.dim(1), F = a.dim(2);
  if (K < 2) rc::fail("nn::pono_gate: needs at least 2 nodes for the unbiased variance, got " + std::to_string(K));
  const bool rec = ad::needs_grad({&a, &b});
  const double e = decimal_of(eps);
  core::Tensor out = core::Tensor::uninit(a.shape());  // out, da, db: written whole by the kernels
  {
    ScratchLease stats(2 * kernels::pono_forward_scratch(B, F));
    kernels::pono_forward(pool_exec(), a.value().data(), b.value().data(), B, K, F, e, out.data(), nullptr, nullptr,
                          nullptr, stats.doubles());
  }
  ad::Var result = ad::make_result(std::move(out), rec, op);
  if (!rec) return result;
  // Keeps nothing but a and b (their nodes hold them anyway): the backward runs the forward kernel
  // again for the normalised a, sigmoid(b) and 1/std, the same values bit for bit, instead of
  // keeping two [B, K, F] tensors per gate (docs/memory.md).
  ad::record(result, [an = a.node(), bn = b.node(), e, B, K, F](const ad::Node& o) {
    core::Tensor da = ad::wants_grad(an) ? core::Tensor::uninit(an->value.shape()) : core::Tensor();
    core::Tensor db = ad::wants_grad(bn) ? core::Tensor::uninit(bn->value.shape()) : core::Tensor();
    const size_t n = size_t(B * K * F);
    ScratchLease fwd(3 * n + size_t(B * F));
    float* out_unused = fwd.data();
    float* norm = out_unused + n;
    float* gate = norm + n;
    float* inv_std = gate + n;
    {
      ScratchLease stats(2 * kernels::pono_forward_scratch(B, F));
      kernels::pono_forward(pool_exec(), an->value.data(), bn->value.data(), B, K, F, e, out_unused, norm, gate,
                            inv_std, stats.doubles());
    }
    ScratchLease stats(2 * kernels::pono_backward_scratch(B, F));
    kernels::pono_backward(pool_exec(), o.grad.data(), norm, gate, inv_std, B, K, F,
                           da.numel() ? da.data() : nullptr, db.numel() ? db.data() : nullptr, stats.doubles());
    if (da.numel()) ad::give_grad(an, std::move(da));
    if (db.numel()) ad::give_grad(bn, std::move(db));
  });
  return result;
}

}  // namespace rc::nn
