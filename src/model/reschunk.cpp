// ResChunk forward pass, state dict and initialisation (see reschunk.hpp; docs/model.md "Operation order").
// The forward reads top to bottom in the authors' operation order (docs/model.md), which also fixes the order in
// which the BatchNorm running statistics are updated (encoder mlp1-4, start_gcn, then per chunk
// gc_block_c and the shared decoder end_gcn_1, then the coarse block).
#include "model/reschunk.hpp"

#include <cmath>
#include <memory>
#include <string>

#include "core/error.hpp"
#include "core/quote.hpp"
#include "infer/blob_format.hpp"
#include "model/edge_sampling.hpp"
#include "model/grouping.hpp"
#include "model/losses.hpp"
#include "model/pool_predict.hpp"
#include "model/relation_encoder.hpp"
#include "model/residual_chunks.hpp"
#include "nn/elementwise.hpp"
#include "nn/gc_block.hpp"
#include "nn/graph_conv.hpp"
#include "nn/pono.hpp"

namespace rc::model {

static_assert(infer::kBlockLayers == 2, "nn::GCBlock holds the layer table's GC layers: gc1/bn1, gc2/bn2");

struct ResChunk::Impl {
  Config cfg;
  std::unique_ptr<RelationEncoder> encoder;  // absent for 1L and Fixed
  nn::GCIn start_gcn;                        // GCIn: GraphConv T -> F, flatBN, tanh
  std::vector<nn::GCStack> gc_blocks;        // gc_block_1..n (chunks), gc_block_{n+1} (coarse)
  nn::GCStack end_stack;                     // end_gcn_1.0..  (shared decoder, Sec. 3.2 "E_i")
  nn::GraphConv end_out;                     // end_gcn_1.{stack_blocks}.gcn F -> T
  std::unique_ptr<nn::GraphConv> end2;       // end_gcn_2.gcn F -> T (coarse decoder)
  nn::LayerPath path = nn::LayerPath::Fused;  // how the GC layers run (same numbers either way)
  std::vector<float> predict_workspace;      // predict()'s arena, grown to the largest batch
  std::vector<int> lengths;                  // cfg.chunk_lengths(), computed once

  int chunks() const { return int(lengths.size()); }
  bool has_coarse() const { return !cfg.single_scale; }

  explicit Impl(const Config& c) : cfg(c) {
    cfg.validate();
    lengths = cfg.chunk_lengths();
    const int K = cfg.nodes(), F = cfg.hidden, T = cfg.t_out;
    const double mom = nn::decimal_of(cfg.bn_momentum);
    if (has_coarse() && cfg.fixed_labels.empty()) encoder = std::make_unique<RelationEncoder>(cfg);
    start_gcn = nn::GCIn(cfg.t_in, F, K, cfg.bn_eps, mom);
    const int stacks = chunks() + (has_coarse() ? 1 : 0);
    const int blocks = cfg.stack_blocks;
    for (int s = 0; s < stacks; ++s) gc_blocks.emplace_back(F, K, cfg.bn_eps, mom, blocks);
    end_stack = nn::GCStack(F, K, cfg.bn_eps, mom, blocks);
    end_out = nn::GraphConv(F, T, K);
    if (has_coarse()) end2 = std::make_unique<nn::GraphConv>(F, T, K);
  }

  void init(core::Rng& rng) {
    if (encoder) encoder->init(rng);
    start_gcn.init(rng);
    for (nn::GCStack& s : gc_blocks) s.init(rng);
    end_stack.init(rng);
    end_out.init_uniform(rng);
    if (end2) end2->init_uniform(rng);
  }

  // State-dict order: a module's own tensors before its children, children in registration order.
  // The trunk's modules under the layer table's names (infer/blob_format.hpp).
  void visit(nn::StateVisitor& v) {
    if (encoder) encoder->visit(v, "joint_grouping.");
    start_gcn.visit(v, std::string(infer::kStemModule) + ".");
    for (size_t s = 0; s < gc_blocks.size(); ++s) gc_blocks[s].visit(v, infer::kChunkModule + std::to_string(s + 1) + ".");
    end_stack.visit(v, std::string(infer::kDecoderModule) + ".");
    std::string out = infer::kDecoderModule;  // appends only (GCC 12 -Wrestrict false positive on "x" + string)
    out += '.';
    out += std::to_string(cfg.stack_blocks);
    out += ".gcn.";
    end_out.visit(v, out);
    if (end2) end2->visit(v, "end_gcn_2.gcn.");
  }

  // The trunk's tensors in the layer table's order (infer/blob_format.hpp), for predict().
  TrunkWeights trunk_weights() const {
    TrunkWeights t;
    t.dims = cfg.trunk_dims();
    const infer::TrunkLayout& layout = t.dims.layout;
    t.pono = cfg.use_pono;
    t.chunk_level = cfg.effective_residual_mode() == ResidualMode::ChunkLevel;
    t.bn_eps = nn::decimal_of(cfg.bn_eps), t.pono_eps = nn::decimal_of(cfg.pono_eps);
    t.chunk_lengths.assign(lengths.begin(), lengths.end());
    t.tensors.assign(infer::tensor_count(layout), nullptr);
    for (uint32_t l = 0; l < infer::layer_count(layout); ++l) {
      const infer::LayerPlace p = infer::layer_place(layout, l);
      const nn::GraphConv* gc = &end_out;
      const nn::BatchNorm1d* bn = nullptr;
      if (p.place == infer::Place::kStem) {
        gc = &start_gcn.gcn, bn = &start_gcn.bn1d;
      } else if (p.place != infer::Place::kOut) {
        const nn::GCBlock& blk = (p.place == infer::Place::kChunk ? gc_blocks[p.chunk] : end_stack).blocks[p.block];
        gc = p.layer == 0 ? &blk.gc1 : &blk.gc2;
        bn = p.layer == 0 ? &blk.bn1 : &blk.bn2;
      }
      t.tensors[infer::tensor_index(l, infer::kWeight)] = gc->weight.value().data();
      t.tensors[infer::tensor_index(l, infer::kAtt)] = gc->att.value().data();
      t.tensors[infer::tensor_index(l, infer::kBias)] = gc->bias.value().data();
      if (!bn) continue;
      t.tensors[infer::tensor_index(l, infer::kBnWeight)] = bn->weight.value().data();
      t.tensors[infer::tensor_index(l, infer::kBnBias)] = bn->bias.value().data();
      t.tensors[infer::tensor_index(l, infer::kBnMean)] = bn->buffers.running_mean.data();
      t.tensors[infer::tensor_index(l, infer::kBnVar)] = bn->buffers.running_var.data();
    }
    return t;
  }

  // Eq. 2 gate between a chunk block's output a and its input b (NoPONO ablation: a + b).
  ad::Var gate(const ad::Var& a, const ad::Var& b) const {
    return cfg.use_pono ? nn::pono_gate(a, b, cfg.pono_eps) : nn::add(a, b);
  }

  // The shared decoder end_gcn_1 = stack_blocks GC blocks + GraphConv F -> T.
  ad::Var decode(const ad::Var& h, bool training, core::Rng& rng) {
    return end_out.forward(end_stack.forward(h, training, cfg.gcn_dropout, rng, path));
  }
};

namespace {

void check_motion(const core::Tensor& t, const Config& cfg, const char* what) {
  if (t.ndim() != 3 || t.dim(1) != cfg.nodes() || t.dim(2) != cfg.t_in)
    rc::fail(std::string("ResChunk::forward: ") + what + " must be [B, " + std::to_string(cfg.nodes()) + ", " +
             std::to_string(cfg.t_in) + "], got " + core::shape_str(t.shape()));
  for (int64_t i = 0; i < t.numel(); ++i)
    if (!std::isfinite(t[i])) rc::fail(std::string("ResChunk::forward: ") + what + " holds a non-finite value");
}

// Lists the trainable parameters.
struct ParamLister : nn::StateVisitor {
  std::vector<std::pair<std::string, ad::Var>> out;
  void param(const std::string& n, ad::Var& p) override { out.emplace_back(n, p); }
  void buffer(const std::string&, core::Tensor&) override {}
  void count(const std::string&, int64_t&) override {}
};

struct NameLister : nn::StateVisitor {
  std::vector<std::string> out;
  void param(const std::string& n, ad::Var&) override { out.push_back(n); }
  void buffer(const std::string& n, core::Tensor&) override { out.push_back(n); }
  void count(const std::string& n, int64_t&) override { out.push_back(n); }
};

struct Saver : nn::StateVisitor {
  core::Bundle& b;
  std::string prefix;
  Saver(core::Bundle& bb, std::string p) : b(bb), prefix(std::move(p)) {}
  void param(const std::string& n, ad::Var& p) override { b.set(prefix + n, p.value()); }
  void buffer(const std::string& n, core::Tensor& t) override { b.set(prefix + n, t); }
  void count(const std::string& n, int64_t& c) override { b.set(prefix + n, core::IntTensor(core::Shape{}, c)); }
};

struct Loader : nn::StateVisitor {
  const core::Bundle& b;
  std::string prefix;
  Loader(const core::Bundle& bb, std::string p) : b(bb), prefix(std::move(p)) {}
  const core::Tensor& get(const std::string& n, const core::Shape& want) { return core::state_f32(b, prefix + n, want, "the model"); }
  void param(const std::string& n, ad::Var& p) override { p.mutable_value() = get(n, p.shape()); }
  void buffer(const std::string& n, core::Tensor& t) override {
    const core::Tensor& src = get(n, t.shape());
    if (n.size() >= 13 && n.compare(n.size() - 13, 13, "edge2node_mat") == 0) {
      if (src.values() != t.values())
        rc::fail(b.source + ": " + core::quote_untrusted(prefix + n, 80) + " must be the constant incoming-edge matrix of the joint graph");
      return;
    }
    t = src;
  }
  void count(const std::string& n, int64_t& c) override {
    const std::string full = prefix + n;
    core::require_state_entry(b, full, "the model");
    c = b.i64_scalar(full);
    if (c < 0) rc::fail(b.source + ": " + core::quote_untrusted(full, 80) + " must be >= 0");
  }
};

}  // namespace

ResChunk::ResChunk(const Config& cfg, uint64_t seed) : impl_(std::make_unique<Impl>(cfg)) {
  core::Rng rng(seed);
  impl_->init(rng);
}
ResChunk::~ResChunk() = default;
ResChunk::ResChunk(ResChunk&&) noexcept = default;
ResChunk& ResChunk::operator=(ResChunk&&) noexcept = default;

const Config& ResChunk::config() const { return impl_->cfg; }
void ResChunk::set_layer_path(nn::LayerPath path) { impl_->path = path; }
nn::LayerPath ResChunk::layer_path() const { return impl_->path; }

std::vector<std::pair<std::string, ad::Var>> ResChunk::named_parameters() const {
  ParamLister l;
  impl_->visit(l);
  return l.out;
}

int64_t ResChunk::num_parameters() const {
  int64_t n = 0;
  for (const auto& [name, p] : named_parameters()) n += p.numel();
  return n;
}

std::vector<std::string> ResChunk::state_names() const {
  NameLister l;
  impl_->visit(l);
  return l.out;
}

void ResChunk::save_state(core::Bundle& out, const std::string& prefix) const {
  Saver s(out, prefix);
  impl_->visit(s);
}

void ResChunk::load_state(const core::Bundle& in, const std::string& prefix) {
  Loader l(in, prefix);
  impl_->visit(l);
}

ResChunk::Output ResChunk::forward(const core::Tensor& x, const core::Tensor* y, bool training, core::Rng& rng,
                                   const core::Tensor* gumbel_noise, const core::IntTensor* labels) {
  Impl& m = *impl_;
  const Config& cfg = m.cfg;
  check_motion(x, cfg, "x");
  const int64_t B = x.dim(0);
  if (y) {
    check_motion(*y, cfg, "y");
    if (y->dim(0) != B) rc::fail("ResChunk::forward: x and y have different batch sizes");
  }
  if (training && !y) rc::fail("ResChunk::forward: train mode needs targets y");
  if (training && B < 2) rc::fail("ResChunk::forward: train mode needs a batch of >= 2 (BatchNorm statistics)");
  const int nj = cfg.num_joints;
  Output out;
  const bool coarse = m.has_coarse() && (training || !cfg.eval_skip_unused);

  // ---- Eq. 4-6: relation encoder, Gumbel-softmax sample, relation matrix --------------------
  if (coarse && m.encoder) {
    RelationEncoder::Result r = m.encoder->forward(x, training, cfg.encoder_dropout, rng, m.path);
    out.node_in = r.node_in, out.h1 = r.h1, out.e1 = r.e1, out.h2 = r.h2, out.e2 = r.e2, out.logits = r.logits;
    const core::Shape noise_shape = r.logits.shape();
    core::Tensor noise;
    if (!training && cfg.inference_noise == InferenceNoise::NoiseFree) {
      noise = core::Tensor(noise_shape, 0.0f);  // "use the prior": no sampling noise at inference
    } else if (gumbel_noise) {
      core::check_same_shape(gumbel_noise->shape(), noise_shape, "ResChunk::forward (gumbel_noise vs [B, E, types])");
      for (int64_t i = 0; i < gumbel_noise->numel(); ++i)
        if (!std::isfinite((*gumbel_noise)[i])) rc::fail("ResChunk::forward: gumbel_noise holds a non-finite value");
      noise = *gumbel_noise;
    } else {
      noise = draw_gumbel(noise_shape, rng, double(cfg.gumbel_eps));
    }
    out.edges = gumbel_softmax(r.logits.value(), noise, cfg.gumbel_tau, /*hard=*/!training);
    out.kl = kl_categorical(r.logits, cfg.no_edge_prior, cfg.kl_eps);  // Eq. 7
    out.rel = relation_matrix(m.encoder->graph, out.edges);
  }

  // ---- grouping and coarse scale ------------------------------------------------------------
  if (coarse) {
    if (labels) {
      if (labels->ndim() != 2 || labels->shape()[0] != B || labels->shape()[1] != nj)
        rc::fail("ResChunk::forward: labels must be [B, num_joints], got " + core::shape_str(labels->shape()));
      out.labels = *labels;
    } else if (!cfg.fixed_labels.empty()) {
      out.labels = core::IntTensor({B, nj});
      for (int64_t b = 0; b < B; ++b)
        for (int j = 0; j < nj; ++j) out.labels[b * nj + j] = cfg.fixed_labels[size_t(j)];
    } else {
      Grouping g = group_joints(out.rel, cfg.grouping, cfg.n_groups, cfg.distance_threshold);
      out.labels = std::move(g.labels);
      out.merge_ids = std::move(g.merge_ids);
      out.merge_dist = std::move(g.merge_dist);
    }
    out.x_scale = group_means(x, out.labels, nj);
    if (y) out.y_scale = group_means(*y, out.labels, nj);
  }

  // ---- trunk: GCIn, chunk blocks with PONO gates (Eq. 1-2), shared decoder, Eq. 3 -----------
  const ad::Var xv(x);
  ad::Var h = m.start_gcn.forward(xv, training, cfg.gcn_dropout, rng, m.path);
  out.pre = h;
  const std::vector<int>& lengths = m.lengths;
  for (int c = 0; c < m.chunks(); ++c) {
    h = m.gate(m.gc_blocks[size_t(c)].forward(h, training, cfg.gcn_dropout, rng, m.path), h);
    out.feat.push_back(h);
    out.chunk_out.push_back(m.decode(h, training, rng));
  }
  out.pred_1 = assemble_chunks(x, out.chunk_out, lengths, cfg.effective_residual_mode());

  // ---- coarse branch: tap chunk tau_c's features, gc_block_{n+1}, gate, end_gcn_2 + x_scale --
  if (coarse) {
    const ad::Var& tap = out.feat[size_t(cfg.coarse_tap() - 1)];
    out.coarse_feat = m.gate(m.gc_blocks.back().forward(tap, training, cfg.gcn_dropout, rng, m.path), tap);
    out.pred_2 = nn::add(m.end2->forward(out.coarse_feat), ad::Var(out.x_scale));
  }

  // ---- Eq. 8 (code): loss = kl + nll(y, pred_1) + nll(y_scale, pred_2) ---------------------
  if (y) {
    out.nll_1 = gaussian_nll(*y, out.pred_1, cfg.nll_variance);
    ad::Var loss = out.kl.defined() ? nn::add(out.kl, out.nll_1) : out.nll_1;
    if (coarse) {
      out.nll_2 = gaussian_nll(out.y_scale, out.pred_2, cfg.nll_variance);
      loss = nn::add(loss, out.nll_2);
    }
    out.loss = loss;
  }
  return out;
}

core::Tensor ResChunk::predict(const core::Tensor& x) {
  for (int64_t i = 0; i < x.numel(); ++i)
    if (!std::isfinite(x[i])) rc::fail("ResChunk::predict: x holds a non-finite value");
  return predict_on_pool(impl_->trunk_weights(), x, impl_->predict_workspace);
}

core::Tensor ResChunk::predict_reference(const core::Tensor& x, core::Rng& rng) {
  ad::NoGradGuard no_grad;
  return forward(x, nullptr, /*training=*/false, rng).pred_1.value();
}

}  // namespace rc::model
