// The inference path of ResChunk: eval-mode pred_1 computed by the kernels over a planned
// workspace (one region per thread, sized for a pass of kPassSamples), with no tape and no per-op
// allocation.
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
#include "kernels/exec.hpp"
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

// Samples per pass of the network. In eval mode a sample's pred_1 depends on that sample alone
// and a GEMM's result does not depend on its row count (kernels/gemm.hpp), so passes give the
// numbers of one pass over the whole batch, bit for bit. A pass of 8 keeps its activations in L2,
// and with at least as many passes as threads, each thread runs whole passes (no synchronisation
// inside one); fewer passes run one after another with every kernel on the pool.
inline constexpr int64_t kPassSamples = 8;

class PlannedPredict {
 public:
  explicit PlannedPredict(TrunkLayers layers);
  // x [B, K, t_in] -> pred_1 [B, K, t_out], in passes of kPassSamples. The workspace grows only when B does.
  core::Tensor run(const core::Tensor& x);
  // Floats of workspace one pass of `batch` samples needs (besides each thread's GEMM scratch).
  int64_t workspace_floats(int64_t batch) const;

 private:
  void run_pass(const kernels::Exec& ex, const float* x, int64_t batch, float* base, float* pred) const;

  TrunkLayers L_;
  std::vector<float> workspace_;  // one region of workspace_floats(pass samples) per thread
  std::vector<int> owner_;        // chunk of each predicted frame (Eq. 3)
};

}  // namespace rc::model
