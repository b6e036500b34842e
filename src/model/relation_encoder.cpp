// Relation encoder (see relation_encoder.hpp).
#include "model/relation_encoder.hpp"

#include "core/error.hpp"
#include "model/edge_linear.hpp"

namespace rc::model {

core::Tensor joint_trajectories(const core::Tensor& x, int num_joints) {
  if (x.ndim() != 3 || x.dim(1) != 3 * num_joints)
    rc::fail("joint_trajectories: x must be [B, " + std::to_string(3 * num_joints) + ", T], got " +
             core::shape_str(x.shape()));
  const int64_t B = x.dim(0), T = x.dim(2);
  core::Tensor r({B, num_joints, 3 * T});
  for (int64_t b = 0; b < B; ++b)
    for (int64_t j = 0; j < num_joints; ++j)
      for (int64_t t = 0; t < T; ++t)
        for (int64_t c = 0; c < 3; ++c)
          r[(b * num_joints + j) * 3 * T + 3 * t + c] = x[(b * 3 * num_joints + 3 * j + c) * T + t];
  return r;
}

RelationEncoder::RelationEncoder(const Config& cfg)
    : graph(cfg.num_joints),
      edge2node_mat(graph.edge2node_mat()),
      mlp1(3 * cfg.t_in, cfg.encoder_hidden, cfg.encoder_hidden, cfg.bn_eps, nn::decimal_of(cfg.bn_momentum)),
      mlp2(2 * cfg.encoder_hidden, cfg.encoder_hidden, cfg.encoder_hidden, cfg.bn_eps, nn::decimal_of(cfg.bn_momentum)),
      mlp3(cfg.encoder_hidden, cfg.encoder_hidden, cfg.encoder_hidden, cfg.bn_eps, nn::decimal_of(cfg.bn_momentum)),
      mlp4(3 * cfg.encoder_hidden, cfg.encoder_hidden, cfg.encoder_hidden, cfg.bn_eps, nn::decimal_of(cfg.bn_momentum)) {
  fc_out.emplace_back(cfg.encoder_hidden, cfg.encoder_mlp_hidden);
  for (int i = 0; i < cfg.encoder_mlp_num_layers - 2; ++i)
    fc_out.emplace_back(cfg.encoder_mlp_hidden, cfg.encoder_mlp_hidden);
  fc_out.emplace_back(cfg.encoder_mlp_hidden, cfg.num_edge_types);
}

void RelationEncoder::init(core::Rng& rng) {
  for (nn::EluMLP* m : {&mlp1, &mlp2, &mlp3, &mlp4}) m->init(rng);
  for (nn::Linear& l : fc_out) l.init_xavier(rng, 0.1f);
}

RelationEncoder::Result RelationEncoder::forward(const core::Tensor& x, bool training, float p, core::Rng& rng,
                                                 nn::LayerPath path) {
  const bool fused = path == nn::LayerPath::Fused;
  // v -> e then mlp: fused, the message and mlp's first Linear + ELU are one op that never keeps
  // the concatenated edge input (model::node2edge_linear_elu); the same numbers either way.
  auto edge_mlp = [&](nn::EluMLP& mlp, const ad::Var& h, const ad::Var& extra) {
    if (!fused) return mlp.forward(node2edge(graph, h, extra), training, p, rng, false);
    return mlp.after_first_layer(node2edge_linear_elu(graph, h, extra, mlp.l0), training, p, rng);
  };
  Result r;
  r.node_in = ad::Var(joint_trajectories(x, graph.nj));
  r.h1 = mlp1.forward(r.node_in, training, p, rng, fused);               // Eq. 5: f^(0)(r_j)
  r.e1 = edge_mlp(mlp2, r.h1, ad::Var());                                // v -> e
  r.h2 = mlp3.forward(edge2node(graph, r.e1), training, p, rng, fused);  // e -> v (mean)
  r.e2 = edge_mlp(mlp4, r.h2, r.e1);                                     // v -> e, NRI skip
  ad::Var z = r.e2;
  for (size_t i = 0; i < fc_out.size(); ++i) {
    const nn::Linear& l = fc_out[i];
    z = i + 1 < fc_out.size() ? nn::linear_then_elu(l, z, fused) : l.forward(z);  // hidden layers: + ELU
  }
  r.logits = z;
  return r;
}

void RelationEncoder::visit(nn::StateVisitor& v, const std::string& prefix) {
  v.buffer(prefix + "edge2node_mat", edge2node_mat);
  mlp1.visit(v, prefix + "mlp1.");
  mlp2.visit(v, prefix + "mlp2.");
  mlp3.visit(v, prefix + "mlp3.");
  mlp4.visit(v, prefix + "mlp4.");
  for (size_t i = 0; i < fc_out.size(); ++i) fc_out[i].visit(v, prefix + "fc_out." + std::to_string(2 * i) + ".");
}

}  // namespace rc::model
