// The model against the PyTorch oracle: every quantity of the shipped oracle bundles and of the
// small bundles in tests/golden (made with the oracle's make_bundle.py, in the shared oracle
// folder, not in this repository; the command is in each file's '#' header) must pass the oracle's
// own rule (20 x float32-vs-float64 deviation + 1e-6 relative; exact labels; compare_bundle.py's
// Adam allowances for after.*).
#include "crosscheck/crosscheck.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "io/tns.hpp"
#include "nn/gc_block.hpp"
#include "support/paths.hpp"

namespace rc::crosscheck {
namespace {

void expect_bundle_passes(const std::string& path, nn::LayerPath layers = nn::LayerPath::Fused) {
  const core::Bundle b = io::read_tns(path);
  const CrosscheckReport rep = compare_bundle_results(b, compute_bundle_results(b, layers));
  int shown = 0;
  for (const CrosscheckLine& l : rep.lines)
    if (!l.ok && shown++ < 10) ADD_FAILURE() << l.name << ": max_abs " << l.max_abs << " > tol " << l.tol << "  " << l.note;
  EXPECT_TRUE(rep.pass()) << path << ": " << rep.summary;
  EXPECT_GT(rep.lines.size(), 300u) << "the bundle should hold every fwd/grad/after/eval quantity";
}

class OracleBundle : public ::testing::TestWithParam<const char*> {};

TEST_P(OracleBundle, PassesTheOracleRule) {
  const std::string path = rc::testing::shared_dir() + "/oracle/bundles/" + GetParam();
  RC_REQUIRE_PATH(path);
  expect_bundle_passes(path);
}
INSTANTIATE_TEST_SUITE_P(Shipped, OracleBundle, ::testing::Values("tiny.tns", "tiny_n4.tns", "small.tns"));

class GoldenBundle : public ::testing::TestWithParam<const char*> {};

TEST_P(GoldenBundle, PassesTheOracleRule) {
  const std::string path = rc::testing::golden_dir() + "/" + GetParam();
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " (committed golden bundle) is missing";
  expect_bundle_passes(path);
}
INSTANTIATE_TEST_SUITE_P(Committed, GoldenBundle,
                         ::testing::Values("j2_t6_n6.tns", "j3_t8_n3.tns", "j3_t14_n7.tns", "j4_t9_n1.tns",
                                           "j5_t9_n4.tns", "j5_t11_n2_odd.tns",
                                           // 21 joints, x/y cut from H3.6M S1/walking_1.txt
                                           "h36m_real_j21_t6_n2.tns"));

TEST(Crosscheck, CompositeGcLayersPassToo) {
  const std::string path = rc::testing::shared_dir() + "/oracle/bundles/tiny.tns";
  RC_REQUIRE_PATH(path);
  expect_bundle_passes(path, nn::LayerPath::Composite);
}

// Further bundles (e.g. larger ones made with make_bundle.py) from a folder, if given.
TEST(Crosscheck, ExtraBundlesFromEnvironment) {
  const std::string dir = rc::testing::env_or("RESCHUNK_EXTRA_BUNDLES", "");
  if (dir.empty()) GTEST_SKIP() << "set RESCHUNK_EXTRA_BUNDLES to a folder of oracle bundles to check them";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".tns") {
      SCOPED_TRACE(e.path().string());
      expect_bundle_passes(e.path().string());
      ++n;
    }
  EXPECT_GT(n, 0) << "no .tns files in " << dir;
}

TEST(Crosscheck, ADeviationIsReported) {
  const std::string path = rc::testing::golden_dir() + "/j2_t6_n6.tns";
  ASSERT_TRUE(std::filesystem::exists(path));
  const core::Bundle b = io::read_tns(path);
  core::Bundle res = compute_bundle_results(b);
  core::Tensor p = b.f32("fwd.pred_1");
  p[3] += 1e-3f;  // far above 20 x err + 1e-6 max
  res.set("fwd.pred_1", p);
  core::IntTensor lab = b.i64("fwd.labels");
  for (int64_t& v : lab.values()) v = 1 - v;  // swapped group numbers: still the same partition
  res.set("fwd.labels", lab);
  const CrosscheckReport rep = compare_bundle_results(b, res);
  EXPECT_FALSE(rep.pass());
  EXPECT_EQ(rep.failed, 1);
  for (const CrosscheckLine& l : rep.lines) {
    if (l.name == "fwd.pred_1") {
      EXPECT_FALSE(l.ok);
    }
    if (l.name == "fwd.labels") {
      EXPECT_TRUE(l.ok) << l.note;
    }
  }
}

}  // namespace
}  // namespace rc::crosscheck
