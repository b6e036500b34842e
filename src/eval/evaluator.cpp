// The evaluation loop (see evaluator.hpp).
#include "eval/evaluator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "core/thread_pool.hpp"
#include "eval/metrics.hpp"

namespace rc::eval {

namespace {

constexpr int64_t K_FUT = kFutureFrames;

const double* frame_at(const ActionWindows& action, const EvalWindow& w, int64_t index) {
  return action.sequences[static_cast<size_t>(w.sequence)].frame(index);
}

}  // namespace

std::string resolve_data_dir(const std::string& dir, motion::DatasetId dataset) {
  const std::filesystem::path nested = std::filesystem::path(dir) / motion::dataset_info(dataset).name;
  return std::filesystem::is_directory(nested) ? nested.string() : dir;
}

std::vector<double> predict_full_frames(motion::DatasetId dataset, const ActionWindows& action, size_t begin, size_t end,
                                        Predictor& predictor) {
  const motion::DatasetInfo& info = motion::dataset_info(dataset);
  RC_ASSERT(begin < end && end <= action.windows.size(), "window range out of bounds");
  const int64_t B = static_cast<int64_t>(end - begin);
  const int64_t D = info.values_per_frame;
  const bool full = predictor.input() == PredictorInput::full_frames;
  const int64_t C = full ? D : info.channels();
  const int64_t offered = action.windows[begin].observed.count;
  const int64_t wanted = predictor.observed_frames();
  if (wanted < 0 || wanted > offered)
    fail("model " + predictor.name() + " reads " + std::to_string(wanted) + " observed frames, the protocol offers " +
         std::to_string(offered));
  const int64_t n_obs = wanted == 0 ? offered : wanted;

  // Observed input [B, C, n_obs]: the last n_obs observed frames.
  core::Tensor observed({B, C, n_obs});
  std::vector<double> channels(static_cast<size_t>(C));
  for (int64_t b = 0; b < B; ++b) {
    const EvalWindow& w = action.windows[begin + static_cast<size_t>(b)];
    RC_ASSERT(w.observed.count == offered, "windows of one action offer the same history");
    for (int64_t t = 0; t < n_obs; ++t) {
      const double* frame = frame_at(action, w, w.observed.at(offered - n_obs + t));
      if (full)
        channels.assign(frame, frame + D);
      else
        motion::select_used_channels(info, frame, channels.data());
      for (int64_t c = 0; c < C; ++c) observed[(b * C + c) * n_obs + t] = static_cast<float>(channels[static_cast<size_t>(c)]);
    }
  }
  const core::Tensor pred = predictor.predict(observed, K_FUT);
  if (pred.shape() != core::Shape{B, C, K_FUT})
    fail("model " + predictor.name() + " returned " + core::shape_str(pred.shape()) + ", expected " +
         core::shape_str({B, C, K_FUT}));
  for (float v : pred.values())
    if (!std::isfinite(v)) fail("model " + predictor.name() + " returned a non-finite value");

  // Full frames: the last observed frame, overwritten with what the model predicts.
  std::vector<double> out(static_cast<size_t>(B * K_FUT * D));
  std::vector<float> slice(static_cast<size_t>(C));
  for (int64_t b = 0; b < B; ++b) {
    const EvalWindow& w = action.windows[begin + static_cast<size_t>(b)];
    const double* last = frame_at(action, w, w.observed.at(offered - 1));
    for (int64_t k = 0; k < K_FUT; ++k) {
      double* dst = out.data() + (b * K_FUT + k) * D;
      for (int64_t c = 0; c < C; ++c) slice[static_cast<size_t>(c)] = pred[(b * C + c) * K_FUT + k];
      if (full) {
        for (int64_t d = 0; d < D; ++d) dst[d] = static_cast<double>(slice[static_cast<size_t>(d)]);
      } else {
        for (int64_t d = 0; d < D; ++d) dst[d] = last[d];
        motion::scatter_used_channels(info, slice.data(), dst);
      }
    }
  }
  return out;
}

namespace {

// ref_aa vectors of every frame of every sequence of an action (the ground-truth side of the
// metric, computed once: all-windows reads each frame in up to 25 windows).
using AaCache = std::vector<std::vector<double>>;

AaCache ground_truth_aa(const motion::DatasetInfo& info, const ActionWindows& action) {
  AaCache cache(action.sequences.size());
  const int64_t width = 3 * info.num_joints;
  for (size_t s = 0; s < action.sequences.size(); ++s) {
    const motion::ExpmapSequence& seq = action.sequences[s];
    cache[s].resize(static_cast<size_t>(seq.frames * width));
    core::parallel_for(seq.frames, 64, [&](int64_t lo, int64_t hi) {
      for (int64_t f = lo; f < hi; ++f) ref_aa_vectors(info, seq.frame(f), false, cache[s].data() + f * width);
    });
  }
  return cache;
}

std::vector<double> errors_of_window(motion::DatasetId dataset, Metric metric, const ActionWindows& action,
                                     const EvalWindow& w, const double* predicted, const AaCache* aa_cache);

}  // namespace

std::vector<double> window_errors(motion::DatasetId dataset, Metric metric, const ActionWindows& action,
                                  const EvalWindow& w, const double* predicted) {
  return errors_of_window(dataset, metric, action, w, predicted, nullptr);
}

namespace {

std::vector<double> errors_of_window(motion::DatasetId dataset, Metric metric, const ActionWindows& action,
                                     const EvalWindow& w, const double* predicted, const AaCache* aa_cache) {
  const motion::DatasetInfo& info = motion::dataset_info(dataset);
  const int64_t D = info.values_per_frame;
  std::vector<double> errors(static_cast<size_t>(K_FUT));
  RC_ASSERT(w.future.count == K_FUT, "every protocol scores 25 future frames");
  if (metric == Metric::euler) {
    std::vector<double> mask_frames(static_cast<size_t>(w.euler_mask.count * D));
    for (int64_t f = 0; f < w.euler_mask.count; ++f)
      euler_channels(frame_at(action, w, w.euler_mask.at(f)), D, mask_frames.data() + f * D);
    const std::vector<int> mask = std_mask(mask_frames.data(), w.euler_mask.count, D);
    std::vector<double> gt(static_cast<size_t>(D)), pr(static_cast<size_t>(D));
    for (int64_t k = 0; k < K_FUT; ++k) {
      euler_channels(frame_at(action, w, w.future.at(k)), D, gt.data());
      euler_channels(predicted + k * D, D, pr.data());
      errors[static_cast<size_t>(k)] = euler_distance(gt.data(), pr.data(), mask);
    }
  } else if (metric == Metric::mpjpe_mm) {
    for (int64_t k = 0; k < K_FUT; ++k) {
      const auto gt = positions_root_zeroed(*info.skeleton, frame_at(action, w, w.future.at(k)));
      const auto pr = positions_root_zeroed(*info.skeleton, predicted + k * D);
      errors[static_cast<size_t>(k)] = mean_joint_distance(gt, pr);
    }
  } else {
    const int64_t width = 3 * info.num_joints;
    std::vector<double> gt(static_cast<size_t>(width)), pr(gt.size());
    for (int64_t k = 0; k < K_FUT; ++k) {
      const double* gt_aa = gt.data();
      if (aa_cache)
        gt_aa = (*aa_cache)[static_cast<size_t>(w.sequence)].data() + w.future.at(k) * width;
      else
        ref_aa_vectors(info, frame_at(action, w, w.future.at(k)), false, gt.data());
      ref_aa_vectors(info, predicted + k * D, true, pr.data());
      errors[static_cast<size_t>(k)] = ref_aa_distance(gt_aa, pr.data(), info.num_joints);
    }
  }
  return errors;
}

}  // namespace

EvalResult evaluate_windows(const ProtocolWindows& pw, Metric metric, Predictor& predictor, int64_t batch_size) {
  check_protocol_metric(pw.protocol, metric);
  const auto t0 = std::chrono::steady_clock::now();
  const motion::DatasetInfo& info = motion::dataset_info(pw.dataset);
  EvalResult r;
  r.dataset = info.name;
  r.protocol = protocol_name(pw.protocol);
  r.metric = metric_name(metric);
  r.model = predictor.name();
  r.horizons_ms = horizon_ms(metric);
  r.horizon_frames = horizon_frames(metric);
  r.skipped = pw.skipped;
  const int64_t batch = batch_size > 0 ? batch_size : std::max<int64_t>(1, predictor.preferred_batch());
  const int64_t D = info.values_per_frame;

  for (const ActionWindows& action : pw.actions) {
    const size_t n = action.windows.size();
    RC_ASSERT(n > 0, "an evaluated action has windows");
    std::vector<double> errors(n * static_cast<size_t>(K_FUT));
    const AaCache aa_cache = metric == Metric::ref_aa ? ground_truth_aa(info, action) : AaCache{};
    for (size_t begin = 0; begin < n; begin += static_cast<size_t>(batch)) {
      const size_t end = std::min(n, begin + static_cast<size_t>(batch));
      const std::vector<double> predicted = predict_full_frames(pw.dataset, action, begin, end, predictor);
      core::parallel_for(static_cast<int64_t>(end - begin), 1, [&](int64_t lo, int64_t hi) {
        for (int64_t i = lo; i < hi; ++i) {
          const size_t w = begin + static_cast<size_t>(i);
          const auto e = errors_of_window(pw.dataset, metric, action, action.windows[w],
                                          predicted.data() + i * K_FUT * D, metric == Metric::ref_aa ? &aa_cache : nullptr);
          std::copy(e.begin(), e.end(), errors.begin() + static_cast<std::ptrdiff_t>(w * K_FUT));
        }
      });
    }
    std::vector<double> curve(static_cast<size_t>(K_FUT), 0.0);
    for (size_t w = 0; w < n; ++w)  // fixed order: the same sum for every thread count
      for (int64_t k = 0; k < K_FUT; ++k) curve[static_cast<size_t>(k)] += errors[w * K_FUT + static_cast<size_t>(k)];
    for (double& v : curve) v /= static_cast<double>(n);
    std::vector<double> row;
    for (int k : r.horizon_frames) row.push_back(curve[static_cast<size_t>(k)]);
    r.actions.push_back(action.action);
    r.values.push_back(row);
    r.per_frame.push_back(curve);
    r.windows.push_back(static_cast<int64_t>(n));
  }
  r.average.assign(r.horizons_ms.size(), 0.0);
  if (!r.values.empty()) {
    for (const auto& row : r.values)
      for (size_t h = 0; h < row.size(); ++h) r.average[h] += row[h];
    for (double& v : r.average) v /= static_cast<double>(r.values.size());
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

EvalResult evaluate(const EvalConfig& config, Predictor& predictor) {
  check_protocol_metric(config.protocol, config.metric);
  const auto t0 = std::chrono::steady_clock::now();
  const ProtocolWindows pw = build_protocol(config.dataset, config.protocol, config.data_dir, config.actions);
  EvalResult r = evaluate_windows(pw, config.metric, predictor, config.batch_size);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace rc::eval
