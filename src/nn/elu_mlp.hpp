// EluMLP (the reference's FC_ELU; the encoder's f functions of Eq. 5):
//   z = ELU(Linear0(u)); z = dropout(z); z = ELU(Linear3(z)); BatchNorm1d over the last axis
//   with all leading axes flattened into rows (B*nj node rows or B*E edge rows).
// State names: model.0.{weight,bias}, model.3.{weight,bias}, bn.*.
#pragma once

#include <string>

#include "autodiff/var.hpp"
#include "core/rng.hpp"
#include "nn/batch_norm.hpp"
#include "nn/linear.hpp"
#include "nn/state.hpp"

namespace rc::nn {

struct EluMLP {
  Linear l0, l3;
  BatchNorm1d bn;
  EluMLP() = default;
  EluMLP(int in, int hidden, int out, float bn_eps, double bn_momentum);
  void init(core::Rng& rng);  // xavier_normal weights, bias 0.1
  // u [..., in] -> [..., out]. fused: Linear + ELU as one op (nn::linear_elu), else the
  // separate ops it is tested against; same numbers either way.
  ad::Var forward(const ad::Var& u, bool training, float p_drop, core::Rng& rng, bool fused = true);
  // The rest of forward once z0 = ELU(Linear0(u)) is made (for an op that fuses Linear0 with
  // what feeds it, model::node2edge_linear_elu): dropout, Linear3 + ELU, BatchNorm.
  ad::Var after_first_layer(const ad::Var& z0, bool training, float p_drop, core::Rng& rng, bool fused = true);
  void visit(StateVisitor& v, const std::string& prefix);
};

}  // namespace rc::nn
