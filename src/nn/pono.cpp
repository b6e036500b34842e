// PONO gate on the tape (see pono.hpp); the math is kernels/pono.cpp.
#include "nn/pono.hpp"

#include <memory>
#include <string>

#include "kernels/pono.hpp"
#include "nn/batch_norm.hpp"
#include "nn/exec.hpp"
#include "nn/op_util.hpp"
#include "nn/scratch.hpp"

namespace rc::nn {
namespace {
struct PonoSaved {
  core::Tensor n;        // (a - mean) / std   [B, K, F]
  core::Tensor s;        // sigmoid(b)         [B, K, F]
  core::Tensor inv_std;  // 1 / std            [B, F]
};
}  // namespace

ad::Var pono_gate(const ad::Var& a, const ad::Var& b, float eps) {
  const char* op = "nn::pono_gate";
  core::check_same_shape(a.shape(), b.shape(), op);
  detail::check_ndim(a.value(), 3, op, "a");
  const int64_t B = a.dim(0), K = a.dim(1), F = a.dim(2);
  if (K < 2) rc::fail("nn::pono_gate: needs at least 2 nodes for the unbiased variance, got " + std::to_string(K));
  const bool rec = ad::needs_grad({&a, &b});
  auto saved = rec ? core::make_recycled_shared<PonoSaved>() : nullptr;
  if (rec) {
    saved->n = core::Tensor(a.shape());
    saved->s = core::Tensor(a.shape());
    saved->inv_std = core::Tensor({B, F});
  }
  core::Tensor out(a.shape());
  {
    ScratchLease stats(2 * kernels::pono_forward_scratch(B, F));
    kernels::pono_forward(pool_exec(), a.value().data(), b.value().data(), B, K, F, decimal_of(eps), out.data(),
                          rec ? saved->n.data() : nullptr, rec ? saved->s.data() : nullptr,
                          rec ? saved->inv_std.data() : nullptr, stats.doubles());
  }
  ad::Var result = ad::make_result(std::move(out), rec, op);
  if (!rec) return result;
  ad::record(result, [an = a.node(), bn = b.node(), saved, B, K, F](const ad::Node& o) {
    core::Tensor da = ad::wants_grad(an) ? core::Tensor(an->value.shape()) : core::Tensor();
    core::Tensor db = ad::wants_grad(bn) ? core::Tensor(bn->value.shape()) : core::Tensor();
    ScratchLease stats(2 * kernels::pono_backward_scratch(B, F));
    kernels::pono_backward(pool_exec(), o.grad.data(), saved->n.data(), saved->s.data(), saved->inv_std.data(), B,
                           K, F, da.numel() ? da.data() : nullptr, db.numel() ? db.data() : nullptr,
                           stats.doubles());
    if (da.numel()) ad::give_grad(an, std::move(da));
    if (db.numel()) ad::give_grad(bn, std::move(db));
  });
  return result;
}

}  // namespace rc::nn
