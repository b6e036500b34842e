// The fused GCN layer (see gc_layer.hpp): the separate kernels called in order, in place where
// the data allow it.
#include "kernels/gc_layer.hpp"

#include "kernels/activations.hpp"
#include "kernels/batch_norm.hpp"
#include "kernels/fast_math.hpp"
#include "kernels/graph_conv.hpp"

namespace rc::kernels {
namespace {
constexpr int64_t kGrain = int64_t(1) << 14;
}  // namespace

void gc_layer_forward(const Exec& ex, const GcLayerForward& f) {
  const GcLayerWeights& w = f.w;
  const int64_t n = f.batch * f.nodes * f.features_out, channels = f.nodes * f.features_out;
  float* z = f.pre_activation;
  float* out = f.out;
  // Eq. 1: z = att (h W) + bias (the normalised values are not kept: every backward recomputes
  // them from S)
  graph_conv_forward(ex, f.h, f.batch, f.nodes, f.features_in, f.features_out, w.weight, w.att, w.bias, f.product, z);
  // Folded BatchNorm without dropout (the inference core): the affine map and tanh in one sweep
  // over rows, out = tanh(z * scale + shift), the rounding of batch_norm_folded_forward then
  // tanh_forward (one pass over the layer's output fewer)
  if (w.bn_scale && !f.drop) {
    for_range(ex, f.batch, 1, [&](int64_t r0, int64_t r1) {
      for (int64_t r = r0; r < r1; ++r) {
        const float* zr = z + r * channels;
        float* outr = out + r * channels;
        for (int64_t c = 0; c < channels; ++c) outr[c] = tanh_f32(zr[c] * w.bn_scale[c] + w.bn_shift[c]);
      }
    });
    return;
  }
  // flatBN over the B rows of K*out columns (folded: one affine map), then tanh in place
  if (w.bn_scale)
    batch_norm_folded_forward(ex, z, f.batch, channels, w.bn_scale, w.bn_shift, out);
  else
    batch_norm_forward(ex, z, f.batch, channels, w.bn_weight, w.bn_bias, w.running_mean, w.running_var, f.train,
                       w.bn_eps, nullptr, out, f.invstd, f.bn_stats);
  if (!f.drop) {
    tanh_forward(ex, out, out, n);
    return;
  }
  // tanh and dropout in one sweep: out = tanh(u) * mask_i, the products of tanh_forward then
  // dropout_forward with the drawn mask
  const DropoutKey d = *f.drop;
  for_range(ex, n, kGrain, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) out[i] = tanh_f32(out[i]) * dropout_factor(d, i);
  });
}

size_t gc_layer_backward_scratch(int64_t batch, int64_t nodes, int64_t out) {
  return size_t(batch * nodes * out) + graph_conv_backward_scratch(batch, nodes, out);
}

void gc_layer_backward(const Exec& ex, const GcLayerBackward& b) {
  const int64_t n = b.batch * b.nodes * b.features_out;
  float* du = b.scratch;  // d tanh input, then (in place) d GraphConv output
  // dropout then tanh: du = (dresult * mask_i) (1 - y^2), in one sweep with the mask regenerated
  if (b.drop) {
    const DropoutKey d = *b.drop;
    for_range(ex, n, kGrain, [&](int64_t i0, int64_t i1) {
      for (int64_t i = i0; i < i1; ++i) {
        const float g = b.dresult[i] * dropout_factor(d, i);
        du[i] = g * (1.0f - b.y[i] * b.y[i]);
      }
    });
  } else {
    tanh_backward(ex, b.dresult, b.y, du, false, n);
  }
  // batch_norm_backward reads dy[i] before it writes dx[i]: dz may overwrite du
  const GcLayerGrads& g = b.grads;
  batch_norm_backward(ex, du, b.xhat, b.invstd, b.w.bn_weight, b.batch, b.nodes * b.features_out, b.training, du,
                      false, g.dbn_weight, g.dbn_bias);
  graph_conv_backward(ex, du, b.h, b.product, b.batch, b.nodes, b.features_in, b.features_out, b.w.weight, b.w.att,
                      g.dh, true, g.dweight, g.datt, g.dbias, b.scratch + n);
}

}  // namespace rc::kernels
