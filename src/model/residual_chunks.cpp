// Residual chunk assembly on the tape (see residual_chunks.hpp); the math is
// kernels/residual_chunks.cpp.
#include "model/residual_chunks.hpp"

#include <memory>
#include <numeric>
#include <string>

#include "core/error.hpp"
#include "kernels/residual_chunks.hpp"

namespace rc::model {

ad::Var assemble_chunks(const core::Tensor& x, const ad::VarList& outs,
                        const std::vector<int>& lengths, ResidualMode mode) {
  if (outs.empty() || outs.size() != lengths.size())
    rc::fail("assemble_chunks: need one decoder output per chunk length");
  if (x.ndim() != 3) rc::fail("assemble_chunks: x must be [B, K, T_in]");
  const core::Shape shape = outs[0].shape();
  for (const ad::Var& o : outs) core::check_same_shape(o.shape(), shape, "assemble_chunks (chunk outputs)");
  const int64_t B = shape[0], K = shape[1], T = shape[2], Tin = x.dim(2);
  if (x.dim(0) != B || x.dim(1) != K) rc::fail("assemble_chunks: x and the decoder outputs disagree in B or K");
  if (std::accumulate(lengths.begin(), lengths.end(), 0) != T)
    rc::fail("assemble_chunks: chunk lengths do not sum to T_out = " + std::to_string(T));
  // frame -> chunk
  auto owner = core::make_recycled_shared<core::RecycledVector<int>>(size_t(T));
  {
    int t = 0;
    for (size_t c = 0; c < lengths.size(); ++c)
      for (int i = 0; i < lengths[c]; ++i) (*owner)[size_t(t++)] = int(c);
  }
  for (int L : lengths)
    if (mode == ResidualMode::ChunkLevel && L > Tin) rc::fail("assemble_chunks: a chunk is longer than the input");
  core::Tensor pred({B, K, T});
  const int64_t rows = B * K;
  core::RecycledVector<const float*> out_ptrs;
  for (const ad::Var& o : outs) out_ptrs.push_back(o.value().data());
  auto lens = core::make_recycled_shared<core::RecycledVector<int>>(lengths.begin(), lengths.end());
  kernels::residual_chunks_forward(x.data(), rows, Tin, T, out_ptrs.data(), owner->data(), lens->data(), mode,
                                   pred.data());
  bool rec = false;
  for (const ad::Var& o : outs) rec = rec || ad::needs_grad({&o});
  ad::Var result = ad::make_result(std::move(pred), rec, "model::assemble_chunks");
  if (!rec) return result;
  core::RecycledVector<ad::NodePtr> nodes;
  for (const ad::Var& o : outs) nodes.push_back(o.node());
  ad::record(result, [nodes, owner, lens, rows, T, mode, shape](const ad::Node& o) {
    core::RecycledVector<core::Tensor> d;
    core::RecycledVector<float*> d_ptrs;
    for (size_t c = 0; c < nodes.size(); ++c) d.emplace_back(shape);
    for (core::Tensor& t : d) d_ptrs.push_back(t.data());
    core::RecycledVector<float> carried(kernels::residual_chunks_backward_scratch(T));
    kernels::residual_chunks_backward(o.grad.data(), rows, T, owner->data(), lens->data(), mode, d_ptrs.data(),
                                      carried.data());
    for (size_t c = 0; c < nodes.size(); ++c) ad::give_grad(nodes[c], std::move(d[c]));
  });
  return result;
}

}  // namespace rc::model
