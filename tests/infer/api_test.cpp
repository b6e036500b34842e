// The C API's argument and blob validation: every bad argument and every kind of damaged blob is
// an error code (never a crash, never an out-of-bounds read, y untouched), and the sizes it
// reports are the ones it needs. Blob bytes come from a golden bundle's model.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "io/tns.hpp"
#include "infer/blob_format.hpp"
#include "infer/checksum.hpp"
#include "infer/plan.hpp"
#include "infer/reschunk_infer.h"
#include "infer_test_util.hpp"
#include "support/paths.hpp"

namespace rc::infer {
namespace {

using testing::Aligned;

struct Fixture {
  core::Bundle bundle = io::read_tns(rc::testing::golden_dir() + "/j3_t8_n3.tns");
  testing::BundleModel bm{bundle, "after."};
  Aligned blob{bm.blob};
  const core::Tensor& x = bundle.f32("x");
  int batch = int(x.dim(0));
  size_t arena_bytes = rc_arena_bytes(blob.data(), blob.bytes, batch);
  Aligned arena{arena_bytes};
  std::vector<float> y = std::vector<float>(size_t(batch) * 9 * 8, 7.0f);
  int predict(const void* b, size_t bytes) {
    return rc_predict(b, bytes, arena.data(), arena.bytes, x.data(), batch, y.data());
  }
  // Rewrites the checksum after a deliberate change, so the structural checks are reached.
  void reseal(Aligned& a) const {
    store_u64(a.data() + a.bytes - 8, blob_checksum(a.data(), a.bytes - 8));
  }
  bool y_untouched() const {
    for (float v : y)
      if (v != 7.0f) return false;
    return true;
  }
};

TEST(InferApi, ValidBlobPredictsAndReportsItsConfig) {
  Fixture f;
  rc_info info{};
  ASSERT_EQ(rc_blob_info(f.blob.data(), f.blob.bytes, &info), RC_OK);
  EXPECT_EQ(info.joints, 3);
  EXPECT_EQ(info.nodes, 9);
  EXPECT_EQ(info.t_in, 8);
  EXPECT_EQ(info.t_out, 8);
  EXPECT_EQ(info.n_chunks, 3);
  EXPECT_EQ(f.predict(f.blob.data(), f.blob.bytes), RC_OK);
  EXPECT_FALSE(f.y_untouched());
  // Arena grows with the batch; batch < 1 has no size.
  EXPECT_LT(rc_arena_bytes(f.blob.data(), f.blob.bytes, 1), rc_arena_bytes(f.blob.data(), f.blob.bytes, 2));
  EXPECT_EQ(rc_arena_bytes(f.blob.data(), f.blob.bytes, 0), 0u);
  EXPECT_EQ(rc_arena_bytes(f.blob.data(), f.blob.bytes, -3), 0u);
  EXPECT_EQ(rc_arena_bytes(nullptr, f.blob.bytes, 1), 0u);
}

// rc_predict runs passes of kSubBatch (8) samples: a batch of 19 (two full passes and a ragged
// one) gives exactly the 19 single-sample predictions, and the arena stops growing at 8 samples.
TEST(InferApi, BatchesRunInPassesWithTheNumbersOfSingleSamples) {
  Fixture f;
  const int K = 9, T = 8, n = 19;
  std::vector<float> x(size_t(n) * K * T);
  for (size_t i = 0; i < x.size(); ++i) x[i] = float(int(i * 7 % 23) - 11) / 16.0f;
  const size_t arena_n = rc_arena_bytes(f.blob.data(), f.blob.bytes, n);
  EXPECT_EQ(arena_n, rc_arena_bytes(f.blob.data(), f.blob.bytes, kSubBatch));
  EXPECT_EQ(arena_n, rc_arena_bytes(f.blob.data(), f.blob.bytes, 128));
  EXPECT_LT(rc_arena_bytes(f.blob.data(), f.blob.bytes, kSubBatch - 1), arena_n);
  Aligned arena(arena_n);
  std::vector<float> y(size_t(n) * K * T, 7.0f);
  ASSERT_EQ(rc_predict(f.blob.data(), f.blob.bytes, arena.data(), arena.bytes, x.data(), n, y.data()), RC_OK);
  for (int s = 0; s < n; ++s) {
    std::vector<float> one(size_t(K) * T, 7.0f);
    ASSERT_EQ(rc_predict(f.blob.data(), f.blob.bytes, arena.data(), arena.bytes, x.data() + size_t(s) * K * T, 1,
                         one.data()),
              RC_OK);
    for (int i = 0; i < K * T; ++i)
      ASSERT_EQ(std::bit_cast<uint32_t>(y[size_t(s) * K * T + size_t(i)]), std::bit_cast<uint32_t>(one[size_t(i)]))
          << "sample " << s << " value " << i;
  }
}

TEST(InferApi, BadArgumentsAreErrorCodes) {
  Fixture f;
  rc_info info{};
  EXPECT_EQ(rc_blob_info(nullptr, f.blob.bytes, &info), RC_ERR_NULL);
  EXPECT_EQ(rc_blob_info(f.blob.data(), f.blob.bytes, nullptr), RC_ERR_NULL);
  const void* b = f.blob.data();
  EXPECT_EQ(rc_predict(nullptr, f.blob.bytes, f.arena.data(), f.arena.bytes, f.x.data(), f.batch, f.y.data()), RC_ERR_NULL);
  EXPECT_EQ(rc_predict(b, f.blob.bytes, nullptr, f.arena.bytes, f.x.data(), f.batch, f.y.data()), RC_ERR_NULL);
  EXPECT_EQ(rc_predict(b, f.blob.bytes, f.arena.data(), f.arena.bytes, nullptr, f.batch, f.y.data()), RC_ERR_NULL);
  EXPECT_EQ(rc_predict(b, f.blob.bytes, f.arena.data(), f.arena.bytes, f.x.data(), f.batch, nullptr), RC_ERR_NULL);
  EXPECT_EQ(rc_predict(b, f.blob.bytes, f.arena.data(), f.arena.bytes, f.x.data(), 0, f.y.data()), RC_ERR_BATCH);
  EXPECT_EQ(rc_predict(b, f.blob.bytes, f.arena.data(), f.arena.bytes, f.x.data(), -1, f.y.data()), RC_ERR_BATCH);
  EXPECT_EQ(rc_predict(b, f.blob.bytes, f.arena.data(), f.arena_bytes - 1, f.x.data(), f.batch, f.y.data()),
            RC_ERR_ARENA_SMALL);
  // A larger batch (up to kSubBatch, the samples of one pass) needs a larger arena than one sized for batch 1.
  ASSERT_GE(f.batch, 2);
  const size_t arena1 = rc_arena_bytes(b, f.blob.bytes, 1);
  ASSERT_LT(arena1, f.arena_bytes);
  EXPECT_EQ(rc_predict(b, f.blob.bytes, f.arena.data(), arena1, f.x.data(), f.batch, f.y.data()), RC_ERR_ARENA_SMALL);
  // Misaligned blob, arena, x, y.
  Aligned shifted(f.blob.bytes + 16);
  std::memcpy(shifted.data() + 4, f.blob.data(), f.blob.bytes);
  EXPECT_EQ(rc_blob_info(shifted.data() + 4, f.blob.bytes, &info), RC_ERR_ALIGNMENT);
  EXPECT_EQ(rc_predict(b, f.blob.bytes, f.arena.data() + 8, f.arena.bytes - 8, f.x.data(), f.batch, f.y.data()),
            RC_ERR_ALIGNMENT);
  std::vector<float> xs(f.x.values().begin(), f.x.values().end());
  xs.push_back(0.0f);
  const float* x_odd = reinterpret_cast<const float*>(reinterpret_cast<const unsigned char*>(xs.data()) + 1);
  EXPECT_EQ(rc_predict(b, f.blob.bytes, f.arena.data(), f.arena.bytes, x_odd, f.batch, f.y.data()), RC_ERR_ALIGNMENT);
  // y overlapping x or the arena.
  EXPECT_EQ(rc_predict(b, f.blob.bytes, f.arena.data(), f.arena.bytes, xs.data(), f.batch, xs.data()), RC_ERR_OVERLAP);
  EXPECT_EQ(rc_predict(b, f.blob.bytes, f.arena.data(), f.arena.bytes, f.x.data(), f.batch,
                       reinterpret_cast<float*>(f.arena.data())),
            RC_ERR_OVERLAP);
  EXPECT_TRUE(f.y_untouched());
}

// x, y, the arena and the blob: every pair that shares a byte is refused before anything is
// written (x inside the arena would be overwritten by the first layer; the arena inside the blob
// would overwrite weights), each in both orders of addresses, and one shared byte is enough.
TEST(InferApi, EveryOverlapAmongXYArenaAndBlobIsRefused) {
  Fixture f;
  const size_t x_bytes = f.x.values().size() * sizeof(float), y_bytes = f.y.size() * sizeof(float);
  // One buffer that holds all four side by side; each case moves one of them onto another.
  Aligned all(f.blob.bytes + f.arena_bytes + x_bytes + y_bytes + 64);
  unsigned char* blob = all.data();
  std::memcpy(blob, f.blob.data(), f.blob.bytes);
  unsigned char* arena = blob + (f.blob.bytes + 15) / 16 * 16;
  unsigned char* x = arena + (f.arena_bytes + 15) / 16 * 16;
  unsigned char* y = x + x_bytes;
  auto run = [&](const unsigned char* xp, unsigned char* yp, unsigned char* ap) {
    std::memcpy(const_cast<unsigned char*>(xp), f.x.data(), x_bytes);
    return rc_predict(blob, f.blob.bytes, ap, f.arena_bytes, reinterpret_cast<const float*>(xp), f.batch,
                      reinterpret_cast<float*>(yp));
  };
  ASSERT_EQ(run(x, y, arena), RC_OK);  // side by side, touching: no shared byte
  const std::vector<float> expected(reinterpret_cast<float*>(y), reinterpret_cast<float*>(y) + f.y.size());
  // The blob's bytes must survive the cases below for the last check.
  struct Case {
    const char* what;
    unsigned char *x, *y, *arena;
  };
  const Case cases[] = {
      {"x inside the arena", arena + 64, y, arena},
      {"x's last float on the arena's first", arena - x_bytes + 4, y, arena},
      {"y inside the arena", x, arena + 64, arena},
      {"x on y", x, x, arena},
      {"y's first float on x's last", x, x + x_bytes - 4, arena},
      {"arena inside the blob", x, y, blob + 16},
      {"x inside the blob", blob + 16, y, arena},
      {"y inside the blob", x, blob + 16, arena},
  };
  for (const Case& c : cases) {
    if (c.x >= blob && c.x < blob + f.blob.bytes) {  // x inside the blob: x is the blob's bytes
      EXPECT_EQ(rc_predict(blob, f.blob.bytes, c.arena, f.arena_bytes, reinterpret_cast<const float*>(c.x), 1,
                           reinterpret_cast<float*>(c.y)),
                RC_ERR_OVERLAP)
          << c.what;
      continue;
    }
    EXPECT_EQ(run(c.x, c.y, c.arena), RC_ERR_OVERLAP) << c.what;
  }
  // An arena that ends on the blob's first byte, in a second buffer laid out arena-then-blob.
  Aligned pair(f.arena_bytes + f.blob.bytes + 32);
  unsigned char* a2 = pair.data();
  unsigned char* b2 = a2 + (f.arena_bytes + 15) / 16 * 16;
  std::memcpy(b2, f.blob.data(), f.blob.bytes);
  EXPECT_EQ(rc_predict(b2, f.blob.bytes, a2, size_t(b2 - a2) + 1, f.x.data(), f.batch, f.y.data()), RC_ERR_OVERLAP);
  EXPECT_TRUE(f.y_untouched());
  ASSERT_EQ(run(x, y, arena), RC_OK);  // nothing above wrote into the blob
  for (size_t i = 0; i < expected.size(); ++i) ASSERT_EQ(reinterpret_cast<float*>(y)[i], expected[i]) << i;
}

TEST(InferApi, NonFiniteInputIsRefused) {
  Fixture f;
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                    -std::numeric_limits<float>::infinity()}) {
    std::vector<float> xs(f.x.values().begin(), f.x.values().end());
    xs[xs.size() / 2] = bad;
    EXPECT_EQ(rc_predict(f.blob.data(), f.blob.bytes, f.arena.data(), f.arena.bytes, xs.data(), f.batch, f.y.data()),
              RC_ERR_INPUT);
  }
  EXPECT_TRUE(f.y_untouched());
}

TEST(InferApi, TruncatedBlobsAreRefusedAtEveryLength) {
  Fixture f;
  // Every prefix length (a copy of exactly that many bytes, so a read past it would be caught
  // by the sanitizer build): never RC_OK.
  const size_t step = f.blob.bytes / 97 + 1;
  for (size_t n = 0; n < f.blob.bytes; n += (n < 200 ? 1 : step)) {
    Aligned cut(n);
    if (n) std::memcpy(cut.data(), f.blob.data(), n);
    rc_info info;
    const int rc = rc_blob_info(cut.data(), n, &info);
    ASSERT_NE(rc, RC_OK) << "length " << n;
    EXPECT_TRUE(rc == RC_ERR_TRUNCATED || rc == RC_ERR_MAGIC) << "length " << n << ": " << rc_error_string(rc);
    EXPECT_EQ(rc_arena_bytes(cut.data(), n, 1), 0u);
  }
  // Extra bytes after the recorded end (e.g. flash page padding) are ignored.
  Aligned longer(f.blob.bytes + 64);
  std::memcpy(longer.data(), f.blob.data(), f.blob.bytes);
  EXPECT_EQ(f.predict(longer.data(), longer.bytes), RC_OK);
}

TEST(InferApi, EveryFlippedBitIsCaughtByTheChecksumOrTheHeaderChecks) {
  Fixture f;
  // A flipped bit in each of many bytes spread over the whole blob (header, directory, weights,
  // padding, the checksum itself).
  const size_t step = f.blob.bytes / 499 + 1;
  for (size_t i = 0; i < f.blob.bytes; i += (i < 256 ? 1 : step)) {
    for (int bit : {0, 7}) {
      Aligned bad(f.bm.blob);
      bad.data()[i] ^= static_cast<unsigned char>(1u << bit);
      const int rc = f.predict(bad.data(), bad.bytes);
      ASSERT_NE(rc, RC_OK) << "byte " << i << " bit " << bit;
    }
  }
  Aligned bad(f.bm.blob);
  bad.data()[f.blob.bytes / 2] ^= 0x10;
  EXPECT_EQ(f.predict(bad.data(), bad.bytes), RC_ERR_CHECKSUM);
  EXPECT_TRUE(f.y_untouched());
}

TEST(InferApi, HeaderErrorsHaveTheirOwnCodes) {
  Fixture f;
  {
    Aligned a(f.bm.blob);
    a.data()[0] = 'X';
    EXPECT_EQ(f.predict(a.data(), a.bytes), RC_ERR_MAGIC);
  }
  for (uint32_t version : {0u, 3u, 0x01000000u}) {  // this library reads versions 1 and 2
    Aligned a(f.bm.blob);
    store_u32(a.data() + hdr::version, version);
    EXPECT_EQ(f.predict(a.data(), a.bytes), RC_ERR_VERSION) << version;
  }
  {
    Aligned a(f.bm.blob);  // the byte-order mark as a big-endian writer would store it
    store_u32(a.data() + hdr::bom, 0x0D0C0B0Au);
    EXPECT_EQ(f.predict(a.data(), a.bytes), RC_ERR_BYTE_ORDER);
  }
  {
    Aligned a(f.bm.blob);  // a recorded size larger than the bytes given
    store_u64(a.data() + hdr::total_bytes, a.bytes + 16);
    EXPECT_EQ(f.predict(a.data(), a.bytes), RC_ERR_TRUNCATED);
  }
}

// Consistent checksums over inconsistent content: the structural checks must catch each.
TEST(InferApi, MalformedContentWithAValidChecksumIsRefused) {
  Fixture f;
  struct Case {
    const char* what;
    size_t offset;
    uint32_t value;
  };
  const size_t dir = load_u32(f.blob.data() + hdr::dir_offset);
  const Case cases[] = {
      {"nodes != 3 joints", hdr::nodes, 10},
      {"joints 1", hdr::joints, 1},
      {"t_out 0", hdr::t_out, 0},
      {"t_in huge", hdr::t_in, 1u << 30},
      {"hidden 0", hdr::hidden, 0},
      {"more chunks than frames", hdr::n_chunks, 9},
      {"unknown flag", hdr::flags, 8},
      {"tensor count", hdr::n_tensors, 7},
      {"directory offset", hdr::dir_offset, uint32_t(dir + 16)},
      {"data offset", hdr::data_offset, 0},
      {"chunk length 0", kHeaderBytes, 0},
      {"chunk lengths not summing to t_out", kHeaderBytes + 4, 5},
      {"directory: wrong layer", dir, 1},
      {"directory: wrong role", dir + 4, 2},
      {"directory: wrong shape", dir + 8, 9},
      {"directory: misaligned offset", dir + 16, uint32_t(load_u32(f.blob.data() + dir + 16) + 4)},
      {"directory: offset past the end", dir + 24 * 5 + 16, uint32_t(f.blob.bytes)},
      {"directory: overlapping tensors", dir + 24 + 16, uint32_t(load_u32(f.blob.data() + dir + 16))},
  };
  for (const Case& c : cases) {
    Aligned a(f.bm.blob);
    store_u32(a.data() + c.offset, c.value);
    f.reseal(a);
    EXPECT_EQ(f.predict(a.data(), a.bytes), RC_ERR_MALFORMED) << c.what;
  }
  {
    Aligned a(f.bm.blob);  // NaN epsilon
    store_u64(a.data() + hdr::bn_eps, std::bit_cast<uint64_t>(std::numeric_limits<double>::quiet_NaN()));
    f.reseal(a);
    EXPECT_EQ(f.predict(a.data(), a.bytes), RC_ERR_MALFORMED);
  }
  EXPECT_TRUE(f.y_untouched());
}

TEST(InferApi, ErrorStringsNameEveryCode) {
  for (int c = 0; c < RC_ERR_COUNT; ++c) {
    ASSERT_NE(rc_error_string(c), nullptr);
    EXPECT_GT(std::strlen(rc_error_string(c)), 1u);
  }
  EXPECT_STREQ(rc_error_string(RC_OK), "ok");
  EXPECT_STREQ(rc_error_string(-1), "unknown error code");
  EXPECT_STREQ(rc_error_string(RC_ERR_COUNT), "unknown error code");
}

// The checksum definition of docs/blob_format.md, written out independently: lane j sums the
// words i = j mod 8 (a) and the running sums (b), all mod 2^64, folded with FNV-1a.
TEST(InferApi, ChecksumFollowsTheDocumentedDefinition) {
  std::vector<unsigned char> bytes(4 * 38);
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<unsigned char>(i * 131 + 7);
  uint64_t a[8] = {}, b[8] = {};
  for (size_t i = 0; i < bytes.size() / 4; ++i) {
    const uint64_t w = uint64_t(bytes[4 * i]) | uint64_t(bytes[4 * i + 1]) << 8 | uint64_t(bytes[4 * i + 2]) << 16 |
                       uint64_t(bytes[4 * i + 3]) << 24;
    a[i % 8] += w;
    b[i % 8] += a[i % 8];
  }
  uint64_t h = 0xcbf29ce484222325ull;
  for (int j = 0; j < 8; ++j) {
    h = (h ^ a[j]) * 0x100000001b3ull;
    h = (h ^ b[j]) * 0x100000001b3ull;
  }
  EXPECT_EQ(blob_checksum(bytes.data(), bytes.size()), h);
  // Known value, from the Python definition in docs/blob_format.md.
  EXPECT_EQ(blob_checksum(reinterpret_cast<const unsigned char*>("0123456789abcdef"), 16), 0x38e48fb98af26543ull);
}

}  // namespace
}  // namespace rc::infer

namespace rc::infer {
namespace {

// The blob's bytes are the same on every host (the s390x cross test runs this big-endian):
// header fields and tensor values little-endian, in the documented places.
TEST(InferBlobBytes, AreLittleEndianOnEveryHost) {
  const core::Bundle b = io::read_tns(rc::testing::golden_dir() + "/j3_t8_n3.tns");
  testing::BundleModel bm(b, "after.");
  const std::vector<unsigned char>& blob = bm.blob;
  const unsigned char head[16] = {'R', 'C', 'B', 'L', 'O', 'B', '\r', '\n', 1, 0, 0, 0, 0x0D, 0x0C, 0x0B, 0x0A};
  for (int i = 0; i < 16; ++i) EXPECT_EQ(blob[size_t(i)], head[i]) << "byte " << i;
  const uint64_t total = blob.size();
  for (int i = 0; i < 8; ++i) EXPECT_EQ(blob[16 + size_t(i)], (total >> (8 * i)) & 0xFF) << "total size byte " << i;
  EXPECT_EQ(blob[hdr::joints], 3);
  EXPECT_EQ(blob[hdr::joints + 1], 0);
  EXPECT_EQ(blob[hdr::nodes], 9);
  // bn_eps = 1e-5 as a little-endian binary64: 0x3EE4F8B588E368F1
  const uint64_t eps_bits = 0x3EE4F8B588E368F1ull;
  for (int i = 0; i < 8; ++i) EXPECT_EQ(blob[hdr::bn_eps + size_t(i)], (eps_bits >> (8 * i)) & 0xFF);
  // The first tensor (start_gcn.gcn.weight) starts at the data offset, value 0 little-endian.
  const size_t data = size_t(blob[hdr::data_offset]) | size_t(blob[hdr::data_offset + 1]) << 8;
  const size_t first = size_t(load_u64(blob.data() + load_u32(blob.data() + hdr::dir_offset) + 16));
  EXPECT_EQ(first, data);
  const float w0 = b.f32("after.start_gcn.gcn.weight")[0];
  const uint32_t bits = std::bit_cast<uint32_t>(w0);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(blob[first + size_t(i)], (bits >> (8 * i)) & 0xFF) << "weight byte " << i;
}

}  // namespace
}  // namespace rc::infer
