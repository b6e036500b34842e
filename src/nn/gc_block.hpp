// The GCN trunk's building blocks (docs/model.md "Building blocks"; paper Eq. 1 and Sec. 3.2):
//   gc_layer:  dropout(tanh(flatBN(GraphConv(h))))  -- one fused op on the tape over the fused
//              kernel (kernels/gc_layer.hpp: GraphConv + BatchNorm over the K*F (node, feature)
//              columns + tanh + dropout), keeping 3 saved tensors (4 with dropout); tests check
//              it against LayerPath::Composite, the chain of the separate ops.
//   GCBlock:   z = gc_layer(gc1, bn1, h); z = gc_layer(gc2, bn2, z); return z + h  (GC_Block);
//              on the fused path one tape op, gc_block_fused, that keeps neither z between the
//              layers nor the second layer's output before the skip (docs/memory.md)
//   GCStack:   three GCBlocks .0 .1 .2 (gc_block_c, and the first part of end_gcn_1)
//   GCIn:      start_gcn = gc_layer(GraphConv T->F, bn1d)  (PreGCN)
#pragma once

#include <string>
#include <vector>

#include "autodiff/var.hpp"
#include "core/rng.hpp"
#include "nn/batch_norm.hpp"
#include "nn/graph_conv.hpp"
#include "nn/layer_path.hpp"
#include "nn/state.hpp"

namespace rc::nn {

// h [B,K,a] -> [B,K,b]. bn has K*b channels (flattened (node, feature) columns).
ad::Var gc_layer(const ad::Var& h, GraphConv& gc, BatchNorm1d& bn, bool training, float p_drop,
                 core::Rng& rng, LayerPath path = LayerPath::Fused);
// The same computation composed of the separate ops (graph_conv, batch_norm, tanh, dropout);
// the reference the fused op is tested against.
ad::Var gc_layer_composite(const ad::Var& h, GraphConv& gc, BatchNorm1d& bn, bool training,
                           float p_drop, core::Rng& rng);

struct GCBlock {
  GraphConv gc1, gc2;
  BatchNorm1d bn1, bn2;
  GCBlock() = default;
  GCBlock(int width, int nodes, float bn_eps, double bn_momentum);
  void init(core::Rng& rng);
  ad::Var forward(const ad::Var& h, bool training, float p_drop, core::Rng& rng, LayerPath path);
  void visit(StateVisitor& v, const std::string& prefix);  // gc1, bn1, gc2, bn2
};

// GCBlock::forward on LayerPath::Fused: the block as one op over the fused layer kernels, the same
// numbers (values, gradients, running statistics, draws) as the two gc_layer calls and nn::add.
ad::Var gc_block_fused(const ad::Var& h, GCBlock& blk, bool training, float p_drop, core::Rng& rng);

struct GCStack {
  std::vector<GCBlock> blocks;  // `count` of them (model::Config::stack_blocks)
  GCStack() = default;
  GCStack(int width, int nodes, float bn_eps, double bn_momentum, int count);
  void init(core::Rng& rng);
  ad::Var forward(const ad::Var& h, bool training, float p_drop, core::Rng& rng, LayerPath path);
  void visit(StateVisitor& v, const std::string& prefix);  // prefix + "0." ...
};

struct GCIn {
  GraphConv gcn;
  BatchNorm1d bn1d;
  GCIn() = default;
  GCIn(int in, int out, int nodes, float bn_eps, double bn_momentum);
  void init(core::Rng& rng) { gcn.init_uniform(rng); }
  ad::Var forward(const ad::Var& x, bool training, float p_drop, core::Rng& rng, LayerPath path) {
    return gc_layer(x, gcn, bn1d, training, p_drop, rng, path);
  }
  void visit(StateVisitor& v, const std::string& prefix);  // gcn., bn1d.
};


}  // namespace rc::nn
