// EluMLP (see elu_mlp.hpp).
#include "nn/elu_mlp.hpp"

#include "nn/elementwise.hpp"

namespace rc::nn {

EluMLP::EluMLP(int in, int hidden, int out, float bn_eps, double bn_momentum)
    : l0(in, hidden), l3(hidden, out), bn(out, bn_eps, bn_momentum) {}

void EluMLP::init(core::Rng& rng) {
  l0.init_xavier(rng, 0.1f);
  l3.init_xavier(rng, 0.1f);
}

ad::Var EluMLP::forward(const ad::Var& u, bool training, float p_drop, core::Rng& rng, bool fused) {
  return after_first_layer(linear_then_elu(l0, u, fused), training, p_drop, rng, fused);
}

ad::Var EluMLP::after_first_layer(const ad::Var& z0, bool training, float p_drop, core::Rng& rng, bool fused) {
  ad::Var z = nn::dropout(z0, p_drop, training, rng);
  z = linear_then_elu(l3, z, fused);
  return bn.forward(z, training);  // rows = every leading index, channels = last axis
}

void EluMLP::visit(StateVisitor& v, const std::string& prefix) {
  l0.visit(v, prefix + "model.0.");
  l3.visit(v, prefix + "model.3.");
  bn.visit(v, prefix + "bn.");
}

}  // namespace rc::nn
