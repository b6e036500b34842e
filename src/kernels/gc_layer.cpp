// The fused GCN layer (see gc_layer.hpp): the separate kernels called in order, in place where
// the data allow it.
#include "kernels/gc_layer.hpp"

#include "kernels/activations.hpp"
#include "kernels/batch_norm.hpp"
#include "kernels/graph_conv.hpp"

namespace rc::kernels {

void gc_layer_forward(const Exec& ex, const float* h, int64_t batch, int64_t nodes, int64_t in, int64_t out,
                      const GcLayerWeights& w, bool training, const float* mask, float* S, float* xhat,
                      float* invstd, float* y, float* result) {
  const int64_t n = batch * nodes * out;
  // Eq. 1: z = att (h W) + bias, written into xhat's buffer and normalised there in place
  graph_conv_forward(ex, h, batch, nodes, in, out, w.weight, w.att, w.bias, S, xhat);
  // flatBN over the B rows of K*out columns (folded: one affine map), then tanh in place
  if (w.bn_scale)
    batch_norm_folded_forward(ex, xhat, batch, nodes * out, w.bn_scale, w.bn_shift, y);
  else
    batch_norm_forward(ex, xhat, batch, nodes * out, w.bn_weight, w.bn_bias, w.running_mean, w.running_var, training,
                       w.bn_eps, w.bn_momentum, xhat, y, invstd);
  tanh_forward(ex, y, y, n);
  if (mask) dropout_forward(ex, y, mask, result, n);
}

size_t gc_layer_backward_scratch(int64_t batch, int64_t nodes, int64_t out) {
  return size_t(batch * nodes * out) + graph_conv_backward_scratch(batch, nodes, out);
}

void gc_layer_backward(const Exec& ex, const float* dresult, const float* mask, const float* y, const float* xhat,
                       const float* invstd, const float* S, const float* h, int64_t batch, int64_t nodes,
                       int64_t in, int64_t out, const GcLayerWeights& w, bool training, const GcLayerGrads& g,
                       float* scratch) {
  const int64_t n = batch * nodes * out;
  float* du = scratch;  // d tanh input, then (in place) d GraphConv output
  // dropout then tanh: du = (dresult * mask) (1 - y^2)
  if (mask) {
    dropout_backward(ex, dresult, mask, du, false, n);
    tanh_backward(ex, du, y, du, false, n);
  } else {
    tanh_backward(ex, dresult, y, du, false, n);
  }
  // batch_norm_backward reads dy[i] before it writes dx[i]: dz may overwrite du
  batch_norm_backward(ex, du, xhat, invstd, w.bn_weight, batch, nodes * out, training, du, false, g.dbn_weight,
                      g.dbn_bias);
  graph_conv_backward(ex, du, h, S, batch, nodes, in, out, w.weight, w.att, g.dh, true, g.dweight, g.datt, g.dbias,
                      scratch + n);
}

}  // namespace rc::kernels
