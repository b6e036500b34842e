// The inference path of ResChunk: eval-mode pred_1 computed by the kernels over one workspace
// that is planned (sized) once per batch size, with no tape and no per-op allocation.
//
// pred_1 needs only the trunk (paper Sec. 3.2): start_gcn, for each chunk c its GC block and
// PONO gate (Eq. 1-2) and the shared decoder, then the residual-chunk assembly (Eq. 3). In eval
// mode the relation encoder, Gumbel sample, clustering and coarse branch cannot change pred_1
// (BatchNorm uses running statistics, dropout is off, and the coarse branch only feeds pred_2),
// so this path leaves them out. ResChunk::forward(training = false) is the full reference path;
// tests require both to give the same pred_1, bit for bit.
#pragma once

#include <cstdint>
#include <vector>

#include "core/tensor.hpp"
#include "kernels/residual_chunks.hpp"
#include "nn/gc_block.hpp"
#include "nn/graph_conv.hpp"

namespace rc::model {

// What pred_1 reads, owned by the model (pointers stay valid while the model lives).
struct TrunkLayers {
  const nn::GCIn* start = nullptr;                  // start_gcn
  std::vector<const nn::GCStack*> chunk_blocks;     // gc_block_1..n
  const nn::GCStack* decoder = nullptr;             // end_gcn_1.0..2
  const nn::GraphConv* decoder_out = nullptr;       // end_gcn_1.3.gcn
  bool use_pono = true;                             // false: NoPONO ablation (a + b)
  double pono_eps = 1e-5;                           // as torch's decimal
  kernels::ResidualMode mode = kernels::ResidualMode::FrameCumulative;
  std::vector<int> chunk_lengths;                   // sum = t_out
  int64_t nodes = 0, t_in = 0, t_out = 0, hidden = 0;
};

class PlannedPredict {
 public:
  explicit PlannedPredict(TrunkLayers layers);
  // x [B, K, t_in] -> pred_1 [B, K, t_out]. The workspace grows only when B does.
  core::Tensor run(const core::Tensor& x);
  // Floats of workspace a batch of B needs (besides each thread's GEMM scratch).
  int64_t workspace_floats(int64_t batch) const;

 private:
  TrunkLayers L_;
  std::vector<float> workspace_;
};

}  // namespace rc::model
