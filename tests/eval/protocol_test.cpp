// Tests for src/eval/protocol.cpp: the srnn8 start frames against the check values of
// docs/protocols.md §3 and 4 (external: computed there with numpy), the window layout of each protocol,
// the record count of all-windows (docs/protocols.md §6.6) and the skipped actions of section 1.
#include "eval/protocol.hpp"

#include <gtest/gtest.h>

#include "motion/temp_dir.hpp"
#include "support/paths.hpp"

namespace rc::eval {
namespace {

using rc::testing::fails_with;

TEST(Protocol, Srnn8StartsMatchSpecCheckValues) {
  EXPECT_EQ(srnn8_starts_h36m(1500, 1261), (std::vector<int64_t>{1087, 955, 1145, 332, 660, 304, 201, 54}));
  EXPECT_EQ(srnn8_starts_cmu(289), (std::vector<int64_t>{130, 102, 47, 140, 51, 33, 171, 105}));
}

TEST(Protocol, NamesHorizonsAndPairs) {
  EXPECT_EQ(parse_protocol("all-windows"), Protocol::all_windows);
  EXPECT_EQ(parse_metric("mpjpe_mm"), Metric::mpjpe_mm);
  EXPECT_TRUE(fails_with([] { parse_protocol("srnn"); }, {"srnn", "srnn8 or all-windows"}));
  EXPECT_TRUE(fails_with([] { parse_metric("mpjpe"); }, {"mpjpe", "ref_aa"}));
  EXPECT_EQ(horizon_ms(Metric::euler), (std::vector<int>{80, 160, 320, 400, 560, 1000}));
  EXPECT_EQ(horizon_ms(Metric::ref_aa), (std::vector<int>{40, 80, 160, 320, 400, 560, 1000}));
  EXPECT_EQ(horizon_frames(Metric::mpjpe_mm), (std::vector<int>{1, 3, 7, 9, 13, 24}));
  EXPECT_NO_THROW(check_protocol_metric(Protocol::srnn8, Metric::mpjpe_mm));
  EXPECT_TRUE(fails_with([] { check_protocol_metric(Protocol::all_windows, Metric::euler); }, {"euler", "all-windows"}));
  EXPECT_TRUE(fails_with([] { check_protocol_metric(Protocol::srnn8, Metric::ref_aa); }, {"ref_aa", "srnn8"}));
}

TEST(Protocol, MissingFolderAndUnknownAction) {
  EXPECT_TRUE(fails_with([] { build_protocol(motion::DatasetId::h36m, Protocol::srnn8, "/nonexistent/dir"); },
                         {"/nonexistent/dir"}));
  rc::testing::TempDir t;
  EXPECT_TRUE(fails_with([&] { build_protocol(motion::DatasetId::cmu, Protocol::srnn8, t.path(), {"walk"}); },
                         {"walk", "basketball"}));
  // An empty folder: nothing to evaluate is an error naming the folder and the expected files,
  // not an empty table.
  EXPECT_TRUE(fails_with([&] { build_protocol(motion::DatasetId::cmu, Protocol::srnn8, t.path()); },
                         {"no evaluable action", t.path(), "test/ACTION/ACTION_1.txt", "basketball: missing"}));
  EXPECT_TRUE(fails_with([&] { build_protocol(motion::DatasetId::h36m, Protocol::srnn8, t.path()); },
                         {"no evaluable action", t.path(), "S5/ACTION_1.txt and S5/ACTION_2.txt"}));
}

class ProtocolRealData : public ::testing::Test {
 protected:
  static std::string h36m() { return rc::testing::data_dir() + "/h36m"; }
  static std::string cmu() { return rc::testing::data_dir() + "/cmu"; }
};

TEST_F(ProtocolRealData, H36mSrnn8WindowsAndSkipped) {
  RC_REQUIRE_PATH(h36m());
  const ProtocolWindows pw = build_protocol(motion::DatasetId::h36m, Protocol::srnn8, h36m(), {"walking", "waiting", "directions"});
  ASSERT_EQ(pw.actions.size(), 1u);
  const ActionWindows& a = pw.actions[0];
  ASSERT_EQ(a.windows.size(), 8u);
  EXPECT_EQ(a.sequences[0].frames, 1500);
  EXPECT_EQ(a.sequences[1].frames, 1261);
  const EvalWindow& w1 = a.windows[1];  // second draw: subaction 2, start 955
  EXPECT_EQ(w1.sequence, 1);
  EXPECT_EQ(w1.start, 955);
  EXPECT_EQ(w1.observed.at(w1.observed.count - 1), 955 + 49);  // last observed frame s + 49
  EXPECT_EQ(w1.future.at(0), 955 + 50);
  EXPECT_EQ(w1.future.count, 25);
  EXPECT_EQ(w1.euler_mask.count, 100);
  ASSERT_EQ(pw.skipped.size(), 2u);
  EXPECT_EQ(pw.skipped[0].action, "directions");  // dataset order
  EXPECT_EQ(pw.skipped[0].reason, "missing S5/directions_1.txt");
  EXPECT_EQ(pw.skipped[1].reason, "missing S5/waiting_1.txt S5/waiting_2.txt");
}

TEST_F(ProtocolRealData, H36mSkipsExactlyTheFourSpecActions) {
  RC_REQUIRE_PATH(h36m());
  // all-windows needs both subactions too (docs/protocols.md §1); reading every S5 file once.
  const ProtocolWindows pw = build_protocol(motion::DatasetId::h36m, Protocol::all_windows, h36m());
  std::vector<std::string> skipped;
  for (const auto& s : pw.skipped) skipped.push_back(s.action);
  EXPECT_EQ(skipped, (std::vector<std::string>{"discussion", "directions", "sittingdown", "waiting"}));
  ASSERT_EQ(pw.actions.size(), 11u);
  EXPECT_EQ(pw.actions[0].action, "walking");
  EXPECT_EQ(pw.actions[0].windows.size(), 5225u);  // (3000 - 148) + (2521 - 148), docs/protocols.md §6.6
  const EvalWindow& w = pw.actions[0].windows[7];
  EXPECT_EQ(w.observed.step, 2);
  EXPECT_EQ(w.observed.at(24), w.start + 48);
  EXPECT_EQ(w.future.at(0), w.start + 50);
  EXPECT_EQ(w.future.at(24), w.start + 98);
}

TEST_F(ProtocolRealData, CmuSrnn8) {
  RC_REQUIRE_PATH(cmu());
  const ProtocolWindows pw = build_protocol(motion::DatasetId::cmu, Protocol::srnn8, cmu());
  ASSERT_EQ(pw.skipped.size(), 2u);
  EXPECT_EQ(pw.skipped[0].action, "basketball_signal");
  EXPECT_EQ(pw.skipped[1].action, "directing_traffic");
  ASSERT_EQ(pw.actions.size(), 6u);
  EXPECT_EQ(pw.actions[0].sequences[0].frames, 289);
  EXPECT_EQ(pw.actions[0].windows[0].start, 130);
  EXPECT_EQ(pw.actions[0].windows[0].euler_mask.count, 75);
  EXPECT_EQ(pw.actions[0].windows[0].euler_mask.first, 130);
}

}  // namespace
}  // namespace rc::eval
