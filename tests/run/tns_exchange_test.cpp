// Weights exchange with PyTorch: an oracle bundle's initial state dict imported as a checkpoint
// predicts the bundle's eval_init.pred (computed by the PyTorch oracle), its after.* state the
// bundle's eval.pred; export -> import is exact; a state dict that does not fit is refused.
#include "run/tns_exchange.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "core/error.hpp"
#include "eval/checkpoint_predictor.hpp"
#include "io/atomic_file.hpp"
#include "io/npz.hpp"
#include "io/tns.hpp"
#include "run/checkpoint.hpp"
#include "support/bundle_equal.hpp"
#include "support/paths.hpp"

namespace rc::run {
namespace {

std::string bundle_path(const char* name) { return rc::testing::shared_dir() + "/oracle/bundles/" + name; }

// The rule of the oracle's compare_bundle.py (docs/model.md "Crosscheck"):
// max |actual - expected| <= 20 * err.NAME + 1e-6 * max |expected|.
void expect_matches_oracle(const core::Bundle& b, const std::string& name, const core::Tensor& pred_bkt) {
  const core::Tensor& want = b.f32(name);  // [B, T, K] (the reference's eval layout)
  const int64_t B = want.dim(0), T = want.dim(1), K = want.dim(2);
  ASSERT_EQ(pred_bkt.shape(), (core::Shape{B, K, T}));
  double worst = 0, scale = 0;
  for (int64_t n = 0; n < B; ++n)
    for (int64_t t = 0; t < T; ++t)
      for (int64_t k = 0; k < K; ++k) {
        const double e = want[(n * T + t) * K + k];
        worst = std::max(worst, std::abs(pred_bkt[(n * K + k) * T + t] - e));
        scale = std::max(scale, std::abs(e));
      }
  const double tol = 20.0 * b.f32_scalar("err." + name) + 1e-6 * scale;
  EXPECT_LE(worst, tol) << name << ": worst deviation " << worst << " vs tolerance " << tol;
  EXPECT_GT(scale, 0.0);
}

TEST(TnsExchange, ImportedOracleStatePredictsEvalInitPred) {
  for (const char* name : {"tiny.tns", "tiny_n4.tns"}) {
    RC_REQUIRE_PATH(bundle_path(name));
    const core::Bundle b = io::read_tns(bundle_path(name));
    // Through the file format, as `reschunk import` + `reschunk predict` would.
    const core::Bundle imported = io::decode_checkpoint(io::encode_checkpoint(import_from_bundle(b, "")), name);
    EXPECT_EQ(imported.text("kind"), "model");
    eval::CheckpointPredictor p(imported);
    expect_matches_oracle(b, "eval_init.pred", p.predict(b.f32("x"), b.f32("x").dim(2)));
    eval::CheckpointPredictor det(imported, eval::NoisePath::Deterministic);
    expect_matches_oracle(b, "eval_init.pred", det.predict(b.f32("x"), b.f32("x").dim(2)));
    // The bundle's state after its training steps.
    eval::CheckpointPredictor after(import_from_bundle(b, "", "after."));
    expect_matches_oracle(b, "eval.pred", after.predict(b.f32("x"), b.f32("x").dim(2)));
  }
}

TEST(TnsExchange, ExportImportRoundTripIsExact) {
  RC_REQUIRE_PATH(bundle_path("tiny.tns"));
  const core::Bundle b = io::read_tns(bundle_path("tiny.tns"));
  const core::Bundle a = import_from_bundle(b, "", "after.");
  const core::Bundle exported = io::parse_tns(io::format_tns(export_to_bundle(a)), "exported.tns");
  for (const auto& n : exported.names()) EXPECT_EQ(n.rfind("config.", 0), std::string::npos) << n;  // state dict only
  const core::Bundle back = import_from_bundle(exported, "");  // config from the comment lines
  EXPECT_EQ(back.text("config"), a.text("config"));
  size_t compared = 0;
  for (const auto& name : a.names()) {
    if (name.rfind("model/", 0) != 0) continue;
    ++compared;
    if (a.type(name) == core::EntryType::F32) {
      const auto& x = a.f32(name);
      const auto& y = back.f32(name);
      ASSERT_EQ(x.shape(), y.shape()) << name;
      EXPECT_EQ(std::memcmp(x.data(), y.data(), 4 * static_cast<size_t>(x.numel())), 0) << name;
      // ... and equal to the oracle's after.* values.
      EXPECT_EQ(std::memcmp(x.data(), b.f32("after." + name.substr(6)).data(), 4 * static_cast<size_t>(x.numel())), 0) << name;
    } else {
      EXPECT_EQ(a.i64(name).values(), back.i64(name).values()) << name;
    }
  }
  EXPECT_GT(compared, 100u);
}

// The same state dict through an .npz (numpy.load's format): the configuration from a config
// file (an .npz holds no comments), every entry bit for bit.
TEST(TnsExchange, NpzExportImportRoundTripIsExact) {
  RC_REQUIRE_PATH(bundle_path("tiny.tns"));
  const core::Bundle a = import_from_bundle(io::read_tns(bundle_path("tiny.tns")), "", "after.");
  const core::Bundle exported = io::parse_npz(io::format_npz(export_to_bundle(a)), "exported.npz");
  const std::string cfg = (std::filesystem::temp_directory_path() / "rc_npz_exchange_test.cfg").string();
  io::write_file_atomic(cfg, a.text("config"));
  const core::Bundle back = import_from_bundle(exported, cfg);
  std::filesystem::remove(cfg);
  EXPECT_EQ(back.text("config"), a.text("config"));
  size_t compared = 0;
  for (const auto& name : a.names()) {
    if (name.rfind("model/", 0) != 0) continue;
    ++compared;
    rc::testing::expect_entry_bits_equal(a, back, name);
  }
  EXPECT_GT(compared, 100u);
  try {
    import_from_bundle(exported, "");
    FAIL() << "an .npz without --config was imported";
  } catch (const rc::Error& e) {
    EXPECT_NE(std::string(e.what()).find("pass --config FILE"), std::string::npos) << e.what();
  }
}

TEST(TnsExchange, RefusesStateThatDoesNotFit) {
  RC_REQUIRE_PATH(bundle_path("tiny.tns"));
  core::Bundle b = io::read_tns(bundle_path("tiny.tns"));
  b.set("start_gcn.gcn.weight", core::Tensor({2, 2}));
  try {
    import_from_bundle(b, "");
    FAIL();
  } catch (const rc::Error& e) {
    EXPECT_NE(std::string(e.what()).find("start_gcn.gcn.weight"), std::string::npos) << e.what();
  }
  core::Bundle bare;
  bare.source = "bare.tns";
  bare.set("x", core::Tensor({1}));
  try {
    import_from_bundle(bare, "");
    FAIL();
  } catch (const rc::Error& e) {
    EXPECT_NE(std::string(e.what()).find("pass --config FILE"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rc::run
