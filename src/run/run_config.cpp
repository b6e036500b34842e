// Model + training keys of the config format (docs/training.md has the same table).
#include "run/run_config.hpp"

#include <limits>
#include <sstream>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "core/error.hpp"
#include "core/quote.hpp"
#include "core/number_text.hpp"
#include "model/resources.hpp"
#include "run/fixed_groups.hpp"

namespace rc::run {

namespace {

constexpr int64_t kBig = std::numeric_limits<int32_t>::max();
constexpr int64_t kAny = std::numeric_limits<int64_t>::max();

// One key of the config format: the member of TrainOptions or model::Config it sets, and what
// it accepts. apply_config reads and format_run_config writes the keys in table order, so the
// file's key order and the first error reported both follow the table.
template <typename C>
struct Field {
  using Member = std::variant<int C::*, int64_t C::*, uint64_t C::*, double C::*, float C::*, bool C::*, std::string C::*,
                              model::ResidualMode C::*, model::GroupingMode C::*, model::InferenceNoise C::*>;
  std::string key;
  Member member;
  int64_t min = 0, max = 0;            // integers
  double real_min = 0, real_max = 0;   // double and float
  std::vector<std::string> choices;    // strings and enums: the accepted values, in message order
  std::vector<int> enum_values;        // enums: the enumerator each choice stands for
};

template <typename C, typename T>
  requires std::is_integral_v<T>
Field<C> integer(std::string key, T C::*member, int64_t min, int64_t max) {
  return {std::move(key), member, min, max, 0, 0, {}, {}};
}
template <typename C, typename T>
  requires std::is_floating_point_v<T>
Field<C> real(std::string key, T C::*member, double min, double max) {
  return {std::move(key), member, 0, 0, min, max, {}, {}};
}
template <typename C>
Field<C> flag(std::string key, bool C::*member) {
  return {std::move(key), member, 0, 0, 0, 0, {}, {}};
}
template <typename C>
Field<C> choice(std::string key, std::string C::*member, std::vector<std::string> allowed) {
  return {std::move(key), member, 0, 0, 0, 0, std::move(allowed), {}};
}
template <typename C, typename E>
  requires std::is_enum_v<E>
Field<C> enumerated(std::string key, E C::*member, std::vector<std::pair<std::string, E>> names) {
  Field<C> f{std::move(key), member, 0, 0, 0, 0, {}, {}};
  for (const auto& [name, value] : names) {
    f.choices.push_back(name);
    f.enum_values.push_back(static_cast<int>(value));
  }
  return f;
}

// Training options.
const std::vector<Field<TrainOptions>>& train_fields() {
  using T = TrainOptions;
  static const std::vector<Field<T>> fields = {
      choice("dataset", &T::dataset, {"h36m", "cmu", "synthetic"}),
      choice("protocol", &T::protocol, {"paper", "authors"}),
      integer("epochs", &T::epochs, 1, kBig),
      integer("batch", &T::batch, 2, model::kMaxBatch),
      real("lr", &T::lr, 1e-12, 10),
      real("beta1", &T::beta1, 0, 0.999999999),
      real("beta2", &T::beta2, 0, 0.999999999),
      real("adam_eps", &T::adam_eps, 0, 1),
      real("weight_decay", &T::weight_decay, 0, 1),
      real("grad_clip_value", &T::grad_clip_value, 0, 1e30),
      integer("seed", &T::seed, 0, kAny),
      integer("patience", &T::patience, 0, 1 << 20),
      integer("max_steps", &T::max_steps, 0, kAny),
      integer("steps_per_epoch", &T::steps_per_epoch, 0, kAny),
      integer("val_samples", &T::val_samples, 0, kAny),
      real("time_limit_s", &T::time_limit_s, 0, 1e12),
      integer("checkpoint_every", &T::checkpoint_every, 0, kAny),
      integer("log_every", &T::log_every, 1, kAny),
      integer("synthetic_train", &T::synthetic_train, 1, 1 << 20),
      integer("synthetic_val", &T::synthetic_val, 1, 1 << 20),
      integer("synthetic_test", &T::synthetic_test, 1, 1 << 20),
      integer("synthetic_frames", &T::synthetic_frames, 50, kMaxSyntheticFrames),
  };
  return fields;
}

// Model (model/config.hpp; the limits are model/resources.hpp, checked again by validate()).
// fixed_labels, which also takes a symbolic value, is read and written by hand after these.
const std::vector<Field<model::Config>>& model_fields() {
  using M = model::Config;
  using model::ResidualMode, model::GroupingMode, model::InferenceNoise;
  static const std::vector<Field<M>> fields = {
      integer("num_joints", &M::num_joints, 2, model::kMaxJoints),
      integer("t_in", &M::t_in, 1, model::kMaxFrames),
      integer("t_out", &M::t_out, 1, model::kMaxFrames),
      integer("hidden", &M::hidden, 1, model::kMaxWidth),
      integer("encoder_hidden", &M::encoder_hidden, 1, model::kMaxWidth),
      integer("encoder_mlp_hidden", &M::encoder_mlp_hidden, 1, model::kMaxWidth),
      integer("encoder_mlp_num_layers", &M::encoder_mlp_num_layers, 1, model::kMaxMlpLayers),
      integer("num_edge_types", &M::num_edge_types, 2, model::kMaxEdgeTypes),
      integer("n_chunks", &M::n_chunks, 1, model::kMaxFrames),
      integer("stack_blocks", &M::stack_blocks, 1, model::kMaxStackBlocks),
      integer("n_groups", &M::n_groups, 1, model::kMaxJoints),
      real("distance_threshold", &M::distance_threshold, 0, 1e30),
      real("gumbel_tau", &M::gumbel_tau, 1e-6, 1e6),
      real("no_edge_prior", &M::no_edge_prior, 1e-6, 1 - 1e-6),
      real("encoder_dropout", &M::encoder_dropout, 0, 0.99),
      real("gcn_dropout", &M::gcn_dropout, 0, 0.99),
      real("nll_variance", &M::nll_variance, 1e-30, 1e30),
      real("kl_eps", &M::kl_eps, 0, 1),
      real("gumbel_eps", &M::gumbel_eps, 0, 1),
      real("pono_eps", &M::pono_eps, 0, 1),
      real("bn_eps", &M::bn_eps, 0, 1),
      real("bn_momentum", &M::bn_momentum, 0, 1),
      enumerated("residual_mode", &M::residual_mode,
                 {{"frame_cumulative", ResidualMode::FrameCumulative}, {"chunk_level", ResidualMode::ChunkLevel}}),
      enumerated("grouping", &M::grouping,
                 {{"n_clusters", GroupingMode::NClusters}, {"distance_threshold", GroupingMode::DistanceThreshold}}),
      enumerated("inference_noise", &M::inference_noise,
                 {{"gumbel", InferenceNoise::Gumbel}, {"noise_free", InferenceNoise::NoiseFree}}),
      flag("eval_skip_unused", &M::eval_skip_unused),
      flag("single_scale", &M::single_scale),
      flag("one_chunk_global_residual", &M::one_chunk_global_residual),
      flag("use_pono", &M::use_pono),
  };
  return fields;
}

// Reading one key into its member (left unchanged when the key is absent).
template <typename C>
void read_value(io::KeyValueReader& r, const Field<C>& f, int& v) {
  r.get_int(f.key, v, static_cast<int>(f.min), static_cast<int>(f.max));
}
template <typename C>
void read_value(io::KeyValueReader& r, const Field<C>& f, int64_t& v) {
  r.get_int(f.key, v, f.min, f.max);
}
template <typename C>
void read_value(io::KeyValueReader& r, const Field<C>& f, uint64_t& v) {
  int64_t x = static_cast<int64_t>(v);
  if (r.get_int(f.key, x, f.min, f.max)) v = static_cast<uint64_t>(x);
}
template <typename C>
void read_value(io::KeyValueReader& r, const Field<C>& f, double& v) {
  r.get_double(f.key, v, f.real_min, f.real_max);
}
template <typename C>
void read_value(io::KeyValueReader& r, const Field<C>& f, float& v) {
  r.get_float(f.key, v, f.real_min, f.real_max);
}
template <typename C>
void read_value(io::KeyValueReader& r, const Field<C>& f, bool& v) {
  r.get_bool(f.key, v);
}
template <typename C>
void read_value(io::KeyValueReader& r, const Field<C>& f, std::string& v) {
  r.get_choice(f.key, v, f.choices);
}
template <typename C, typename E>
  requires std::is_enum_v<E>
void read_value(io::KeyValueReader& r, const Field<C>& f, E& v) {
  std::string s;
  if (!r.get_choice(f.key, s, f.choices)) return;
  for (size_t i = 0; i < f.choices.size(); ++i)
    if (f.choices[i] == s) v = static_cast<E>(f.enum_values[i]);
}

template <typename C>
void read_field(io::KeyValueReader& r, const Field<C>& f, C& owner) {
  std::visit([&](auto member) { read_value(r, f, owner.*member); }, f.member);
}

// Writing one member as the text its key reads back exactly.
template <typename C, typename T>
void write_value(std::ostream& o, const Field<C>& f, const T& v) {
  if constexpr (std::is_same_v<T, bool>) {
    o << (v ? "true" : "false");
  } else if constexpr (std::is_floating_point_v<T>) {
    o << core::shortest_text(v);
  } else if constexpr (std::is_enum_v<T>) {
    for (size_t i = 0; i < f.choices.size(); ++i)
      if (f.enum_values[i] == static_cast<int>(v)) o << f.choices[i];
  } else {
    o << v;
  }
}

template <typename C>
void write_field(std::ostream& o, const Field<C>& f, const C& owner) {
  o << f.key << " = ";
  std::visit([&](auto member) { write_value(o, f, owner.*member); }, f.member);
  o << "\n";
}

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
  for (const Field<TrainOptions>& f : train_fields()) read_field(r, f, t);
  for (const Field<model::Config>& f : model_fields()) read_field(r, f, m);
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
  std::ostringstream o;
  o << "# training\n";
  for (const Field<TrainOptions>& f : train_fields()) write_field(o, f, cfg.train);
  o << "# model\n";
  for (const Field<model::Config>& f : model_fields()) write_field(o, f, m);
  o << "fixed_labels = ";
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
