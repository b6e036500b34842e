// Residual chunk assembly forward/backward (see residual_chunks.hpp).
#include "model/residual_chunks.hpp"

#include <memory>
#include <numeric>
#include <string>

#include "core/error.hpp"

namespace rc::model {

ad::Var assemble_chunks(const core::Tensor& x, const std::vector<ad::Var>& outs,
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
  // frame -> (chunk, chunk length)
  auto owner = std::make_shared<std::vector<int>>(size_t(T));
  {
    int t = 0;
    for (size_t c = 0; c < lengths.size(); ++c)
      for (int i = 0; i < lengths[c]; ++i) (*owner)[size_t(t++)] = int(c);
  }
  for (int L : lengths)
    if (mode == ResidualMode::ChunkLevel && L > Tin) rc::fail("assemble_chunks: a chunk is longer than the input");
  core::Tensor pred({B, K, T});
  const int64_t rows = B * K;
  for (int64_t r = 0; r < rows; ++r) {
    const float* xr = x.data() + r * Tin;
    float* pr = pred.data() + r * T;
    float prev = xr[Tin - 1];
    for (int64_t t = 0; t < T; ++t) {
      const int c = (*owner)[size_t(t)];
      const float o = outs[size_t(c)].value()[r * T + t];
      if (mode == ResidualMode::FrameCumulative) {
        prev = prev + o;
        pr[t] = prev;
      } else {
        const int64_t src = t - lengths[size_t(c)];
        pr[t] = o + (src < 0 ? xr[Tin + src] : pr[src]);  // Eq. 3: ch_i = end_i + ch_{i-1}
      }
    }
  }
  bool rec = false;
  for (const ad::Var& o : outs) rec = rec || ad::needs_grad({&o});
  ad::Var result = ad::make_result(std::move(pred), rec, "model::assemble_chunks");
  if (!rec) return result;
  std::vector<std::shared_ptr<ad::Node>> nodes;
  for (const ad::Var& o : outs) nodes.push_back(o.node());
  auto on = result.node();
  auto lens = std::make_shared<std::vector<int>>(lengths);
  ad::tape().record([nodes, on, owner, lens, rows, T, mode, shape]() {
    if (!on->has_grad()) return;
    std::vector<core::Tensor> d;
    for (size_t c = 0; c < nodes.size(); ++c) d.emplace_back(shape);
    const float* dp = on->grad.data();
    std::vector<float> carried(static_cast<size_t>(T));
    for (int64_t r = 0; r < rows; ++r) {
      float acc = 0.0f;
      std::fill(carried.begin(), carried.end(), 0.0f);
      for (int64_t t = T - 1; t >= 0; --t) {
        const int c = (*owner)[size_t(t)];
        if (mode == ResidualMode::FrameCumulative) {
          acc += dp[r * T + t];  // frame t feeds every later frame
          d[size_t(c)][r * T + t] = acc;
        } else {
          const float g = dp[r * T + t] + carried[size_t(t)];
          d[size_t(c)][r * T + t] = g;
          const int64_t src = t - (*lens)[size_t(c)];
          if (src >= 0) carried[size_t(src)] += g;
        }
      }
    }
    for (size_t c = 0; c < nodes.size(); ++c)
      if (nodes[c]->requires_grad) nodes[c]->accumulate_grad(std::move(d[c]));
  });
  return result;
}

}  // namespace rc::model
