// BlobPredictor (eval/blob_predictor.hpp): a weights blob run by the inference core through its
// C API must predict what the checkpoint of the same model predicts, within the oracle's rule
// (20 x err.eval.pred + 1e-6 x max, docs/inference.md "Equivalence"; the same rule holds for a
// blob whose BatchNorm arithmetic rounds differently). Checked for every golden bundle's trained
// state, through files, as `reschunk eval --model M.rcb` loads them; plus the --model factory and
// every refusal: a file of neither format, a corrupted / truncated / future-version blob, a
// joint count that does not fit the dataset, wrong input shapes, NaN input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "eval/blob_predictor.hpp"
#include "eval/checkpoint_predictor.hpp"
#include "eval/predictor_factory.hpp"
#include "infer/infer_test_util.hpp"
#include "io/checkpoint_file.hpp"
#include "io/tns.hpp"
#include "model/resources.hpp"
#include "motion/temp_dir.hpp"
#include "run/checkpoint.hpp"
#include "run/run_config.hpp"
#include "support/paths.hpp"

namespace rc::eval {
namespace {

using rc::testing::TempDir;

// A golden bundle's trained (after.) state written as a checkpoint and as a blob.
struct ModelFiles {
  std::string ckpt, blob;
  core::Tensor x, expected;  // bundle input [B, K, T] and its eval.pred as [B, K, T]
  double err = 0.0;
};

ModelFiles write_model_files(const std::string& bundle_path, const TempDir& dir, const std::string& stem) {
  const core::Bundle b = io::read_tns(bundle_path);
  infer::testing::BundleModel bm(b, "after.");
  run::RunConfig cfg = run::default_run_config("h36m");
  cfg.model = bm.cfg;
  core::Bundle f;
  run::put_model(f, cfg, bm.model, run::kKindModel);
  ModelFiles m;
  m.ckpt = dir.file(stem + ".ckpt");
  io::write_checkpoint_file(m.ckpt, f);
  m.blob = dir.file(stem + ".rcb");
  std::ofstream(m.blob, std::ios::binary).write(reinterpret_cast<const char*>(bm.blob.data()), std::streamsize(bm.blob.size()));
  m.x = b.f32("x");
  m.expected = core::transpose_last_two(b.f32("eval.pred"));  // [B, T, K] -> [B, K, T]
  m.err = b.has_f32("err.eval.pred") ? double(b.f32_scalar("err.eval.pred")) : 0.0;
  return m;
}

std::vector<std::string> golden_bundles() {
  std::vector<std::string> v;
  for (const auto& e : std::filesystem::directory_iterator(rc::testing::golden_dir()))
    if (e.path().extension() == ".tns") v.push_back(e.path().string());
  std::sort(v.begin(), v.end());
  return v;
}

TEST(BlobPredictor, PredictsWhatTheCheckpointPredictsForEveryGoldenBundle) {
  TempDir dir;
  int n = 0;
  for (const std::string& path : golden_bundles()) {
    SCOPED_TRACE(path);
    std::string stem = "m";  // appended: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string
    stem += std::to_string(n++);
    const ModelFiles m = write_model_files(path, dir, stem);
    BlobPredictor blob(m.blob);
    CheckpointPredictor ckpt(io::read_checkpoint_file(m.ckpt), NoisePath::Deterministic);
    CheckpointPredictor reference(io::read_checkpoint_file(m.ckpt), NoisePath::SeededGumbel);
    ASSERT_EQ(blob.observed_frames(), ckpt.observed_frames());
    const int64_t t_out = ckpt.config().t_out;
    const core::Tensor yb = blob.predict(m.x, t_out);
    ASSERT_EQ(yb.shape(), m.expected.shape());
    EXPECT_TRUE(infer::testing::within_oracle_rule(yb.data(), ckpt.predict(m.x, t_out), m.err)) << "blob vs checkpoint (deterministic path)";
    EXPECT_TRUE(infer::testing::within_oracle_rule(yb.data(), reference.predict(m.x, t_out), m.err)) << "blob vs checkpoint (reference path)";
    EXPECT_TRUE(infer::testing::within_oracle_rule(yb.data(), m.expected, m.err)) << "blob vs the oracle's eval.pred";
    // Fewer frames are the first ones of the full prediction.
    const core::Tensor y3 = blob.predict(m.x, 3);
    ASSERT_EQ(y3.shape(), (core::Shape{m.x.dim(0), m.x.dim(1), 3}));
    for (int64_t i = 0; i < y3.numel(); ++i) EXPECT_EQ(y3[i], yb[(i / 3) * t_out + i % 3]);
    EXPECT_NE(blob.name().find("inference core"), std::string::npos) << blob.name();
    EXPECT_GE(blob.version(), 1u);
    EXPECT_NE(blob.name().find("weights blob version " + std::to_string(blob.version())), std::string::npos) << blob.name();
  }
  EXPECT_GE(n, 7);
}

TEST(BlobPredictor, TheModelFactoryRunsABlobAndChecksItsJointsAgainstTheDataset) {
  TempDir dir;
  const ModelFiles m = write_model_files(rc::testing::golden_dir() + "/h36m_real_j21_t6_n2.tns", dir, "h36m");
  auto p = make_predictor(m.blob, motion::DatasetId::h36m);
  EXPECT_NE(p->name().find("inference core (rc_predict"), std::string::npos) << p->name();
  EXPECT_NE(p->name().find(m.blob), std::string::npos) << p->name();
  EXPECT_TRUE(infer::testing::within_oracle_rule(p->predict(m.x, 6).data(), m.expected, m.err));
  auto d = make_predictor(m.blob + ":deterministic", motion::DatasetId::h36m);  // accepted: the core is always trunk-only
  EXPECT_NE(d->name().find("inference core"), std::string::npos);
  EXPECT_TRUE(rc::testing::fails_with([&] { make_predictor(m.blob, motion::DatasetId::cmu); },
                                      {m.blob, "has 21 joints but cmu has 24", "--dataset h36m"}));
}

TEST(BlobPredictor, RefusesFilesThatAreNotValidBlobs) {
  TempDir dir;
  const ModelFiles m = write_model_files(rc::testing::golden_dir() + "/j3_t8_n3.tns", dir, "small");
  const std::string bytes = rc::testing::read_all(m.blob);

  const std::string text = dir.write("notes.rcb", "hello, not a model\n");
  EXPECT_TRUE(rc::testing::fails_with([&] { make_predictor(text, motion::DatasetId::h36m); },
                                      {text, "neither a checkpoint", "nor a weights blob"}));
  EXPECT_TRUE(rc::testing::fails_with([&] { BlobPredictor p(text); }, {text, "not a ResChunk weights blob"}));
  EXPECT_TRUE(rc::testing::fails_with([&] { BlobPredictor p(dir.file("absent.rcb")); }, {"absent.rcb"}));
  EXPECT_TRUE(rc::testing::fails_with([&] { BlobPredictor p(dir.path()); }, {"folder"}));

  std::string flipped = bytes;
  flipped[bytes.size() / 2] = static_cast<char>(flipped[bytes.size() / 2] ^ 0x10);
  const std::string corrupt = dir.write("corrupt.rcb", flipped);
  EXPECT_TRUE(rc::testing::fails_with([&] { make_predictor(corrupt, motion::DatasetId::h36m); },
                                      {corrupt, "fails validation", "checksum"}));
  const std::string cut = dir.write("cut.rcb", bytes.substr(0, bytes.size() - 100));
  EXPECT_TRUE(rc::testing::fails_with([&] { BlobPredictor p(cut); }, {cut, "fails validation", "error 3"}));
  std::string future = bytes;
  future[8] = 99;  // version field (the checksum then fails too; the version is checked first)
  const std::string v99 = dir.write("v99.rcb", future);
  EXPECT_TRUE(rc::testing::fails_with([&] { BlobPredictor p(v99); }, {v99, "fails validation", "blob version 99"}));
}

TEST(BlobPredictor, RefusesWrongShapesAndNonFiniteInput) {
  TempDir dir;
  const ModelFiles m = write_model_files(rc::testing::golden_dir() + "/j3_t8_n3.tns", dir, "small");
  BlobPredictor p(m.blob);
  const int64_t K = p.info().nodes, T = p.info().t_in;
  EXPECT_TRUE(rc::testing::fails_with([&] { p.predict(core::Tensor({2, K + 3, T}), 1); }, {"the model reads", "got [2,"}));
  EXPECT_TRUE(rc::testing::fails_with([&] { p.predict(core::Tensor({2, K, T}), p.info().t_out + 1); }, {"frames", "were asked for"}));
  core::Tensor bad({1, K, T}, 0.1f);
  bad[5] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(rc::testing::fails_with([&] { p.predict(bad, 1); }, {"refused the prediction"}));
}

// The memory limit (model/resources.hpp, --memory-limit) applies to a blob too: the blob, the
// arena rc_arena_bytes() asks for and the output are held at once.
TEST(BlobPredictor, ArenaAboveTheMemoryLimitIsRefused) {
  struct LimitGuard {
    uint64_t old = model::memory_limit();
    ~LimitGuard() { model::set_memory_limit(old); }
  } guard;
  TempDir dir;
  const ModelFiles m = write_model_files(rc::testing::golden_dir() + "/j3_t8_n3.tns", dir, "small");
  const std::string bytes = rc::testing::read_all(m.blob);
  std::vector<uint64_t> words(bytes.size() / 8 + 3);
  unsigned char* blob = reinterpret_cast<unsigned char*>(words.data());
  blob += (16 - reinterpret_cast<uintptr_t>(blob) % 16) % 16;  // RC_BLOB_ALIGN on every target
  std::memcpy(blob, bytes.data(), bytes.size());
  rc_info info{};
  ASSERT_EQ(rc_blob_info(blob, bytes.size(), &info), RC_OK);
  auto need = [&](int batch) {
    return uint64_t(bytes.size()) + rc_arena_bytes(blob, bytes.size(), batch) + 4ull * info.nodes * info.t_out * batch;
  };
  ASSERT_GT(need(8), need(1));

  model::set_memory_limit(need(1) - 1);  // one byte short for a single window: refused at load
  EXPECT_TRUE(rc::testing::fails_with([&] { BlobPredictor p(m.blob); },
                                      {"small.rcb", "the inference core needs", "for a batch of 1", "more than the memory limit", "--memory-limit"}));
  model::set_memory_limit(need(1));  // exactly enough for one window, not for eight
  BlobPredictor p(m.blob);
  const int64_t K = info.nodes, T = info.t_in;
  EXPECT_NO_THROW(p.predict(core::Tensor({1, K, T}, 0.1f), 1));
  EXPECT_TRUE(rc::testing::fails_with([&] { p.predict(core::Tensor({8, K, T}, 0.1f), 1); }, {"for a batch of 8", "more than the memory limit"}));
  model::set_memory_limit(0);  // no limit
  EXPECT_NO_THROW(p.predict(core::Tensor({8, K, T}, 0.1f), 1));
}

}  // namespace
}  // namespace rc::eval
