// ResChunk configuration: sizes, constants and the paper-vs-code / ablation switches.
//
// Defaults are the authors' code on H3.6M (21 joints, T = 25 -> 25, widths 256, 6 chunks,
// 2 groups), i.e. the computation docs/model.md describes. The enums select where the paper
// text and the code differ (docs/paper_vs_code.md); the bools below them are the ablations of
// paper Table 3. This header holds no model code.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "infer/blob_format.hpp"
#include "kernels/residual_chunks.hpp"

namespace rc::model {

// Eq. 3: how chunk outputs become frames (kernels/residual_chunks.hpp): FrameCumulative is the
// authors' code (default: frame t = frame t-1 + decoder output at t), ChunkLevel Eq. 3 as
// written (ch_i = end_i + ch_{i-1}, ch_0 = the last L_1 input frames).
using ResidualMode = kernels::ResidualMode;
// Sec. 3.3: how many joint groups the clustering produces.
enum class GroupingMode {
  NClusters,         // default: exactly n_groups (2) groups
  DistanceThreshold  // a variable number: cut the average-linkage tree at distance_threshold
};
// Sec. 3.4: the Gumbel noise used to pick the grouping at inference (eval mode).
enum class InferenceNoise {
  Gumbel,    // authors' code (default): fresh Gumbel(0,1) noise, hard sample of the posterior
  NoiseFree  // paper "use the prior": no noise, the grouping follows the logits' argmax
};

struct Config {
  int num_joints = 21, t_in = 25, t_out = 25;
  int hidden = 256, encoder_hidden = 256, encoder_mlp_hidden = 256, encoder_mlp_num_layers = 3;
  int num_edge_types = 2, n_chunks = 6, n_groups = 2;
  int stack_blocks = 3;  // GC blocks per stack: each gc_block_c, the coarse one and end_gcn_1 (authors' code)
  double distance_threshold = 0.0;  // used when grouping == DistanceThreshold
  float gumbel_tau = 0.5f, no_edge_prior = 0.9f, encoder_dropout = 0.3f, gcn_dropout = 0.3f;
  float nll_variance = 5e-5f, kl_eps = 1e-16f, gumbel_eps = 1e-10f, pono_eps = 1e-5f;
  float bn_eps = 1e-5f, bn_momentum = 0.1f;
  ResidualMode residual_mode = ResidualMode::FrameCumulative;
  GroupingMode grouping = GroupingMode::NClusters;
  InferenceNoise inference_noise = InferenceNoise::Gumbel;
  bool eval_skip_unused = false;  // eval: skip encoder/Gumbel/clustering/coarse branch
  // Ablations (paper Table 3):
  bool single_scale = false;              // "1L": no encoder, no coarse branch, no KL
  std::vector<int> fixed_labels;          // "Fixed": non-empty = predefined group label per joint
  bool one_chunk_global_residual = false; // "1ch": one global residual input -> output
  bool use_pono = true;                   // "NoPONO": false = sum instead of concat + PONO gate

  int nodes() const;                      // K = 3 * num_joints
  int edges() const;                      // E = nj (nj - 1) directed joint pairs
  std::vector<int> chunk_lengths() const; // [T - (n-1) floor(T/n), floor(T/n), ...]
  int coarse_tap() const;                 // max(1, n_chunks - 1), 1-based
  ResidualMode effective_residual_mode() const;  // Eq. 3 as computed: ChunkLevel for "1ch", else residual_mode
  infer::TrunkDims trunk_dims() const;    // the pred_1 trunk's sizes, as the layer table takes them
  // rc::fail with a clear message on nonsense, on a dimension above its limit (resources.hpp)
  // or when the estimated memory of the model and `batch` samples exceeds the memory limit.
  void validate(int64_t batch = 1, bool training = false) const;
  std::string summary() const;            // one line, for logs
};

}  // namespace rc::model
