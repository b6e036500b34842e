// Training windows (see windows.hpp). Shuffling is a Fisher-Yates pass driven by Rng::below, and
// each sample's sub-window offset is one more Rng::below draw, so the batches depend only on the
// seed, the configuration and the set (not on threads or timing).
#include "motion/windows.hpp"

#include <utility>

#include "core/error.hpp"

namespace rc::motion {

WindowConfig WindowConfig::paper() { return WindowConfig{}; }

WindowConfig WindowConfig::authors() {
  WindowConfig c;
  c.window_frames = 150;  // 3 s at 50 Hz
  c.stride = 1;
  c.frame_step = 2;       // 100 frames at 50 Hz -> 50 frames at 25 Hz
  c.whole_sequences = true;
  return c;
}

std::vector<WindowRecord> make_window_records(const MotionSet& set, const WindowConfig& c) {
  if (c.t_in < 1 || c.t_out < 1 || c.frame_step < 1 || c.stride < 1 || c.window_frames < 1)
    fail("windows: t_in, t_out, frame_step, stride and window_frames must be >= 1");
  if (c.sub_window() > c.window_frames)
    fail("windows: a sample spans " + std::to_string(c.sub_window()) + " frames ((t_in + t_out) * frame_step) but a window has only " +
         std::to_string(c.window_frames));
  std::vector<WindowRecord> records;
  for (size_t s = 0; s < set.sequences.size(); ++s) {
    const int64_t n = set.sequences[s].frames;
    for (int64_t start = 0; start + c.window_frames <= n; start += c.stride)
      records.push_back(WindowRecord{static_cast<int64_t>(s), start, c.window_frames});
    if (c.whole_sequences && n >= c.sub_window()) records.push_back(WindowRecord{static_cast<int64_t>(s), 0, n});
  }
  return records;
}

WindowSampler::WindowSampler(const MotionSet& set, const WindowConfig& config, uint64_t seed)
    : set_(&set), config_(config), rng_(seed), records_(make_window_records(set, config)) {
  if (records_.empty())
    fail("windows: no sequence of the set has " + std::to_string(config.window_frames) + " frames (" +
         std::to_string(set.sequences.size()) + " sequences)");
  start_epoch();
}

void WindowSampler::start_epoch() {
  if (config_.shuffle) {
    for (int64_t i = num_records() - 1; i > 0; --i) {
      const int64_t j = static_cast<int64_t>(rng_.below(static_cast<uint64_t>(i + 1)));
      std::swap(records_[static_cast<size_t>(i)], records_[static_cast<size_t>(j)]);
    }
  }
  cursor_ = 0;
}

int64_t WindowSampler::batches_per_epoch(int64_t batch) const {
  if (batch < 1) fail("windows: batch size must be >= 1, got " + std::to_string(batch));
  return (num_records() + batch - 1) / batch;
}

void WindowSampler::fill_sample(const WindowRecord& r, int64_t offset, int64_t b, WindowBatch* out) const {
  const MotionSequence& seq = set_->sequences[static_cast<size_t>(r.sequence)];
  const int64_t K = set_->channels;
  const int64_t first = r.start + offset;
  RC_ASSERT(first + config_.sub_window() <= seq.frames, "window sample runs past its sequence");
  float* x = out->x.data() + b * K * config_.t_in;
  float* y = out->y.data() + b * K * config_.t_out;
  for (int64_t t = 0; t < config_.t_in + config_.t_out; ++t) {
    const float* frame = seq.frame(first + t * config_.frame_step);
    for (int64_t k = 0; k < K; ++k) {
      if (t < config_.t_in)
        x[k * config_.t_in + t] = frame[k];  // [K, t_in]
      else
        y[k * config_.t_out + (t - config_.t_in)] = frame[k];
    }
  }
}

WindowBatch WindowSampler::next(int64_t batch) {
  if (batch < 1) fail("windows: batch size must be >= 1, got " + std::to_string(batch));
  const int64_t K = set_->channels;
  WindowBatch out;
  out.x = core::Tensor({batch, K, config_.t_in});
  out.y = core::Tensor({batch, K, config_.t_out});
  out.records.reserve(size_t(batch));
  out.offsets.reserve(size_t(batch));
  for (int64_t b = 0; b < batch; ++b) {
    if (cursor_ >= num_records()) {
      ++epoch_;
      start_epoch();
    }
    const WindowRecord r = records_[static_cast<size_t>(cursor_++)];
    const int64_t room = r.length - config_.sub_window();  // >= 0 by construction
    const int64_t offset = config_.random_offset ? static_cast<int64_t>(rng_.below(static_cast<uint64_t>(room + 1))) : 0;
    fill_sample(r, offset, b, &out);
    out.records.push_back(r);
    out.offsets.push_back(offset);
  }
  return out;
}

}  // namespace rc::motion
