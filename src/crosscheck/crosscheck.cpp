// Crosscheck against an oracle bundle (see crosscheck.hpp).
#include "crosscheck/crosscheck.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <regex>
#include <set>

#include "autodiff/var.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "model/reschunk.hpp"
#include "nn/batch_norm.hpp"
#include "nn/optim.hpp"

namespace rc::crosscheck {

using model::Config;
using model::ResChunk;
using model::config_from_bundle;
namespace {

const char* const kWatchedBn[] = {"joint_grouping.mlp1.bn", "start_gcn.bn1d", "end_gcn_1.0.bn1"};

bool is_expected_name(const std::string& n) {
  if (n.rfind("err.", 0) == 0 || n.rfind("config.", 0) == 0 || n == "x" || n == "y" || n == "gumbel_noise")
    return false;
  const std::string head = n.substr(0, n.find('.'));
  return head == "fwd" || head == "grad" || head == "opt1" || head == "train" || head == "after" ||
         head == "eval" || head == "eval_init";
}

// The first `keep` rows of axis 1 (of a Tensor or an IntTensor).
template <typename AnyTensor>
AnyTensor first_rows(const AnyTensor& t, int64_t keep) {
  core::Shape s = t.shape();
  const int64_t inner = t.numel() / (s[0] * s[1]);
  core::Shape o = s;
  o[1] = keep;
  AnyTensor out(o);
  for (int64_t b = 0; b < s[0]; ++b)
    for (int64_t i = 0; i < keep * inner; ++i) out[b * keep * inner + i] = t[b * s[1] * inner + i];
  return out;
}

// The bundle's optimiser constants as torch uses them (Python floats: the shortest decimals).
nn::AdamConfig adam_config(const core::Bundle& d) {
  nn::AdamConfig a;
  a.lr = nn::decimal_of(d.f32_scalar("config.adam_lr"));
  a.beta1 = nn::decimal_of(d.f32_scalar("config.adam_beta1"));
  a.beta2 = nn::decimal_of(d.f32_scalar("config.adam_beta2"));
  a.eps = nn::decimal_of(d.f32_scalar("config.adam_eps"));
  a.weight_decay = nn::decimal_of(d.f32_scalar("config.weight_decay"));
  return a;
}

std::vector<ad::Var> param_vars(const ResChunk& m) {
  std::vector<ad::Var> v;
  for (auto& [name, p] : m.named_parameters()) v.push_back(p);
  return v;
}

}  // namespace

core::Bundle compute_bundle_results(const core::Bundle& d, nn::LayerPath path) {
  const Config cfg = config_from_bundle(d);
  if (cfg.encoder_dropout != 0.0f || cfg.gcn_dropout != 0.0f)
    rc::fail(d.source + ": bundles are made with dropout 0; this one has non-zero dropout");
  const core::Tensor& x = d.f32("x");
  const core::Tensor& y = d.f32("y");
  const core::Tensor& noise = d.f32("gumbel_noise");
  // The batch comes from the bundle too: bound it (and the memory it needs) before any model exists.
  if (x.ndim() != 3) rc::fail(d.source + ": x has shape " + core::shape_str(x.shape()) + ", expected [B, K, T]");
  cfg.validate(x.dim(0), /*training=*/true);
  core::Rng rng(0);  // unused: no dropout, noise injected
  core::Bundle res;
  res.source = "results of " + d.source;

  // 1. one train-mode forward + backward from the initial state
  ResChunk model(cfg, 0);
  model.set_layer_path(path);
  model.load_state(d);
  ResChunk::Output o = model.forward(x, &y, /*training=*/true, rng, &noise);
  ad::backward(o.loss);
  const int nj = cfg.num_joints;
  res.set("fwd.jg.node_in", o.node_in.value());
  res.set("fwd.jg.h1", o.h1.value());
  res.set("fwd.jg.e1", o.e1.value());
  res.set("fwd.jg.h2", o.h2.value());
  res.set("fwd.jg.e2", o.e2.value());
  res.set("fwd.logits", o.logits.value());
  res.set("fwd.edges", o.edges);
  res.set("fwd.rel", o.rel);
  res.set("fwd.labels", o.labels);
  res.set("fwd.merge_ids", first_rows(o.merge_ids, nj - cfg.n_groups));
  res.set("fwd.merge_dist", first_rows(o.merge_dist, nj - cfg.n_groups));
  res.set("fwd.x_scale", o.x_scale);
  res.set("fwd.y_scale", o.y_scale);
  res.set("fwd.pre", o.pre.value());
  for (size_t c = 0; c < o.feat.size(); ++c) {
    res.set("fwd.feat_" + std::to_string(c + 1), o.feat[c].value());
    res.set("fwd.chunk_out_" + std::to_string(c + 1), o.chunk_out[c].value());
  }
  res.set("fwd.coarse_feat", o.coarse_feat.value());
  res.set("fwd.pred_1", o.pred_1.value());
  res.set("fwd.pred_2", o.pred_2.value());
  res.set("fwd.kl", o.kl.value());
  res.set("fwd.nll_1", o.nll_1.value());
  res.set("fwd.nll_2", o.nll_2.value());
  res.set("fwd.loss", o.loss.value());
  {
    core::Bundle state;
    model.save_state(state);
    for (const char* bn : kWatchedBn)
      for (const char* what : {".running_mean", ".running_var", ".num_batches_tracked"}) {
        const std::string n = std::string(bn) + what;
        const core::Bundle::Entry& e = state.entry(n);
        if (std::holds_alternative<core::Tensor>(e)) res.set("fwd.buffers." + n, std::get<core::Tensor>(e));
        else res.set("fwd.buffers." + n, std::get<core::IntTensor>(e));
      }
  }
  for (auto& [name, p] : model.named_parameters()) {
    if (!p.has_grad()) rc::fail("crosscheck: parameter " + name + " received no gradient");
    res.set("grad." + name, p.grad());
  }

  const float clip = d.f32_scalar("config.grad_clip_value");
  // 1b. one clip + Adam step from the initial state with the bundle's own gradients
  {
    ResChunk m1(cfg, 0);
    m1.set_layer_path(path);
    m1.load_state(d);
    std::vector<ad::Var> params = param_vars(m1);
    for (auto& [name, p] : m1.named_parameters()) p.grad_buffer() = d.f32("grad." + name);
    nn::clip_grad_value(params, clip);
    nn::Adam adam(params, adam_config(d));
    adam.step();
    for (auto& [name, p] : m1.named_parameters()) res.set("opt1." + name, p.value());
  }

  // 2. `steps` full training steps on the same batch and noise, with the first forward's groups
  {
    const int64_t steps = d.i64_scalar("config.steps");
    if (steps < 0 || steps > 1000) rc::fail(d.source + ": config.steps = " + std::to_string(steps) + ", expected 0 to 1000");
    ResChunk m2(cfg, 0);
    m2.set_layer_path(path);
    m2.load_state(d);
    std::vector<ad::Var> params = param_vars(m2);
    nn::Adam adam(params, adam_config(d));
    core::Tensor losses({steps});
    for (int64_t s = 0; s < steps; ++s) {
      adam.zero_grad();
      ResChunk::Output st = m2.forward(x, &y, /*training=*/true, rng, &noise, &o.labels);
      losses[s] = st.loss.value().item();
      ad::backward(st.loss);
      nn::clip_grad_value(params, clip);
      adam.step();
    }
    res.set("train.loss", losses);
    m2.save_state(res, "after.");
  }

  // 3. eval-mode predictions (hard Gumbel sample, same noise), no gradient recording
  {
    ad::NoGradGuard no_grad;
    if (d.has("after.start_gcn.gcn.weight")) {
      ResChunk trained(cfg, 0);
      trained.set_layer_path(path);
      trained.load_state(d, "after.");
      ResChunk::Output e = trained.forward(x, nullptr, /*training=*/false, rng, &noise);
      // eval.pred in the layout the reference returns in eval mode, [B, T, K]
      res.set("eval.pred", core::transpose_last_two(e.pred_1.value()));
      res.set("eval.kl", e.kl.value());
    }
    ResChunk init(cfg, 0);
    init.set_layer_path(path);
    init.load_state(d);
    ResChunk::Output e = init.forward(x, nullptr, /*training=*/false, rng, &noise);
    res.set("eval_init.pred", core::transpose_last_two(e.pred_1.value()));
  }
  return res;
}

CrosscheckReport compare_bundle_results(const core::Bundle& exp, const core::Bundle& act, double factor,
                                        double rtol) {
  static const std::regex zero_grad_bias(
      R"(^after\.(start_gcn\.gcn|gc_block_\d+\.\d+\.gc[12]|end_gcn_1\.\d+\.gc[12])\.bias$)");
  CrosscheckReport rep;
  double worst_ratio = 0.0;
  std::string worst_name;
  for (const std::string& n : exp.names()) {
    if (!is_expected_name(n)) continue;
    CrosscheckLine line;
    line.name = n;
    if (!act.has(n)) {
      ++rep.missing;
      line.note = "not computed";
      rep.lines.push_back(line);
      continue;
    }
    const core::Bundle::Entry& ee = exp.entry(n);
    const core::Bundle::Entry& ae = act.entry(n);
    if (std::holds_alternative<core::IntTensor>(ee)) {
      const core::IntTensor& e = std::get<core::IntTensor>(ee);
      if (!std::holds_alternative<core::IntTensor>(ae)) {
        line.note = "dtype f32, expected i64";
      } else {
        const core::IntTensor& a = std::get<core::IntTensor>(ae);
        if (a.shape() != e.shape()) {
          line.note = "shape " + core::shape_str(a.shape()) + " vs " + core::shape_str(e.shape());
        } else if (a.values() == e.values()) {
          line.ok = true;
        } else if (n == "fwd.labels" && e.ndim() == 2) {
          // same partition with the two group numbers swapped?
          bool same = true;
          const int64_t rows = e.shape()[0], cols = e.shape()[1];
          for (int64_t r = 0; r < rows && same; ++r) {
            bool eq = true, sw = true;
            for (int64_t c = 0; c < cols; ++c) {
              eq = eq && a[r * cols + c] == e[r * cols + c];
              sw = sw && a[r * cols + c] == 1 - e[r * cols + c];
            }
            same = eq || sw;
          }
          line.ok = same;
          line.note = same ? "same partitions, group numbers swapped" : "integer values differ";
        } else {
          int64_t bad = 0, first = -1;
          for (int64_t i = 0; i < e.numel(); ++i)
            if (a[i] != e[i]) bad += 1, first = first < 0 ? i : first;
          line.note = std::to_string(bad) + " integers differ (first at flat index " + std::to_string(first) + ")";
        }
      }
    } else {
      const core::Tensor& e = std::get<core::Tensor>(ee);
      if (!std::holds_alternative<core::Tensor>(ae)) {
        line.note = "dtype i64, expected f32";
      } else if (std::get<core::Tensor>(ae).shape() != e.shape()) {
        line.note = "shape " + core::shape_str(std::get<core::Tensor>(ae).shape()) + " vs " + core::shape_str(e.shape());
      } else {
        const core::Tensor& a = std::get<core::Tensor>(ae);
        double diff = 0.0, scale = 0.0;
        int64_t worst = 0;
        for (int64_t i = 0; i < e.numel(); ++i) {
          const double dv = std::fabs(double(a[i]) - double(e[i]));
          if (dv > diff || std::isnan(dv)) diff = std::isnan(dv) ? INFINITY : dv, worst = i;
          scale = std::max(scale, std::fabs(double(e[i])));
        }
        const double err = exp.has_f32("err." + n) ? double(exp.f32_scalar("err." + n)) : 0.0;
        double tol = factor * err + rtol * scale;
        bool ok = diff <= tol;
        if (!ok && n.rfind("after.", 0) == 0) {
          // Adam near sign descent: noise-level gradients may move an entry by +-lr per step
          const double slack = tol + 2.1 * double(exp.f32_scalar("config.adam_lr")) * double(exp.i64_scalar("config.steps"));
          int64_t off = 0;
          for (int64_t i = 0; i < e.numel(); ++i) off += std::fabs(double(a[i]) - double(e[i])) > tol ? 1 : 0;
          ok = diff <= slack && (std::regex_match(n, zero_grad_bias) || double(off) <= std::max(1.0, 0.01 * double(e.numel())));
          if (ok) {
            tol = slack;
            line.note = std::to_string(off) + " entries within the Adam allowance; ";
          }
        }
        line.max_abs = diff, line.tol = tol, line.ok = ok;
        char buf[160];
        if (e.numel())
          std::snprintf(buf, sizeof buf, "worst at %lld: %.9g vs expected %.9g", (long long)worst, double(a[worst]), double(e[worst]));
        else
          std::snprintf(buf, sizeof buf, "empty");
        line.note += buf;
        const double ratio = tol > 0 ? diff / tol : (diff == 0 ? 0.0 : INFINITY);
        if (ratio > worst_ratio) worst_ratio = ratio, worst_name = n;
      }
    }
    if (!line.ok) ++rep.failed;
    rep.lines.push_back(line);
  }
  char buf[256];
  std::snprintf(buf, sizeof buf, "%zu quantities, %d failed, %d missing; worst diff/tol %.3g (%s): %s",
                rep.lines.size(), rep.failed, rep.missing, worst_ratio, worst_name.c_str(), rep.pass() ? "PASS" : "FAIL");
  rep.summary = buf;
  return rep;
}

}  // namespace rc::crosscheck
