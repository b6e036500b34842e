// Memory estimate and limit of a model configuration (see resources.hpp). The counts follow
// model/reschunk.cpp: GraphConv(a, b) over K nodes holds W (a, b), the K x K adjacency and a
// bias; each gc_layer's flat BatchNorm holds 4 K b floats; a GC stack is stack_blocks blocks of
// infer::kBlockLayers layers.
#include "model/resources.hpp"

#include <atomic>
#include <cstdio>

#include "core/error.hpp"
#include "infer/blob_format.hpp"
#include "model/config.hpp"

namespace rc::model {

namespace {

std::atomic<uint64_t> g_limit{kDefaultMemoryLimit};

}  // namespace

void set_memory_limit(uint64_t bytes) { g_limit.store(bytes); }
uint64_t memory_limit() { return g_limit.load(); }

std::string format_bytes(double bytes) {
  const char* unit[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 6) {
    bytes /= 1024.0;
    ++u;
  }
  char b[48];
  std::snprintf(b, sizeof b, u == 0 ? "%.0f %s" : "%.1f %s", bytes, unit[u]);
  return b;
}

MemoryEstimate estimate_memory(const Config& c, int64_t batch, bool training) {
  // Doubles: the products of limits overflow int64 long before they matter.
  const double nj = c.num_joints, K = 3.0 * nj, E = nj * (nj - 1.0);
  const double Ti = c.t_in, To = c.t_out, F = c.hidden, H = c.encoder_hidden, M = c.encoder_mlp_hidden;
  const double L = c.encoder_mlp_num_layers, types = c.num_edge_types;
  const bool coarse = !c.single_scale;
  const bool encoder = coarse && c.fixed_labels.empty();
  const double chunks = static_cast<double>(c.one_chunk_global_residual ? 1 : c.n_chunks);
  const double stacks = chunks + (coarse ? 1 : 0);
  const double stack_layers = double(c.stack_blocks) * infer::kBlockLayers;  // GC layers of one stack

  auto gconv = [&](double a, double b) { return a * b + K * K + b; };
  const double bn_f = 4.0 * K * F;
  const double stack = double(c.stack_blocks) * (infer::kBlockLayers * gconv(F, F) + infer::kBlockLayers * bn_f);
  double params = gconv(Ti, F) + bn_f + stacks * stack + stack + gconv(F, To) + (coarse ? gconv(F, To) : 0.0);
  if (encoder) {
    params += nj * E;                                        // edge2node_mat
    params += 3.0 * Ti * H + H * H + 2.0 * H * H + H * H + H * H + H * H + 3.0 * H * H + H * H;  // mlp1..4
    params += H * M + (L - 2.0) * M * M + M * types + 32.0 * H + 4.0 * M * L;                   // fc_out, biases, BN
  }

  MemoryEstimate e;
  e.parameters = params;
  e.model_bytes = 4.0 * params * (training ? 4.0 : 1.0);  // + gradient, exp_avg, exp_avg_sq

  // Per sample: a trained gc_layer keeps ~4 [K, F] tensors (input, pre-activation, mask,
  // output) and backward adds about one more (its gradient); the trunk runs 1 + one stack per
  // chunk block + one per decoder pass (one per chunk) + the coarse stack, plus the PONO gates.
  // Checked: paper configuration, batch 128, training: estimate 4.5 GiB, peak resident
  // size of `reschunk bench train --batch 128` 5.0 GiB. The encoder keeps ~17 [E, H] and 2 (L - 1) [E, M]
  // tensors on the edges. Inference keeps only a few live tensors at a time.
  const double layers = 1.0 + 2.0 * stack_layers * chunks + (coarse ? stack_layers : 0.0);
  double per_sample = 0;
  if (training) {
    per_sample = 5.0 * K * F * layers + 4.0 * K * F * stacks + 8.0 * K * To * chunks;
    if (encoder) per_sample += E * (17.0 * H + 2.0 * (L - 1.0) * M + 6.0 * types) + 12.0 * nj * H;
  } else {
    per_sample = 6.0 * K * F + 4.0 * K * To * chunks;
    if (encoder) per_sample += E * (5.0 * H + 2.0 * M + 2.0 * types);
  }
  e.batch_bytes = 4.0 * per_sample * static_cast<double>(batch < 1 ? 1 : batch);
  return e;
}

void check_memory(const Config& c, int64_t batch, bool training) {
  const uint64_t limit = memory_limit();
  if (limit == 0) return;
  const MemoryEstimate e = estimate_memory(c, batch, training);
  if (e.total() <= static_cast<double>(limit)) return;
  rc::fail("model config: num_joints " + std::to_string(c.num_joints) + ", t_in " + std::to_string(c.t_in) + ", t_out " +
           std::to_string(c.t_out) + ", hidden " + std::to_string(c.hidden) + ", encoder_hidden " +
           std::to_string(c.encoder_hidden) + ", encoder_mlp_hidden " + std::to_string(c.encoder_mlp_hidden) +
           ", encoder_mlp_num_layers " + std::to_string(c.encoder_mlp_num_layers) + ", n_chunks " + std::to_string(c.n_chunks) +
           " with batch " + std::to_string(batch) + (training ? " (training)" : " (inference)") + " need an estimated " +
           format_bytes(e.total()) + " (model " + format_bytes(e.model_bytes) + ", batch " + format_bytes(e.batch_bytes) +
           "), more than the memory limit of " + format_bytes(static_cast<double>(limit)) +
           " (--memory-limit GIB raises it)");
}

}  // namespace rc::model
