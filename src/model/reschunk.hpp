// ResChunk (paper Sec. 3, Fig. 2): the multiscale residual-chunk GCN with learned joint grouping.
//
// One forward = relation encoder (Eq. 4-5) -> Gumbel-softmax (Eq. 6) -> relation matrix ->
// average-linkage grouping -> coarse scale; GCN trunk (Eq. 1) with PONO gates (Eq. 2) and
// residual chunks (Eq. 3) through one shared decoder; coarse branch; KL (Eq. 7) and loss (Eq. 8).
// The operation order, BatchNorm update order, parameter names and state-dict order follow the
// authors' code (docs/model.md, docs/parameters.md). Training loops, data and Adam live elsewhere.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "autodiff/var.hpp"
#include "core/rng.hpp"
#include "core/tensor.hpp"
#include "core/bundle.hpp"
#include "model/config.hpp"
#include "nn/gc_block.hpp"

namespace rc::model {

class ResChunk {
 public:
  // Initialises with the authors' distributions (xavier_normal + bias 0.1 in the encoder,
  // U(-1/sqrt(out), 1/sqrt(out)) for every GraphConv tensor, BN 1/0/0/1) from Rng(seed).
  ResChunk(const Config& cfg, uint64_t seed);
  ~ResChunk();
  ResChunk(ResChunk&&) noexcept;
  ResChunk& operator=(ResChunk&&) noexcept;
  ResChunk(const ResChunk&) = delete;
  ResChunk& operator=(const ResChunk&) = delete;

  const Config& config() const;
  // Fused GC-layer kernels (default) or the composite chain of separate ops: an implementation
  // choice of this model object, for tests and `crosscheck --composite`; same numbers.
  void set_layer_path(nn::LayerPath path);
  nn::LayerPath layer_path() const;

  // Every trainable parameter in state-dict order with its reference name (excludes
  // joint_grouping.edge2node_mat). The Vars share storage with the model: an optimiser that
  // changes mutable_value() changes the model.
  std::vector<std::pair<std::string, ad::Var>> named_parameters() const;
  int64_t num_parameters() const;
  // Every state-dict name in order (parameters, BN buffers, edge2node_mat).
  std::vector<std::string> state_names() const;
  // Full state dict (params, BN buffers incl. num_batches_tracked as i64, edge2node_mat) under
  // reference names, each prefixed with `prefix`.
  void save_state(core::Bundle& out, const std::string& prefix = "") const;
  // Every name required, shapes checked, clear errors; edge2node_mat must hold the constant.
  void load_state(const core::Bundle& in, const std::string& prefix = "");

  struct Output {
    ad::Var pred_1, pred_2;             // [B, K, T] fine / coarse prediction (pred_2 undefined if skipped)
    ad::Var kl, nll_1, nll_2, loss;     // scalars (shape {}); nll_*/loss undefined without y
    // Intermediates (undefined / empty where a mode skips them), bundle names in comments:
    ad::Var node_in, h1, e1, h2, e2;    // fwd.jg.*: [B,nj,3T], [B,nj,H], [B,E,H], [B,nj,H], [B,E,H]
    ad::Var logits;                     // fwd.logits [B, E, 2]
    core::Tensor edges, rel;            // fwd.edges [B, E, 2], fwd.rel [B, nj, nj]
    core::IntTensor labels;             // fwd.labels [B, nj]
    core::IntTensor merge_ids;          // [B, nj-1, 2]: the full average-linkage tree (scipy ids)
    core::Tensor merge_dist;            // [B, nj-1]
    core::Tensor x_scale, y_scale;      // fwd.x_scale / fwd.y_scale [B, K, T]
    ad::Var pre;                        // fwd.pre [B, K, F]
    ad::VarList feat;                   // fwd.feat_c, c = 1..n   [B, K, F]
    ad::VarList chunk_out;         // fwd.chunk_out_c        [B, K, T]
    ad::Var coarse_feat;                // fwd.coarse_feat        [B, K, F]
  };

  // x, y [B, K, T]; y may be null in eval mode (then no nll/loss). `training` selects batch
  // statistics + running-stat updates, dropout and the soft Gumbel sample (eval: hard
  // straight-through sample). gumbel_noise [B, E, 2] if injected, else drawn from rng
  // (row-major, rng.gumbel()); dropout masks from rng. labels [B, nj] (optional) replace the
  // clustering (as the oracle's `labels=`; the Fixed ablation uses Config::fixed_labels).
  Output forward(const core::Tensor& x, const core::Tensor* y, bool training, core::Rng& rng,
                 const core::Tensor* gumbel_noise = nullptr,
                 const core::IntTensor* labels = nullptr);

  // Eval-mode pred_1 through the core's trunk (model/pool_predict.hpp): only the trunk, kernels
  // over a workspace grown to the largest batch, on the thread pool, no tape.
  // x [B, K, T_in] -> [B, K, T_out].
  core::Tensor predict(const core::Tensor& x);
  // The same pred_1 from the full reference forward (eval mode, no tape; encoder, sample,
  // clustering and coarse branch run unless config().eval_skip_unused, drawing from rng).
  core::Tensor predict_reference(const core::Tensor& x, core::Rng& rng);

  // The model's modules and their order (reschunk.cpp).
 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Config of a crosscheck bundle (config.* entries; float constants from their f32 values).
Config config_from_bundle(const core::Bundle& bundle);

}  // namespace rc::model
