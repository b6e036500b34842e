// The committed seed corpus of the blob fuzzer (fuzz/corpus/blob, fuzz/fuzz_blob.cpp) is what the
// project's blob writer produces today for a few tiny configurations (BatchNorm kept: version 1;
// folded: version 2), plus truncated copies: each
// seed file is one mode byte (fuzz_blob.cpp: bit 0 reseal, bits 1-2 batch - 1) and the blob's
// bytes. The weights are small dyadic fractions, exact on every target, so the bytes are the
// same everywhere. When the format or the writer changes, regenerate the seeds with
//   RESCHUNK_WRITE_FUZZ_SEEDS=1 build/reschunk_tests --gtest_filter='BlobFuzzSeeds.*'
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/bundle.hpp"
#include "deploy/blob_writer.hpp"
#include "infer/blob_format.hpp"
#include "infer/reschunk_infer.h"
#include "model/config.hpp"
#include "infer/infer_test_util.hpp"
#include "support/paths.hpp"

namespace rc::deploy {
namespace {

struct Seed {
  std::string file;
  unsigned char mode;
  std::vector<unsigned char> blob;
  int expect;  // rc_blob_info's code for the blob as stored (before any reseal)
};

model::Config tiny(int joints, int frames, int hidden, int chunks, bool pono, bool chunk_level) {
  model::Config c;
  c.num_joints = joints;
  c.t_in = c.t_out = frames;
  c.hidden = hidden;
  c.n_chunks = chunks;
  c.use_pono = pono;
  c.residual_mode = chunk_level ? model::ResidualMode::ChunkLevel : model::ResidualMode::FrameCumulative;
  c.encoder_hidden = c.encoder_mlp_hidden = 4;
  return c;
}

// Every tensor the blob needs, with the model's shapes; values k/32 in [-1/4, 1/4], variances > 0.
core::Bundle state_for(const model::Config& cfg) {
  const infer::TrunkLayout n{uint32_t(cfg.chunk_lengths().size()), uint32_t(cfg.stack_blocks)};
  const int64_t K = cfg.nodes(), F = cfg.hidden;
  core::Bundle state;
  state.source = "seed";
  for (uint32_t layer = 0; layer < infer::layer_count(n); ++layer) {
    const int64_t in = layer == 0 ? cfg.t_in : F, out = layer == infer::out_layer(n) ? cfg.t_out : F;
    for (uint32_t role = 0; role < (layer == infer::out_layer(n) ? infer::kOutRoles : infer::kRoles); ++role) {
      const core::Shape shape = role == infer::kWeight ? core::Shape{in, out}
                                : role == infer::kAtt  ? core::Shape{K, K}
                                : role == infer::kBias ? core::Shape{out}
                                                       : core::Shape{K * out};
      core::Tensor t(shape);
      for (int64_t i = 0; i < t.numel(); ++i) {
        const int k = int((i * 7 + layer * 3 + role) % 17) - 8;
        t[i] = role == infer::kBnVar ? 0.5f + float(k + 8) / 32.0f : float(k) / 32.0f;
      }
      state.set(blob_tensor_name(n, layer, role), std::move(t));
    }
  }
  return state;
}

std::vector<Seed> seeds() {
  const std::vector<unsigned char> a = make_blob(tiny(2, 4, 2, 2, true, false), state_for(tiny(2, 4, 2, 2, true, false)));
  const std::vector<unsigned char> b = make_blob(tiny(2, 3, 1, 1, false, true), state_for(tiny(2, 3, 1, 1, false, true)));
  const std::vector<unsigned char> c = make_blob(tiny(3, 4, 2, 2, true, true), state_for(tiny(3, 4, 2, 2, true, true)));
  const std::vector<unsigned char> af =
      make_blob(tiny(2, 4, 2, 2, true, false), state_for(tiny(2, 4, 2, 2, true, false)), BatchNormStorage::fold);
  const std::vector<unsigned char> cf =
      make_blob(tiny(3, 4, 2, 2, true, true), state_for(tiny(3, 4, 2, 2, true, true)), BatchNormStorage::fold);
  auto cut = [](const std::vector<unsigned char>& v, size_t n) { return std::vector<unsigned char>(v.begin(), v.begin() + long(n)); };
  return {
      {"j2_t4_h2_n2.bin", 0x00, a, RC_OK},                          // PONO, frame-cumulative, batch 1
      {"j2_t3_h1_n1_nopono_chunk.bin", 0x02, b, RC_OK},             // NoPONO, chunk-level, batch 2
      {"j3_t4_h2_n2_chunk.bin", 0x07, c, RC_OK},                    // chunk-level, batch 4, resealed
      {"cut_magic.bin", 0x00, cut(a, 16), RC_ERR_TRUNCATED},
      {"cut_header.bin", 0x00, cut(a, infer::kHeaderBytes), RC_ERR_TRUNCATED},
      {"cut_half.bin", 0x00, cut(c, c.size() / 2), RC_ERR_TRUNCATED},
      {"cut_checksum.bin", 0x00, cut(b, b.size() - 8), RC_ERR_TRUNCATED},
      {"cut_half_resealed.bin", 0x01, cut(a, a.size() / 2), RC_ERR_TRUNCATED},  // reseal: malformed
      {"j2_t4_h2_n2_folded.bin", 0x00, af, RC_OK},                  // version 2, BatchNorm folded, batch 1
      {"j3_t4_h2_n2_chunk_folded.bin", 0x03, cf, RC_OK},            // folded, chunk-level, batch 2, resealed
      {"cut_half_folded_resealed.bin", 0x01, cut(cf, cf.size() / 2), RC_ERR_TRUNCATED},
  };
}

// Seeds live beside each other in memory at malloc's alignment; the core needs 16.
int info_code(const std::vector<unsigned char>& blob) {
  rc::infer::testing::Aligned copy(blob);
  rc_info info{};
  return rc_blob_info(copy.data(), copy.bytes, &info);
}

TEST(BlobFuzzSeeds, AreWhatTheWriterWritesToday) {
  const std::string dir = rc::testing::source_dir() + "/fuzz/corpus/blob/";
  const bool write = !rc::testing::env_or("RESCHUNK_WRITE_FUZZ_SEEDS", "").empty();
  for (const Seed& s : seeds()) {
    EXPECT_EQ(info_code(s.blob), s.expect) << s.file;
    std::vector<unsigned char> bytes{s.mode};
    bytes.insert(bytes.end(), s.blob.begin(), s.blob.end());
    if (write) {
      std::ofstream(dir + s.file, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), long(bytes.size()));
      continue;
    }
    std::ifstream in(dir + s.file, std::ios::binary);
    ASSERT_TRUE(in) << dir + s.file << " is missing; regenerate the seeds (see the top of this file)";
    const std::vector<unsigned char> committed{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    EXPECT_EQ(committed, bytes) << s.file << " differs from what the writer writes; regenerate the seeds (see the top of this file)";
  }
}

}  // namespace
}  // namespace rc::deploy
