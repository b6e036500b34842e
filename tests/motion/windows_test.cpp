// Tests for src/motion/windows.cpp: record counts of the paper's and the authors' window layouts,
// that x / y hold the right frames in [B, K, T] order, that an epoch visits every record once,
// that batches depend only on the seed, and the configuration errors.
#include "motion/windows.hpp"

#include <gtest/gtest.h>

#include <set>

#include "motion/temp_dir.hpp"
#include "support/paths.hpp"

namespace rc::motion {
namespace {

using rc::testing::fails_with;

// Value of channel k at frame f of sequence s: s * 1e5 + f * 10 + k (exact in float for these sizes).
MotionSet synthetic_set(const std::vector<int64_t>& lengths, int64_t K = 6) {
  MotionSet set;
  set.channels = K;
  for (size_t s = 0; s < lengths.size(); ++s) {
    MotionSequence seq;
    seq.name = "seq" + std::to_string(s);
    seq.frames = lengths[s];
    seq.channels = K;
    for (int64_t f = 0; f < lengths[s]; ++f)
      for (int64_t k = 0; k < K; ++k) seq.data.push_back(static_cast<float>(s * 100000 + f * 10 + k));
    set.sequences.push_back(seq);
  }
  return set;
}

TEST(Windows, RecordCounts) {
  const MotionSet set = synthetic_set({75, 100, 74, 200});
  // Paper: starts 0, 10, ... with start + 75 <= n: 1, 3, 0, 13.
  EXPECT_EQ(make_window_records(set, WindowConfig::paper()).size(), 1u + 3u + 0u + 13u);
  // Authors: 150-frame windows at stride 1 (only the 200-frame sequence: 51) + whole sequences >= 100 frames.
  const auto r = make_window_records(set, WindowConfig::authors());
  EXPECT_EQ(r.size(), 51u + 2u);
  EXPECT_EQ(r.back().length, 200);
}

TEST(Windows, BatchHoldsConsecutiveFramesInBKT) {
  const MotionSet set = synthetic_set({90, 120});
  WindowSampler sampler(set, WindowConfig::paper(), 7);
  const WindowBatch b = sampler.next(5);
  ASSERT_EQ(b.x.shape(), (core::Shape{5, 6, 25}));
  ASSERT_EQ(b.y.shape(), (core::Shape{5, 6, 25}));
  for (int64_t i = 0; i < 5; ++i) {
    const int64_t first = b.records[i].start + b.offsets[i];
    EXPECT_LE(b.offsets[i], 25);
    EXPECT_EQ(b.records[i].start % 10, 0);
    for (int64_t k = 0; k < 6; ++k)
      for (int64_t t = 0; t < 25; ++t) {
        const float base = static_cast<float>(b.records[i].sequence * 100000 + k);
        ASSERT_EQ(b.x[(i * 6 + k) * 25 + t], base + static_cast<float>((first + t) * 10));
        ASSERT_EQ(b.y[(i * 6 + k) * 25 + t], base + static_cast<float>((first + 25 + t) * 10));
      }
  }
}

TEST(Windows, AuthorsLayoutStepsByTwo) {
  const MotionSet set = synthetic_set({160});
  WindowConfig c = WindowConfig::authors();
  WindowSampler sampler(set, c, 3);
  const WindowBatch b = sampler.next(4);
  for (int64_t i = 0; i < 4; ++i) {
    const int64_t first = b.records[i].start + b.offsets[i];
    EXPECT_LE(first + 100, 160);
    EXPECT_EQ(b.x[i * 6 * 25 + 1], static_cast<float>((first + 2) * 10));       // channel 0, t = 1
    EXPECT_EQ(b.y[i * 6 * 25 + 0], static_cast<float>((first + 50) * 10));      // first target frame
  }
}

TEST(Windows, EpochVisitsEveryRecordOnceAndSeedDecides) {
  const MotionSet set = synthetic_set({300, 180});
  WindowSampler a(set, WindowConfig::paper(), 11);
  const int64_t n = a.num_records();
  EXPECT_EQ(n, 23 + 11);
  const WindowBatch all = a.next(n);
  std::set<std::pair<int64_t, int64_t>> seen;
  for (const auto& r : all.records) seen.insert({r.sequence, r.start});
  EXPECT_EQ(static_cast<int64_t>(seen.size()), n);
  EXPECT_EQ(a.epoch(), 0);
  a.next(1);
  EXPECT_EQ(a.epoch(), 1);
  EXPECT_EQ(a.batches_per_epoch(8), (n + 7) / 8);

  WindowSampler b(set, WindowConfig::paper(), 11), c(set, WindowConfig::paper(), 12);
  // (b and c are fresh samplers; a above has moved on)
  const WindowBatch bb = b.next(16), cc = c.next(16);
  WindowSampler b2(set, WindowConfig::paper(), 11);
  EXPECT_EQ(b2.next(16).x.values(), bb.x.values());  // same seed, same batch
  EXPECT_NE(cc.x.values(), bb.x.values());           // another seed, another order
}

TEST(Windows, NoShuffleNoOffsetIsInOrder) {
  const MotionSet set = synthetic_set({95});
  WindowConfig c = WindowConfig::paper();
  c.shuffle = false;
  c.random_offset = false;
  WindowSampler s(set, c, 0);
  const WindowBatch b = s.next(3);
  EXPECT_EQ(b.records[0].start, 0);
  EXPECT_EQ(b.records[1].start, 10);
  EXPECT_EQ(b.records[2].start, 20);
  EXPECT_EQ(b.offsets, (std::vector<int64_t>{0, 0, 0}));
}

TEST(Windows, ConfigErrors) {
  const MotionSet set = synthetic_set({50});
  EXPECT_TRUE(fails_with([&] { WindowSampler s(set, WindowConfig::paper(), 1); }, {"no sequence", "75"}));
  WindowConfig c = WindowConfig::paper();
  c.window_frames = 40;
  EXPECT_TRUE(fails_with([&] { make_window_records(set, c); }, {"50 frames", "40"}));
  c = WindowConfig::paper();
  c.stride = 0;
  EXPECT_TRUE(fails_with([&] { make_window_records(set, c); }, {"stride"}));
  const MotionSet ok = synthetic_set({80});
  WindowSampler s(ok, WindowConfig::paper(), 1);
  EXPECT_TRUE(fails_with([&] { s.next(0); }, {"batch size"}));
}

TEST(WindowsRealData, PaperWindowsOnH36mS1Walking) {
  const std::string dir = rc::testing::data_dir() + "/h36m";
  RC_REQUIRE_PATH(dir);
  LoadOptions opt;
  opt.actions = {"walking"};
  const MotionSet set = load_h36m(dir, {1}, opt);  // 3476 / 3134 lines -> 1738 / 1567 frames
  ASSERT_EQ(set.sequences.size(), 2u);
  WindowSampler s(set, WindowConfig::paper(), 5);
  EXPECT_EQ(s.num_records(), (1738 - 75) / 10 + 1 + (1567 - 75) / 10 + 1);
  const WindowBatch b = s.next(32);
  EXPECT_EQ(b.x.shape(), (core::Shape{32, 63, 25}));
}

}  // namespace
}  // namespace rc::motion
