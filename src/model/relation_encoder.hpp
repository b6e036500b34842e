// Relation encoder q_phi(z | x_0) (paper Eq. 4-5; docs/model.md step 2; the reference's JointGrouping):
// an NRI-style GNN on the complete directed joint graph.
//   r  = per-joint trajectory [B, nj, 3T] (index 3t + c)
//   h1 = mlp1(r);  e1 = mlp2(node2edge(h1));  h2 = mlp3(edge2node(e1));
//   e2 = mlp4(concat(h2[send], h2[recv], e1));  logits = fc_out(e2) [B, E, types]
// fc_out = Linear(H->M), ELU, (L-2) x (Linear(M->M), ELU), Linear(M->types); no BN, no dropout.
// It produces logits only; sampling and the KL term are in edge_sampling.hpp / losses.hpp.
#pragma once

#include <string>
#include <vector>

#include "autodiff/var.hpp"
#include "core/rng.hpp"
#include "core/tensor.hpp"
#include "model/config.hpp"
#include "model/joint_graph.hpp"
#include "nn/elu_mlp.hpp"
#include "nn/layer_path.hpp"
#include "nn/linear.hpp"
#include "nn/state.hpp"

namespace rc::model {

// r[b, j, 3t + c] = x[b, 3j + c, t]:  [B, 3 nj, T] -> [B, nj, 3T]
core::Tensor joint_trajectories(const core::Tensor& x, int num_joints);

struct RelationEncoder {
  JointGraph graph;
  core::Tensor edge2node_mat;   // [nj, E] constant (state dict entry only; see joint_graph.hpp)
  nn::EluMLP mlp1, mlp2, mlp3, mlp4;
  std::vector<nn::Linear> fc_out;

  struct Result {
    ad::Var node_in, h1, e1, h2, e2, logits;
  };

  explicit RelationEncoder(const Config& cfg);
  void init(core::Rng& rng);    // xavier_normal weights, bias 0.1 (every Linear)
  // path: fused ops (default) or their composite twins, the same numbers (nn::LayerPath).
  Result forward(const core::Tensor& x, bool training, float p_drop, core::Rng& rng,
                 nn::LayerPath path = nn::LayerPath::Fused);
  void visit(nn::StateVisitor& v, const std::string& prefix);  // "joint_grouping."
};

}  // namespace rc::model
