// BatchNorm folded into the blob (version 2, flag kFlagBnFolded; docs/blob_format.md):
//  * the writer stores scale = weight / sqrt(running_var + eps) and shift = bias - running_mean *
//    scale, computed here again in double from the model's state and rounded once;
//  * folded blobs are a quarter smaller, and refuse what cannot be folded;
//  * malformed version-2 headers are refused with the code and a detail naming the field;
//    a version-2 header without the flag reads as version 1 does, with the same bits;
//  * opt-in (RESCHUNK_FOLD_CHECKPOINT=a trained checkpoint, RESCHUNK_DATA): the folding's cost on
//    real test windows of the checkpoint's dataset (printed as `[fold]` lines for the docs).
// The equivalence with the oracle and the full model on every bundle is equivalence_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "deploy/blob_writer.hpp"
#include "eval/evaluator.hpp"
#include "eval/protocol.hpp"
#include "infer/blob_format.hpp"
#include "infer/blob_view.hpp"
#include "infer/checksum.hpp"
#include "infer/reschunk_infer.h"
#include "infer_test_util.hpp"
#include "io/checkpoint_file.hpp"
#include "io/tns.hpp"
#include "motion/dataset.hpp"
#include "nn/batch_norm.hpp"
#include "run/checkpoint.hpp"
#include "support/golden_state.hpp"
#include "support/paths.hpp"

namespace rc::infer {
namespace {

using deploy::BatchNormStorage;
using testing::Aligned;

using Golden = rc::testing::GoldenState;  // the golden bundle's trained state

uint32_t f32_bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

TEST(FoldedBlob, WriterFoldsInDoubleAndRoundsOnce) {
  Golden g;
  const std::vector<unsigned char> bytes = deploy::make_blob(g.cfg, g.state, BatchNormStorage::fold);
  Aligned a(bytes);
  BlobView v;
  ASSERT_EQ(parse_blob(a.data(), a.bytes, &v), RC_OK);
  EXPECT_EQ(v.version, 2u);
  EXPECT_TRUE(v.folded());
  const TrunkLayout n = v.layout();
  const double eps = nn::decimal_of(g.cfg.bn_eps);
  int checked = 0;
  for (uint32_t layer = 0; layer + 1 < layer_count(n); ++layer) {
    const core::Tensor& w = g.state.f32(deploy::blob_tensor_name(n, layer, kBnWeight));
    const core::Tensor& b = g.state.f32(deploy::blob_tensor_name(n, layer, kBnBias));
    const core::Tensor& mean = g.state.f32(deploy::blob_tensor_name(n, layer, kBnMean));
    const core::Tensor& var = g.state.f32(deploy::blob_tensor_name(n, layer, kBnVar));
    ASSERT_EQ(v.tensor_dim(layer, kBnScale, 0), uint32_t(w.numel()));
    const unsigned char* sc = a.data() + v.tensor_offset(layer, kBnScale);
    const unsigned char* sh = a.data() + v.tensor_offset(layer, kBnShift);
    for (int64_t c = 0; c < w.numel(); ++c) {
      const double s = double(w[c]) / std::sqrt(double(var[c]) + eps);
      const double t = double(b[c]) - double(mean[c]) * s;
      ASSERT_EQ(load_u32(sc + 4 * c), f32_bits(float(s))) << deploy::blob_tensor_name(n, layer, kBnScale, true) << "[" << c << "]";
      ASSERT_EQ(load_u32(sh + 4 * c), f32_bits(float(t))) << deploy::blob_tensor_name(n, layer, kBnShift, true) << "[" << c << "]";
      ++checked;
    }
    // The GraphConv tensors are the state's own bits (stored little-endian on every host).
    const core::Tensor& gw = g.state.f32(deploy::blob_tensor_name(n, layer, kWeight));
    const unsigned char* wb = a.data() + v.tensor_offset(layer, kWeight);
    for (int64_t i = 0; i < gw.numel(); ++i)
      ASSERT_EQ(load_u32(wb + 4 * i), f32_bits(gw[i])) << deploy::blob_tensor_name(n, layer, kWeight, true) << "[" << i << "]";
  }
  EXPECT_GT(checked, 0);
  // The trained golden state has running statistics away from the initial (0, 1).
  EXPECT_NE(g.state.f32(deploy::blob_tensor_name(n, 1, kBnMean))[0], 0.0f);
  EXPECT_EQ(deploy::blob_tensor_name(n, 0, kBnShift, true), "start_gcn.bn1d.shift");
  EXPECT_EQ(deploy::blob_tensor_name(n, decoder_layer(n, 2, 1), kBnScale, true), "end_gcn_1.2.bn2.scale");
}

TEST(FoldedBlob, StoresTwoTensorsPerBatchNormInsteadOfFour) {
  Golden g;
  const std::vector<unsigned char> kept = deploy::make_blob(g.cfg, g.state, BatchNormStorage::keep);
  const std::vector<unsigned char> folded = deploy::make_blob(g.cfg, g.state, BatchNormStorage::fold);
  Aligned k(kept), f(folded);
  BlobView vk, vf;
  ASSERT_EQ(parse_blob(k.data(), k.bytes, &vk), RC_OK);
  ASSERT_EQ(parse_blob(f.data(), f.bytes, &vf), RC_OK);
  EXPECT_EQ(vk.version, 1u);
  EXPECT_FALSE(vk.folded());
  EXPECT_EQ(load_u32(f.data() + hdr::n_tensors), 5u * (6u * 3u + 7u) + 3u);
  // Two [K F] tensors fewer per normalised layer (each padded to 16 bytes), and 2 directory
  // entries fewer per layer (the directory starts at align16(80 + 4 x 3 chunks) = 96).
  auto align16 = [](uint64_t b) { return (b + 15) / 16 * 16; };
  const uint64_t K = uint64_t(g.cfg.nodes()), F = uint64_t(g.cfg.hidden), layers = layer_count(vk.layout()) - 1;
  const uint64_t dir_saved = align16(96 + 24 * tensor_count(vk.layout())) - align16(96 + 24 * tensor_count(vk.layout(), true));
  EXPECT_EQ(uint64_t(kept.size() - folded.size()), layers * 2 * align16(4 * K * F) + dir_saved);
}

TEST(FoldedBlob, RefusesWhatCannotBeFolded) {
  Golden g;
  core::Bundle st = g.state;
  core::Tensor var = st.f32("gc_block_2.1.bn2.running_var");
  var[3] = -1.0f;  // a running variance below -eps: no square root
  st.set("gc_block_2.1.bn2.running_var", var);
  try {
    (void)deploy::make_blob(g.cfg, st, BatchNormStorage::fold);
    ADD_FAILURE() << "folded a negative variance";
  } catch (const rc::Error& e) {
    EXPECT_NE(std::string(e.what()).find("state.tns: state entry 'gc_block_2.1.bn2.running_var' has running_var + eps <= 0 at 3"),
              std::string::npos)
        << e.what();
  }
  // Missing entries are named as for unfolded blobs.
  core::Bundle partial;
  partial.source = "partial.tns";
  for (const std::string& name : g.state.names())
    if (name != "end_gcn_1.1.bn1.bias" && g.state.has_f32(name)) partial.set(name, g.state.f32(name));
  try {
    (void)deploy::make_blob(g.cfg, partial, BatchNormStorage::fold);
    ADD_FAILURE() << "a missing BatchNorm bias was folded";
  } catch (const rc::Error& e) {
    EXPECT_NE(std::string(e.what()).find("partial.tns: state entry 'end_gcn_1.1.bn1.bias' is missing"), std::string::npos)
        << e.what();
  }
}

// A changed header word, resealed so the checks behind the checksum are reached.
struct Resealed {
  Aligned a;
  explicit Resealed(const std::vector<unsigned char>& blob) : a(blob) {}
  Resealed& set_u32(size_t offset, uint32_t value) {
    store_u32(a.data() + offset, value);
    store_u64(a.data() + a.bytes - kTrailerBytes, blob_checksum(a.data(), a.bytes - kTrailerBytes));
    return *this;
  }
  int code(std::string* detail = nullptr) {
    BlobView v;
    const char* d = nullptr;
    const int c = parse_blob(a.data(), a.bytes, &v, &d);
    if (detail) *detail = d ? d : "";
    rc_info info{};
    EXPECT_EQ(rc_blob_info(a.data(), a.bytes, &info), c) << "parse_blob and rc_blob_info disagree";
    return c;
  }
};

TEST(FoldedBlob, MalformedVersion2HeadersAreRefusedNamingTheField) {
  Golden g;
  const TrunkLayout golden{uint32_t(g.cfg.n_chunks), uint32_t(g.cfg.stack_blocks)};
  const std::vector<unsigned char> folded = deploy::make_blob(g.cfg, g.state, BatchNormStorage::fold);
  const std::vector<unsigned char> kept = deploy::make_blob(g.cfg, g.state, BatchNormStorage::keep);
  const uint32_t flags = load_u32(folded.data() + hdr::flags);
  ASSERT_NE(flags & kFlagBnFolded, 0u);
  struct Bad {
    const std::vector<unsigned char>* blob;
    size_t offset;
    uint32_t value;
    int code;
    const char* detail;
  };
  const Bad cases[] = {
      {&folded, hdr::version, 1, RC_ERR_MALFORMED, "a version-1 blob may set bits 0-1 only"},
      {&folded, hdr::version, 3, RC_ERR_VERSION, "neither 1 nor 2"},
      {&folded, hdr::version, 0, RC_ERR_VERSION, "neither 1 nor 2"},
      {&folded, hdr::flags, flags | 8u, RC_ERR_MALFORMED, "bits above 2 are set"},
      {&folded, hdr::flags, flags & ~kFlagBnFolded, RC_ERR_MALFORMED, "tensor count (offset 52) is not the layer table's (7 per layer"},
      {&folded, hdr::n_tensors, tensor_count(golden), RC_ERR_MALFORMED, "for a folded blob (5 per layer"},
      {&kept, hdr::flags, load_u32(kept.data() + hdr::flags) | kFlagBnFolded, RC_ERR_MALFORMED, "a version-1 blob may set bits 0-1 only"},
      {&folded, hdr::data_offset, load_u32(folded.data() + hdr::data_offset) + 16, RC_ERR_MALFORMED, "data offset (offset 76)"},
  };
  for (const Bad& b : cases) {
    Resealed r(*b.blob);
    r.set_u32(b.offset, b.value);
    std::string detail;
    EXPECT_EQ(r.code(&detail), b.code) << "offset " << b.offset << " = " << b.value;
    EXPECT_NE(detail.find(b.detail), std::string::npos) << "offset " << b.offset << ": " << detail;
  }
  // The folded flag with a version-2 header but the unfolded directory: the count is refused first;
  // with the count fixed too, the directory's roles and offsets no longer fit.
  {
    Resealed r(kept);
    r.set_u32(hdr::version, 2).set_u32(hdr::flags, load_u32(kept.data() + hdr::flags) | kFlagBnFolded);
    EXPECT_EQ(r.code(), RC_ERR_MALFORMED);
    r.set_u32(hdr::n_tensors, tensor_count(golden, true));
    std::string detail;
    EXPECT_EQ(r.code(&detail), RC_ERR_MALFORMED);
    EXPECT_FALSE(detail.empty());
  }
  // A folded blob whose directory entry says role 5 where role 3 (scale) belongs.
  {
    Resealed r(folded);
    const uint32_t dir = load_u32(folded.data() + hdr::dir_offset);
    r.set_u32(dir + kDirEntryBytes * tensor_index(2, kBnScale, true) + 4, kBnMean);
    std::string detail;
    EXPECT_EQ(r.code(&detail), RC_ERR_MALFORMED);
    EXPECT_NE(detail.find("layer or role is not the canonical order's"), std::string::npos) << detail;
  }
  // `reschunk inspect`'s summary names the file, the problem and the field.
  Resealed r(folded);
  r.set_u32(hdr::version, 1);
  try {
    (void)deploy::describe_blob(std::vector<unsigned char>(r.a.data(), r.a.data() + r.a.bytes), "m.rcb");
    ADD_FAILURE() << "describe_blob accepted a folded version-1 blob";
  } catch (const rc::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "m.rcb: malformed blob: inconsistent configuration or tensor directory: flags (offset 48): a version-1 blob "
              "may set bits 0-1 only (bit 2, BatchNorm folded, needs version 2)");
  }
}

TEST(FoldedBlob, EveryTruncationAndFlippedWordIsRefused) {
  Golden g;
  const std::vector<unsigned char> folded = deploy::make_blob(g.cfg, g.state, BatchNormStorage::fold);
  for (size_t len = 0; len < folded.size(); ++len) {
    Aligned a(std::vector<unsigned char>(folded.begin(), folded.begin() + long(len)));
    rc_info info{};
    ASSERT_EQ(rc_blob_info(a.data(), len, &info), RC_ERR_TRUNCATED) << len;
  }
  for (size_t at = 24; at + 8 < folded.size(); at += 4) {  // after the size field
    std::vector<unsigned char> bad = folded;
    bad[at] ^= 0x10;
    Aligned a(bad);
    rc_info info{};
    ASSERT_EQ(rc_blob_info(a.data(), a.bytes, &info), RC_ERR_CHECKSUM) << at;
  }
}

// A version-2 header without the folded flag has the version-1 layout: the same prediction bits.
TEST(FoldedBlob, Version2WithoutTheFlagReadsLikeVersion1) {
  Golden g;
  const std::vector<unsigned char> kept = deploy::make_blob(g.cfg, g.state, BatchNormStorage::keep);
  Resealed r(kept);
  r.set_u32(hdr::version, 2);
  ASSERT_EQ(r.code(), RC_OK);
  const core::Tensor& x = g.bundle.f32("x");
  const int batch = int(x.dim(0));
  const std::vector<float> y1 = testing::core_predict(kept, x.data(), batch);
  const std::vector<float> y2 =
      testing::core_predict(std::vector<unsigned char>(r.a.data(), r.a.data() + r.a.bytes), x.data(), batch);
  ASSERT_FALSE(y1.empty());
  EXPECT_EQ(y1, y2);
}

// Opt-in: the folding's cost on the real test windows (srnn8) of a trained checkpoint.
//   RESCHUNK_FOLD_CHECKPOINT=run/best.ckpt RESCHUNK_DATA=... build/reschunk_tests --gtest_filter='FoldedBlob.TrainedCheckpoint*'
class CorePairPredictor : public eval::Predictor {
 public:
  CorePairPredictor(model::ResChunk& m, bool return_folded) : m_(m), return_folded_(return_folded) {
    core::Bundle state;
    state.source = "checkpoint";
    m.save_state(state);
    kept_ = deploy::make_blob(m.config(), state, BatchNormStorage::keep);
    folded_ = deploy::make_blob(m.config(), state, BatchNormStorage::fold);
  }
  std::string name() const override { return return_folded_ ? "core, BatchNorm folded" : "core, BatchNorm kept"; }
  int64_t observed_frames() const override { return m_.config().t_in; }
  int64_t preferred_batch() const override { return 64; }
  core::Tensor predict(const core::Tensor& observed, int64_t n_future) override {
    const int batch = int(observed.dim(0));
    const std::vector<float> yk = testing::core_predict(kept_, observed.data(), batch);
    const std::vector<float> yf = testing::core_predict(folded_, observed.data(), batch);
    EXPECT_FALSE(yk.empty() || yf.empty());
    const core::Tensor full = m_.predict(observed);
    EXPECT_EQ(std::memcmp(full.data(), yk.data(), yk.size() * 4), 0) << "the version-1 blob is not the model's bits";
    for (size_t i = 0; i < yk.size(); ++i) {
      const double d = std::fabs(double(yf[i]) - double(yk[i]));
      max_abs = std::max(max_abs, d);
      max_ref = std::max(max_ref, std::fabs(double(yk[i])));
      max_rel = std::max(max_rel, d / std::max(std::fabs(double(yk[i])), 1e-3));
      sum_sq += d * d;
    }
    values += yk.size();
    windows += batch;
    const int64_t K = observed.dim(1), T = m_.config().t_out;
    core::Tensor out({int64_t(batch), K, n_future});
    const std::vector<float>& y = return_folded_ ? yf : yk;
    for (int64_t bk = 0; bk < batch * K; ++bk)
      for (int64_t t = 0; t < n_future; ++t) out[bk * n_future + t] = y[size_t(bk * T + t)];
    return out;
  }
  double max_abs = 0, max_ref = 0, max_rel = 0, sum_sq = 0;
  size_t values = 0;
  int64_t windows = 0;

 private:
  model::ResChunk& m_;
  bool return_folded_;
  std::vector<unsigned char> kept_, folded_;
};

TEST(FoldedBlob, TrainedCheckpointOnRealWindows) {
  const std::string ckpt = rc::testing::env_or("RESCHUNK_FOLD_CHECKPOINT", "");
  if (ckpt.empty()) GTEST_SKIP() << "opt-in: set RESCHUNK_FOLD_CHECKPOINT to a trained checkpoint";
  const std::unique_ptr<model::ResChunk> m = run::load_model(io::read_checkpoint_file(ckpt));
  const bool cmu = m->config().num_joints == 24;
  const motion::DatasetId dataset = cmu ? motion::DatasetId::cmu : motion::DatasetId::h36m;
  const std::string dir = rc::testing::data_dir() + (cmu ? "/cmu" : "/h36m");
  RC_REQUIRE_PATH(dir);
  const eval::ProtocolWindows pw = eval::build_protocol(dataset, eval::Protocol::srnn8, dir);
  double avg[2][6] = {};
  for (int folded = 0; folded < 2; ++folded) {
    CorePairPredictor p(*m, folded == 1);
    const eval::EvalResult r = eval::evaluate_windows(pw, eval::Metric::mpjpe_mm, p);
    for (size_t h = 0; h < r.average.size() && h < 6; ++h) avg[folded][h] = r.average[h];
    if (folded == 0) continue;
    std::printf("[fold] %s, %lld srnn8 windows, %zu predicted values: max |folded - kept| %.3g, max |kept| %.3g "
                "(ratio %.3g), max |folded - kept| / max(|kept|, 1e-3) %.3g, rms %.3g\n",
                cmu ? "CMU" : "H3.6M", static_cast<long long>(p.windows), p.values, p.max_abs, p.max_ref,
                p.max_abs / p.max_ref, p.max_rel, std::sqrt(p.sum_sq / double(p.values)));
    std::printf("[fold] mpjpe_mm average at 80/160/320/400/560/1000 ms, kept vs folded:");
    for (size_t h = 0; h < r.average.size() && h < 6; ++h) std::printf(" %.6f/%.6f", avg[0][h], avg[1][h]);
    std::printf("\n");
    // The oracle's tolerance for the paper configurations against torch (20 x float32 error +
    // 1e-6 x max; docs/inference.md, data_tools/check_torch_to_blob.py): 2.8e-4 CMU, 1.9e-4 H3.6M.
    EXPECT_LE(p.max_abs, cmu ? 2.8e-4 : 1.9e-4)
        << "folding moves the prediction more than the oracle rule allows float32 rounding to";
  }
}

}  // namespace
}  // namespace rc::infer
