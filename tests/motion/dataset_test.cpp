// Tests for src/motion/dataset.cpp: file layout and missing-file lists, 50 -> 25 Hz downsampling
// (ceil(n / 2) frames, frames 0, 2, 4, ...), the used-joint channel map k = 3 j + c, errors for bad
// folders, subjects, actions and malformed files; and, on the real data, the frame counts that
// the shared data folder's README and docs/protocols.md state.
#include "motion/dataset.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "motion/temp_dir.hpp"
#include "support/paths.hpp"

namespace rc::motion {
namespace {

using rc::testing::fails_with;
using rc::testing::TempDir;

// A file of `frames` lines; value d of line f is f * 1000 + d (so every value names its place).
std::string synthetic_file(int frames, int values) {
  std::ostringstream s;
  for (int f = 0; f < frames; ++f)
    for (int d = 0; d < values; ++d) s << (f * 1000 + d) << (d + 1 < values ? "," : "\n");
  return s.str();
}

void put(const TempDir& t, const std::string& rel, const std::string& content) {
  std::filesystem::create_directories(std::filesystem::path(t.file(rel)).parent_path());
  t.write(rel, content);
}

TEST(Dataset, InfoConstants) {
  const DatasetInfo& h = dataset_info(DatasetId::h36m);
  EXPECT_EQ(h.values_per_frame, 99);
  EXPECT_EQ(h.num_joints, 32);
  EXPECT_EQ(h.channels(), 63);
  EXPECT_EQ(h.actions.size(), 15u);
  const DatasetInfo& c = dataset_info(DatasetId::cmu);
  EXPECT_EQ(c.values_per_frame, 117);
  EXPECT_EQ(c.channels(), 72);
  EXPECT_EQ(c.actions.size(), 8u);
  EXPECT_EQ(parse_dataset("cmu"), DatasetId::cmu);
  EXPECT_TRUE(fails_with([] { parse_dataset("h36", "--dataset"); }, {"--dataset", "h36", "h36m or cmu"}));
}

TEST(Dataset, Splits) {
  EXPECT_EQ(h36m_split_paper().train, (std::vector<int>{1, 6, 7, 8, 9}));
  EXPECT_EQ(h36m_split_paper().validation, (std::vector<int>{11}));
  EXPECT_EQ(h36m_split_authors().train, (std::vector<int>{1, 6, 7, 8, 9, 11}));
  EXPECT_EQ(h36m_split_authors().validation, (std::vector<int>{5}));
}

TEST(Dataset, H36mDownsamplesSelectsJointsAndListsMissing) {
  TempDir t;
  put(t, "S1/walking_1.txt", synthetic_file(7, 99));  // 7 lines -> 4 frames (0, 2, 4, 6)
  put(t, "S1/eating_2.txt", synthetic_file(2, 99));
  LoadOptions opt;
  opt.actions = {"walking", "eating"};
  const MotionSet set = load_h36m(t.path(), {1}, opt);
  ASSERT_EQ(set.sequences.size(), 2u);
  EXPECT_EQ(set.missing, (std::vector<std::string>{"S1/walking_2.txt", "S1/eating_1.txt"}));
  const MotionSequence& w = set.sequences[0];
  EXPECT_EQ(w.name, "S1/walking_1");
  EXPECT_EQ(w.action, "walking");
  EXPECT_EQ(w.subject, "S1");
  EXPECT_EQ(w.subaction, 1);
  EXPECT_EQ(w.frames, 4);
  EXPECT_EQ(w.channels, 63);
  EXPECT_EQ(set.fps, 25.0);
  const auto& used = h36m_used_joints();
  for (int64_t f = 0; f < 4; ++f)
    for (size_t j = 0; j < used.size(); ++j)
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(w.frame(f)[3 * j + c], static_cast<float>(2 * f * 1000 + 3 + 3 * used[j] + c)) << f << " " << j;
  EXPECT_EQ(set.sequences[1].frames, 1);
  EXPECT_EQ(set.total_frames(), 5);
  // 50 Hz (authors' variant): every line kept.
  opt.downsample = 1;
  EXPECT_EQ(load_h36m(t.path(), {1}, opt).sequences[0].frames, 7);
}

TEST(Dataset, H36mErrors) {
  TempDir t;
  EXPECT_TRUE(fails_with([&] { load_h36m(t.file("nope"), {1}); }, {"nope", "does not exist"}));
  EXPECT_TRUE(fails_with([&] { load_h36m(t.path(), {2}); }, {"unknown subject 2"}));
  LoadOptions opt;
  opt.actions = {"jogging"};
  EXPECT_TRUE(fails_with([&] { load_h36m(t.path(), {1}, opt); }, {"jogging", "walking"}));
  put(t, "S1/walking_1.txt", "1,2,3\n");  // 3 values, 99 expected
  opt.actions = {"walking"};
  EXPECT_TRUE(fails_with([&] { load_h36m(t.path(), {1}, opt); }, {"walking_1.txt"}));
}

TEST(Dataset, CmuListsPresentFilesAndStandardGaps) {
  TempDir t;
  put(t, "train/walking/walking_1.txt", synthetic_file(4, 117));
  put(t, "train/walking/walking_4.txt", synthetic_file(3, 117));
  put(t, "train/walking/walking_7.txt", synthetic_file(5, 117));  // beyond the standard 5: read too
  put(t, "train/walking/notes.txt", "ignored");
  LoadOptions opt;
  opt.actions = {"walking", "running"};
  const MotionSet set = load_cmu(t.path(), "train", opt);
  ASSERT_EQ(set.sequences.size(), 3u);
  EXPECT_EQ(set.sequences[0].name, "train/walking/walking_1");
  EXPECT_EQ(set.sequences[1].subaction, 4);
  EXPECT_EQ(set.sequences[2].subaction, 7);
  EXPECT_EQ(set.sequences[2].frames, 3);
  EXPECT_EQ(set.sequences[0].channels, 72);
  const auto& used = cmu_used_joints();
  EXPECT_EQ(set.sequences[1].frame(1)[3 * 5 + 2], static_cast<float>(2000 + 3 + 3 * used[5] + 2));
  EXPECT_EQ(set.missing, (std::vector<std::string>{"train/walking/walking_2.txt", "train/walking/walking_3.txt",
                                                    "train/walking/walking_5.txt", "train/running/running_1.txt",
                                                    "train/running/running_2.txt", "train/running/running_3.txt",
                                                    "train/running/running_4.txt", "train/running/running_5.txt"}));
  EXPECT_TRUE(fails_with([&] { load_cmu(t.path(), "valid"); }, {"split", "valid"}));
}

TEST(Dataset, ScatterInvertsSelect) {
  const DatasetInfo& info = dataset_info(DatasetId::cmu);
  std::vector<double> frame(117), back(117, -1.0);
  for (int d = 0; d < 117; ++d) frame[d] = d * 0.25;
  std::vector<float> ch(72);
  select_used_channels(info, frame.data(), ch.data());
  scatter_used_channels(info, ch.data(), back.data());
  for (int j : cmu_used_joints())
    for (int c = 0; c < 3; ++c) EXPECT_EQ(back[3 + 3 * j + c], frame[3 + 3 * j + c]);
  EXPECT_EQ(back[0], -1.0);  // root position untouched
}

// Real data: frame counts of the shared data folder's README (50 Hz lines; S5 in docs/protocols.md §1.4) halved and rounded up (docs/protocols.md §1).
TEST(DatasetRealData, H36mS5CountsAndMissing) {
  const std::string dir = rc::testing::data_dir() + "/h36m";
  RC_REQUIRE_PATH(dir);
  LoadOptions opt;
  opt.actions = {"walking", "waiting", "directions"};
  const MotionSet set = load_h36m(dir, {5}, opt);
  ASSERT_EQ(set.sequences.size(), 3u);
  EXPECT_EQ(set.sequences[0].frames, 1500);  // 3000 lines
  EXPECT_EQ(set.sequences[1].frames, 1261);  // 2521 lines
  EXPECT_EQ(set.sequences[2].name, "S5/directions_2");
  EXPECT_EQ(set.sequences[2].frames, 1034);  // 2067 lines
  EXPECT_EQ(set.missing, (std::vector<std::string>{"S5/waiting_1.txt", "S5/waiting_2.txt", "S5/directions_1.txt"}));
}

TEST(DatasetRealData, CmuTestSplit) {
  const std::string dir = rc::testing::data_dir() + "/cmu";
  RC_REQUIRE_PATH(dir);
  const MotionSet set = load_cmu(dir, "test");
  EXPECT_EQ(set.missing, (std::vector<std::string>{"test/basketball_signal/basketball_signal_1.txt",
                                                    "test/directing_traffic/directing_traffic_1.txt"}));
  ASSERT_EQ(set.sequences.size(), 6u);
  EXPECT_EQ(set.sequences[0].action, "basketball");
  EXPECT_EQ(set.sequences[0].frames, 289);  // 577 lines
  const MotionSet train = load_cmu(dir, "train", LoadOptions{{"directing_traffic", "washwindow"}, 2});
  EXPECT_EQ(train.sequences.size(), 2u);  // directing_traffic 1 and 4; washwindow has no training data
  EXPECT_EQ(train.missing.size(), 3u + 5u);
}

}  // namespace
}  // namespace rc::motion
