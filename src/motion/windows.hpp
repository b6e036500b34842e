// Training windows (paper, "Datasets"): 3 s windows cut from every sequence at a fixed stride;
// each sample is a random 2 s sub-window of one of them, its first 1 s observed (x) and the next
// 1 s to predict (y), as [B, K, T] float tensors (channel k = 3 j + c, time last).
// Two configurations: the paper's (25 Hz data, 75-frame windows, stride 10, 50-frame sub-windows)
// and the authors' code's (50 Hz data, 150-frame windows, stride 1, plus each whole sequence as a
// record; a random 100-frame sub-window taken at every second frame). Deterministic from a seed
// (rc::core::Rng): the same seed and data give the same batches. No augmentation, no normalisation.
#pragma once

#include <cstdint>
#include <vector>

#include "core/rng.hpp"
#include "core/tensor.hpp"
#include "motion/dataset.hpp"

namespace rc::motion {

struct WindowConfig {
  int64_t window_frames = 75;   // length of a window, in frames of the MotionSet
  int64_t stride = 10;          // between window starts
  int64_t frame_step = 1;       // the sample takes every frame_step-th frame of its sub-window
  int64_t t_in = 25;            // observed frames per sample (after frame_step)
  int64_t t_out = 25;           // predicted frames per sample
  bool whole_sequences = false; // also add every whole sequence as one record (authors' code)
  bool shuffle = true;          // reshuffle the records at every epoch
  bool random_offset = true;    // random sub-window start inside the record; false = start 0

  int64_t sub_window() const { return (t_in + t_out) * frame_step; }  // frames a sample spans

  static WindowConfig paper();    // load the set at 25 Hz (LoadOptions::downsample = 2)
  static WindowConfig authors();  // load the set at 50 Hz (LoadOptions::downsample = 1)
};

// One record: frames [start, start + length) of sequence `sequence`.
struct WindowRecord {
  int64_t sequence = 0;
  int64_t start = 0;
  int64_t length = 0;
};

struct WindowBatch {
  core::Tensor x;  // [B, K, t_in]
  core::Tensor y;  // [B, K, t_out]
  // Recycled blocks, like the tensors (core/recycler.hpp): a batch is drawn every training step.
  core::RecycledVector<WindowRecord> records;  // per sample
  core::RecycledVector<int64_t> offsets;       // per sample: first frame = records[b].start + offsets[b]
};

// Records of a set: windows at starts 0, stride, 2 stride, ... that fit in the sequence, in
// sequence order (plus whole sequences when configured). Sequences shorter than the window
// contribute none (and no whole-sequence record if shorter than the sub-window).
std::vector<WindowRecord> make_window_records(const MotionSet& set, const WindowConfig& config);

class WindowSampler {
 public:
  // The set must outlive the sampler. rc::Error if the configuration is inconsistent
  // (sub-window longer than a window, non-positive sizes) or no record fits.
  WindowSampler(const MotionSet& set, const WindowConfig& config, uint64_t seed);

  int64_t num_records() const { return static_cast<int64_t>(records_.size()); }
  const std::vector<WindowRecord>& records() const { return records_; }  // in epoch order
  int64_t epoch() const { return epoch_; }
  int64_t channels() const { return set_->channels; }

  // The next `batch` samples. Records are visited in the epoch's shuffled order; an epoch that
  // runs out mid-batch is followed by a freshly shuffled one (so every batch has `batch` samples).
  WindowBatch next(int64_t batch);
  // Batches of `batch` samples covering one full epoch (the last one may be smaller).
  int64_t batches_per_epoch(int64_t batch) const;

 private:
  void start_epoch();
  void fill_sample(const WindowRecord& r, int64_t offset, int64_t b, WindowBatch* out) const;

  const MotionSet* set_;
  WindowConfig config_;
  core::Rng rng_;
  std::vector<WindowRecord> records_;
  int64_t cursor_ = 0;
  int64_t epoch_ = 0;
};

}  // namespace rc::motion
