// Model + training keys of the config format (docs/training.md has the same table).
#include "run/run_config.hpp"

#include <limits>
#include <sstream>

#include "core/error.hpp"
#include "core/quote.hpp"
#include "core/number_text.hpp"
#include "model/resources.hpp"
#include "run/fixed_groups.hpp"

namespace rc::run {

namespace {

constexpr int64_t kBig = std::numeric_limits<int32_t>::max();

}  // namespace

RunConfig default_run_config(const std::string& dataset) {
  RunConfig c;
  c.train.dataset = dataset;
  if (dataset == "h36m") c.model.num_joints = 21;
  else if (dataset == "cmu") c.model.num_joints = 24;
  else if (dataset == "synthetic") c.model.num_joints = 11;
  else rc::fail("--dataset: expected h36m, cmu or synthetic, found " + core::quote_untrusted(dataset));
  return c;
}

void validate_train_options(const TrainOptions& t, const std::string& where) {
  if (t.dataset != "h36m" && t.dataset != "cmu" && t.dataset != "synthetic")
    rc::fail(where + "dataset must be h36m, cmu or synthetic, found " + core::quote_untrusted(t.dataset));
  if (t.protocol != "paper" && t.protocol != "authors") rc::fail(where + "protocol must be paper or authors, found " + core::quote_untrusted(t.protocol));
  if (t.batch < 2) rc::fail(where + "batch must be >= 2 (train-mode BatchNorm needs two samples), found " + std::to_string(t.batch));
  if (!(t.lr > 0)) rc::fail(where + "lr must be > 0");
  if (t.epochs < 1) rc::fail(where + "epochs must be >= 1");
  // The trainer plans epochs x steps_per_epoch steps (an int64); a sampler-derived count (0 here)
  // is bounded by the data, whose windows fit in 2^31 per epoch.
  if (t.steps_per_epoch > 0 && t.epochs > std::numeric_limits<int64_t>::max() / t.steps_per_epoch)
    rc::fail(where + "epochs x steps_per_epoch = " + std::to_string(t.epochs) + " x " + std::to_string(t.steps_per_epoch) +
             " steps, above the limit of " + std::to_string(std::numeric_limits<int64_t>::max()));
  if (t.batch > model::kMaxBatch) rc::fail(where + "batch must be <= " + std::to_string(model::kMaxBatch) + ", found " + std::to_string(t.batch));
  // Synthetic data are generated in memory before training starts: bound them like a file.
  if (t.synthetic_train < 1 || t.synthetic_val < 1 || t.synthetic_test < 1 || t.synthetic_frames < 50)
    rc::fail(where + "synthetic_train, synthetic_val, synthetic_test must be >= 1 and synthetic_frames >= 50");
  const double frames = (static_cast<double>(t.synthetic_train) + t.synthetic_val + t.synthetic_test) * static_cast<double>(t.synthetic_frames);
  if (t.dataset == "synthetic" && frames > static_cast<double>(kMaxSyntheticFrames))
    rc::fail(where + "(synthetic_train + synthetic_val + synthetic_test) x synthetic_frames = " + core::shortest_text(frames) +
             " frames, above the limit of " + std::to_string(kMaxSyntheticFrames));
}

void apply_config(io::KeyValueReader& r, RunConfig& cfg) {
  model::Config& m = cfg.model;
  TrainOptions& t = cfg.train;
  // Training options.
  r.get_choice("dataset", t.dataset, {"h36m", "cmu", "synthetic"});
  r.get_choice("protocol", t.protocol, {"paper", "authors"});
  r.get_int("epochs", t.epochs, 1, kBig);
  r.get_int("batch", t.batch, 2, model::kMaxBatch);
  r.get_double("lr", t.lr, 1e-12, 10);
  r.get_double("beta1", t.beta1, 0, 0.999999999);
  r.get_double("beta2", t.beta2, 0, 0.999999999);
  r.get_double("adam_eps", t.adam_eps, 0, 1);
  r.get_double("weight_decay", t.weight_decay, 0, 1);
  r.get_double("grad_clip_value", t.grad_clip_value, 0, 1e30);
  int64_t seed = static_cast<int64_t>(t.seed);
  if (r.get_int("seed", seed, 0, std::numeric_limits<int64_t>::max())) t.seed = static_cast<uint64_t>(seed);
  r.get_int("patience", t.patience, 0, 1 << 20);
  r.get_int("max_steps", t.max_steps, 0, std::numeric_limits<int64_t>::max());
  r.get_int("steps_per_epoch", t.steps_per_epoch, 0, std::numeric_limits<int64_t>::max());
  r.get_int("val_samples", t.val_samples, 0, std::numeric_limits<int64_t>::max());
  r.get_double("time_limit_s", t.time_limit_s, 0, 1e12);
  r.get_int("checkpoint_every", t.checkpoint_every, 0, std::numeric_limits<int64_t>::max());
  r.get_int("log_every", t.log_every, 1, std::numeric_limits<int64_t>::max());
  r.get_int("synthetic_train", t.synthetic_train, 1, 1 << 20);
  r.get_int("synthetic_val", t.synthetic_val, 1, 1 << 20);
  r.get_int("synthetic_test", t.synthetic_test, 1, 1 << 20);
  r.get_int("synthetic_frames", t.synthetic_frames, 50, kMaxSyntheticFrames);
  // Model (model/config.hpp; the limits are model/resources.hpp, checked again by validate()).
  r.get_int("num_joints", m.num_joints, 2, model::kMaxJoints);
  r.get_int("t_in", m.t_in, 1, model::kMaxFrames);
  r.get_int("t_out", m.t_out, 1, model::kMaxFrames);
  r.get_int("hidden", m.hidden, 1, model::kMaxWidth);
  r.get_int("encoder_hidden", m.encoder_hidden, 1, model::kMaxWidth);
  r.get_int("encoder_mlp_hidden", m.encoder_mlp_hidden, 1, model::kMaxWidth);
  r.get_int("encoder_mlp_num_layers", m.encoder_mlp_num_layers, 1, model::kMaxMlpLayers);
  r.get_int("num_edge_types", m.num_edge_types, 2, model::kMaxEdgeTypes);
  r.get_int("n_chunks", m.n_chunks, 1, model::kMaxFrames);
  r.get_int("n_groups", m.n_groups, 1, model::kMaxJoints);
  r.get_double("distance_threshold", m.distance_threshold, 0, 1e30);
  r.get_float("gumbel_tau", m.gumbel_tau, 1e-6, 1e6);
  r.get_float("no_edge_prior", m.no_edge_prior, 1e-6, 1 - 1e-6);
  r.get_float("encoder_dropout", m.encoder_dropout, 0, 0.99);
  r.get_float("gcn_dropout", m.gcn_dropout, 0, 0.99);
  r.get_float("nll_variance", m.nll_variance, 1e-30, 1e30);
  r.get_float("kl_eps", m.kl_eps, 0, 1);
  r.get_float("gumbel_eps", m.gumbel_eps, 0, 1);
  r.get_float("pono_eps", m.pono_eps, 0, 1);
  r.get_float("bn_eps", m.bn_eps, 0, 1);
  r.get_float("bn_momentum", m.bn_momentum, 0, 1);
  std::string s;
  if (r.get_choice("residual_mode", s, {"frame_cumulative", "chunk_level"}))
    m.residual_mode = s == "chunk_level" ? model::ResidualMode::ChunkLevel : model::ResidualMode::FrameCumulative;
  if (r.get_choice("grouping", s, {"n_clusters", "distance_threshold"}))
    m.grouping = s == "distance_threshold" ? model::GroupingMode::DistanceThreshold : model::GroupingMode::NClusters;
  if (r.get_choice("inference_noise", s, {"gumbel", "noise_free"}))
    m.inference_noise = s == "noise_free" ? model::InferenceNoise::NoiseFree : model::InferenceNoise::Gumbel;
  r.get_bool("eval_skip_unused", m.eval_skip_unused);
  r.get_bool("single_scale", m.single_scale);
  r.get_bool("one_chunk_global_residual", m.one_chunk_global_residual);
  r.get_bool("use_pono", m.use_pono);
  std::string where_labels = r.where("fixed_labels");
  std::string labels_text;
  bool symbolic = false;
  if (r.has("fixed_labels")) {
    io::KeyValueReader probe = r;  // look at the raw text without consuming twice
    probe.get_string("fixed_labels", labels_text);
    if (labels_text == "limbs_torso" || labels_text == "none") {
      r.get_string("fixed_labels", labels_text);
      symbolic = true;
    } else {
      r.get_int_list("fixed_labels", m.fixed_labels, 0, model::kMaxJoints);
    }
  }
  r.finish();
  if (symbolic) m.fixed_labels = labels_text == "none" ? std::vector<int>{} : limbs_torso_labels(m.num_joints, where_labels);
  if (!m.fixed_labels.empty() && static_cast<int>(m.fixed_labels.size()) != m.num_joints)
    rc::fail(where_labels + "fixed_labels has " + std::to_string(m.fixed_labels.size()) + " labels, num_joints is " +
             std::to_string(m.num_joints));
  validate_train_options(t, r.where(""));
  try {
    m.validate();
  } catch (const rc::Error& e) {
    rc::fail(r.where("") + "invalid model configuration: " + e.what());
  }
}

void apply_config_file(const std::string& path, RunConfig& cfg) {
  io::KeyValueReader r(io::read_key_value_file(path), core::shown_path(path));
  apply_config(r, cfg);
}

std::string format_run_config(const RunConfig& cfg) {
  const model::Config& m = cfg.model;
  const TrainOptions& t = cfg.train;
  std::ostringstream o;
  o << "# training\n"
    << "dataset = " << t.dataset << "\n"
    << "protocol = " << t.protocol << "\n"
    << "epochs = " << t.epochs << "\n"
    << "batch = " << t.batch << "\n"
    << "lr = " << core::shortest_text(t.lr) << "\n"
    << "beta1 = " << core::shortest_text(t.beta1) << "\n"
    << "beta2 = " << core::shortest_text(t.beta2) << "\n"
    << "adam_eps = " << core::shortest_text(t.adam_eps) << "\n"
    << "weight_decay = " << core::shortest_text(t.weight_decay) << "\n"
    << "grad_clip_value = " << core::shortest_text(t.grad_clip_value) << "\n"
    << "seed = " << t.seed << "\n"
    << "patience = " << t.patience << "\n"
    << "max_steps = " << t.max_steps << "\n"
    << "steps_per_epoch = " << t.steps_per_epoch << "\n"
    << "val_samples = " << t.val_samples << "\n"
    << "time_limit_s = " << core::shortest_text(t.time_limit_s) << "\n"
    << "checkpoint_every = " << t.checkpoint_every << "\n"
    << "log_every = " << t.log_every << "\n"
    << "synthetic_train = " << t.synthetic_train << "\n"
    << "synthetic_val = " << t.synthetic_val << "\n"
    << "synthetic_test = " << t.synthetic_test << "\n"
    << "synthetic_frames = " << t.synthetic_frames << "\n"
    << "# model\n"
    << "num_joints = " << m.num_joints << "\n"
    << "t_in = " << m.t_in << "\n"
    << "t_out = " << m.t_out << "\n"
    << "hidden = " << m.hidden << "\n"
    << "encoder_hidden = " << m.encoder_hidden << "\n"
    << "encoder_mlp_hidden = " << m.encoder_mlp_hidden << "\n"
    << "encoder_mlp_num_layers = " << m.encoder_mlp_num_layers << "\n"
    << "num_edge_types = " << m.num_edge_types << "\n"
    << "n_chunks = " << m.n_chunks << "\n"
    << "n_groups = " << m.n_groups << "\n"
    << "distance_threshold = " << core::shortest_text(m.distance_threshold) << "\n"
    << "gumbel_tau = " << core::shortest_text(m.gumbel_tau) << "\n"
    << "no_edge_prior = " << core::shortest_text(m.no_edge_prior) << "\n"
    << "encoder_dropout = " << core::shortest_text(m.encoder_dropout) << "\n"
    << "gcn_dropout = " << core::shortest_text(m.gcn_dropout) << "\n"
    << "nll_variance = " << core::shortest_text(m.nll_variance) << "\n"
    << "kl_eps = " << core::shortest_text(m.kl_eps) << "\n"
    << "gumbel_eps = " << core::shortest_text(m.gumbel_eps) << "\n"
    << "pono_eps = " << core::shortest_text(m.pono_eps) << "\n"
    << "bn_eps = " << core::shortest_text(m.bn_eps) << "\n"
    << "bn_momentum = " << core::shortest_text(m.bn_momentum) << "\n"
    << "residual_mode = " << (m.residual_mode == model::ResidualMode::ChunkLevel ? "chunk_level" : "frame_cumulative") << "\n"
    << "grouping = " << (m.grouping == model::GroupingMode::DistanceThreshold ? "distance_threshold" : "n_clusters") << "\n"
    << "inference_noise = " << (m.inference_noise == model::InferenceNoise::NoiseFree ? "noise_free" : "gumbel") << "\n"
    << "eval_skip_unused = " << (m.eval_skip_unused ? "true" : "false") << "\n"
    << "single_scale = " << (m.single_scale ? "true" : "false") << "\n"
    << "one_chunk_global_residual = " << (m.one_chunk_global_residual ? "true" : "false") << "\n"
    << "use_pono = " << (m.use_pono ? "true" : "false") << "\n"
    << "fixed_labels = ";
  if (m.fixed_labels.empty()) {
    o << "none";
  } else {
    for (size_t i = 0; i < m.fixed_labels.size(); ++i) o << (i ? "," : "") << m.fixed_labels[i];
  }
  o << "\n";
  return o.str();
}

RunConfig parse_run_config(const std::string& text, const std::string& source) {
  io::KeyValueReader r(io::parse_key_values(text, source), source);
  RunConfig cfg;
  apply_config(r, cfg);
  return cfg;
}

}  // namespace rc::run
