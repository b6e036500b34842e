// Config helpers: derived sizes, validation, summary, reading a crosscheck bundle's config.
#include "model/config.hpp"

#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "core/bundle.hpp"
#include "model/reschunk.hpp"
#include "model/resources.hpp"

namespace rc::model {

int Config::nodes() const { return 3 * num_joints; }
int Config::edges() const { return num_joints * (num_joints - 1); }

std::vector<int> Config::chunk_lengths() const {
  if (one_chunk_global_residual) return {t_out};  // "1ch": one chunk, one global residual
  const int chs = t_out / n_chunks;
  std::vector<int> lengths(size_t(n_chunks), chs);
  lengths[0] = t_out - (n_chunks - 1) * chs;  // the first chunk absorbs the remainder
  return lengths;
}

int Config::coarse_tap() const {
  const int n = one_chunk_global_residual ? 1 : n_chunks;
  return n > 1 ? n - 1 : 1;
}

ResidualMode Config::effective_residual_mode() const {
  return one_chunk_global_residual ? ResidualMode::ChunkLevel : residual_mode;
}

infer::TrunkDims Config::trunk_dims() const {
  const infer::TrunkLayout layout{uint32_t(chunk_lengths().size()), uint32_t(stack_blocks)};
  return infer::TrunkDims{uint32_t(nodes()), uint32_t(t_in), uint32_t(t_out), uint32_t(hidden), layout};
}

void Config::validate(int64_t batch, bool training) const {
  auto bad = [](const std::string& what) { rc::fail("model config: " + what); };
  auto at_most = [&](const char* key, int64_t v, int64_t max) {
    if (v > max) bad(std::string(key) + " = " + std::to_string(v) + " is above the limit of " + std::to_string(max));
  };
  at_most("num_joints", num_joints, kMaxJoints);
  at_most("t_in", t_in, kMaxFrames);
  at_most("t_out", t_out, kMaxFrames);
  at_most("hidden", hidden, kMaxWidth);
  at_most("encoder_hidden", encoder_hidden, kMaxWidth);
  at_most("encoder_mlp_hidden", encoder_mlp_hidden, kMaxWidth);
  at_most("encoder_mlp_num_layers", encoder_mlp_num_layers, kMaxMlpLayers);
  at_most("num_edge_types", num_edge_types, kMaxEdgeTypes);
  if (batch < 1 || batch > kMaxBatch) bad("batch must be in [1, " + std::to_string(kMaxBatch) + "], got " + std::to_string(batch));
  if (num_joints < 2) bad("num_joints must be >= 2, got " + std::to_string(num_joints));
  if (t_in < 1 || t_out < 1) bad("t_in and t_out must be >= 1");
  if (t_in != t_out)
    bad("t_in (" + std::to_string(t_in) + ") must equal t_out (" + std::to_string(t_out) +
        "): the coarse branch adds x_scale [B,K,t_in] to a [B,K,t_out] output");
  if (hidden < 1 || encoder_hidden < 1 || encoder_mlp_hidden < 1) bad("widths must be >= 1");
  if (encoder_mlp_num_layers < 2) bad("encoder_mlp_num_layers must be >= 2 (fc_out)");
  if (num_edge_types < 2) bad("num_edge_types must be >= 2");
  if (n_chunks < 1 || n_chunks > t_out)
    bad("n_chunks must be in [1, t_out = " + std::to_string(t_out) + "], got " + std::to_string(n_chunks));
  if (stack_blocks < 1 || stack_blocks > kMaxStackBlocks)
    bad("stack_blocks must be in [1, " + std::to_string(kMaxStackBlocks) + "], got " + std::to_string(stack_blocks));
  if (n_groups < 1 || n_groups > num_joints)
    bad("n_groups must be in [1, num_joints], got " + std::to_string(n_groups));
  if (!std::isfinite(distance_threshold) || distance_threshold < 0) bad("distance_threshold must be finite and >= 0");
  if (!(gumbel_tau > 0)) bad("gumbel_tau must be > 0");
  if (!(no_edge_prior > 0 && no_edge_prior < 1)) bad("no_edge_prior must be in (0, 1)");
  if (!(encoder_dropout >= 0 && encoder_dropout < 1) || !(gcn_dropout >= 0 && gcn_dropout < 1))
    bad("dropout probabilities must be in [0, 1)");
  if (!(nll_variance > 0)) bad("nll_variance must be > 0");
  if (!(kl_eps >= 0) || !(gumbel_eps >= 0) || !(pono_eps > 0) || !(bn_eps > 0)) bad("epsilons must be positive");
  if (!(bn_momentum >= 0 && bn_momentum <= 1)) bad("bn_momentum must be in [0, 1]");
  if (!fixed_labels.empty()) {
    if (int(fixed_labels.size()) != num_joints)
      bad("fixed_labels needs one label per joint (" + std::to_string(num_joints) + "), got " +
          std::to_string(fixed_labels.size()));
    for (int l : fixed_labels)
      if (l < 0 || l >= num_joints) bad("fixed_labels entries must be in [0, num_joints)");
  }
  if (single_scale && !fixed_labels.empty()) bad("single_scale (1L) has no coarse scale: fixed_labels make no sense");
  check_memory(*this, batch, training);
}

std::string Config::summary() const {
  std::ostringstream s;
  s << "joints " << num_joints << ", T " << t_in << "->" << t_out << ", width " << hidden << ", encoder "
    << encoder_hidden << "/" << encoder_mlp_hidden << ", chunks";
  for (int l : chunk_lengths()) s << " " << l;
  s << ", groups " << (grouping == GroupingMode::NClusters ? std::to_string(n_groups) : "threshold " + std::to_string(distance_threshold))
    << ", residual " << (residual_mode == ResidualMode::FrameCumulative ? "frame" : "chunk")
    << ", inference noise " << (inference_noise == InferenceNoise::Gumbel ? "gumbel" : "none");
  if (stack_blocks != Config{}.stack_blocks) s << ", " << stack_blocks << " GC blocks per stack";
  if (single_scale) s << ", 1L";
  if (!fixed_labels.empty()) s << ", fixed groups";
  if (one_chunk_global_residual) s << ", 1ch";
  if (!use_pono) s << ", no PONO";
  return s.str();
}

Config config_from_bundle(const core::Bundle& d) {
  Config c;
  // Range-checked before narrowing: a corrupted 2^32 + 5 must not become 5.
  auto i = [&](const char* n) {
    const int64_t v = d.i64_scalar(n);
    if (v < 0 || v > (int64_t{1} << 30)) rc::fail(d.source + ": " + n + " = " + std::to_string(v) + " is out of range");
    return int(v);
  };
  auto f = [&](const char* n) { return d.f32_scalar(n); };
  c.num_joints = i("config.num_joints");
  c.t_in = i("config.t_in");
  c.t_out = i("config.t_out");
  c.hidden = i("config.hidden");
  c.encoder_hidden = i("config.encoder_hidden");
  c.encoder_mlp_hidden = i("config.encoder_mlp_hidden");
  c.encoder_mlp_num_layers = i("config.encoder_mlp_num_layers");
  c.num_edge_types = i("config.num_edge_types");
  c.n_chunks = i("config.n_chunks");
  c.n_groups = i("config.n_groups");
  if (d.has_i64("config.stack_blocks")) c.stack_blocks = i("config.stack_blocks");  // absent: the authors' 3
  c.gumbel_tau = f("config.gumbel_tau");
  c.gumbel_eps = f("config.gumbel_eps");
  c.no_edge_prior = f("config.no_edge_prior");
  c.nll_variance = f("config.nll_variance");
  c.kl_eps = f("config.kl_eps");
  c.pono_eps = f("config.pono_eps");
  c.encoder_dropout = f("config.encoder_dropout");
  c.gcn_dropout = f("config.gcn_dropout");
  c.bn_eps = f("config.bn_eps");
  c.bn_momentum = f("config.bn_momentum");
  c.validate();
  const core::IntTensor& lens = d.i64("config.chunk_lengths");
  const std::vector<int> mine = c.chunk_lengths();
  bool same = lens.numel() == int64_t(mine.size());
  for (size_t k = 0; same && k < mine.size(); ++k) same = lens[int64_t(k)] == mine[k];
  if (!same) rc::fail(d.source + ": config.chunk_lengths disagree with the chunk rule for n_chunks = " + std::to_string(c.n_chunks));
  if (d.i64_scalar("config.coarse_tap") != c.coarse_tap())
    rc::fail(d.source + ": config.coarse_tap disagrees with max(1, n_chunks - 1)");
  return c;
}

}  // namespace rc::model
