// The validate-once handle (rc_model_init / rc_model_predict): the same checks at init as
// rc_blob_info, the same arena sizes and the same bits as rc_predict, every argument check of
// rc_predict at predict time, and no look at the blob's bytes after init (what the header says
// the handle assumes).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "infer/blob_format.hpp"
#include "infer/checksum.hpp"
#include "infer/reschunk_infer.h"
#include "infer_test_util.hpp"
#include "io/tns.hpp"
#include "support/paths.hpp"

namespace rc::infer {
namespace {

using testing::Aligned;

// The golden j3_t8_n3 model's blob (9 nodes, 8 -> 8 frames) and inputs for it.
struct Fixture {
  std::vector<unsigned char> bytes = testing::BundleModel(io::read_tns(rc::testing::golden_dir() + "/j3_t8_n3.tns"), "after.").blob;
  Aligned blob{bytes};
  static constexpr int K = 9, T = 8;
  std::vector<float> inputs(int n) const {
    std::vector<float> x(size_t(n) * K * T);
    for (size_t i = 0; i < x.size(); ++i) x[i] = float(int(i * 5 % 19) - 9) / 8.0f;
    return x;
  }
};

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::bit_cast<uint32_t>(a[i]) != std::bit_cast<uint32_t>(b[i])) return false;
  return true;
}

TEST(InferModelHandle, PredictsTheBitsOfRcPredictWithTheSameArena) {
  Fixture f;
  rc_model m;
  ASSERT_EQ(rc_model_init(&m, f.blob.data(), f.blob.bytes), RC_OK);
  rc_info a{}, b{};
  ASSERT_EQ(rc_blob_info(f.blob.data(), f.blob.bytes, &a), RC_OK);
  ASSERT_EQ(rc_model_info(&m, &b), RC_OK);
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);
  for (int batch : {1, 3, 8, 19}) {
    const size_t bytes = rc_model_arena_bytes(&m, batch);
    ASSERT_EQ(bytes, rc_arena_bytes(f.blob.data(), f.blob.bytes, batch)) << batch;
    Aligned arena(bytes);
    const std::vector<float> x = f.inputs(batch);
    std::vector<float> y1(x.size(), 7.0f), y2(x.size(), 3.0f);
    ASSERT_EQ(rc_predict(f.blob.data(), f.blob.bytes, arena.data(), arena.bytes, x.data(), batch, y1.data()), RC_OK);
    ASSERT_EQ(rc_model_predict(&m, arena.data(), arena.bytes, x.data(), batch, y2.data()), RC_OK);
    EXPECT_TRUE(same_bits(y1, y2)) << "batch " << batch;
  }
  // The handle is plain words: a memcpy'd copy predicts the same.
  rc_model copy;
  std::memcpy(&copy, &m, sizeof m);
  Aligned arena(rc_model_arena_bytes(&copy, 1));
  const std::vector<float> x = f.inputs(1);
  std::vector<float> y1(x.size()), y2(x.size());
  ASSERT_EQ(rc_model_predict(&m, arena.data(), arena.bytes, x.data(), 1, y1.data()), RC_OK);
  ASSERT_EQ(rc_model_predict(&copy, arena.data(), arena.bytes, x.data(), 1, y2.data()), RC_OK);
  EXPECT_TRUE(same_bits(y1, y2));
}

TEST(InferModelHandle, InitRefusesWhatRcBlobInfoRefusesAndLeavesTheHandleInvalid) {
  Fixture f;
  rc_info info{};
  std::vector<Aligned> bad;
  bad.emplace_back(f.bytes);
  bad.back().data()[200] ^= 1;  // checksum mismatch
  bad.emplace_back(f.bytes);
  bad.back().bytes -= 8;  // truncated
  bad.emplace_back(f.bytes);
  {  // a tensor offset that wraps, behind a valid checksum
    Aligned& a = bad.back();
    const size_t dir = load_u32(a.data() + hdr::dir_offset);
    store_u64(a.data() + dir + 16, ~uint64_t(15));
    store_u64(a.data() + a.bytes - 8, blob_checksum(a.data(), a.bytes - 8));
  }
  for (Aligned& a : bad) {
    rc_model m;
    std::memset(&m, 0xA5, sizeof m);
    const int code = rc_model_init(&m, a.data(), a.bytes);
    EXPECT_NE(code, RC_OK);
    EXPECT_EQ(code, rc_blob_info(a.data(), a.bytes, &info));
    EXPECT_EQ(rc_model_arena_bytes(&m, 1), 0u);
    EXPECT_EQ(rc_model_info(&m, &info), RC_ERR_MODEL);
    Aligned arena(1 << 16);
    const std::vector<float> x = f.inputs(1);
    std::vector<float> y(x.size(), 7.0f);
    EXPECT_EQ(rc_model_predict(&m, arena.data(), arena.bytes, x.data(), 1, y.data()), RC_ERR_MODEL);
    for (float v : y) ASSERT_EQ(v, 7.0f);
  }
  rc_model zeroed;
  std::memset(&zeroed, 0, sizeof zeroed);
  EXPECT_EQ(rc_model_arena_bytes(&zeroed, 1), 0u);
  EXPECT_EQ(rc_model_init(nullptr, f.blob.data(), f.blob.bytes), RC_ERR_NULL);
  rc_model m;
  EXPECT_EQ(rc_model_init(&m, nullptr, f.blob.bytes), RC_ERR_NULL);
  EXPECT_EQ(rc_model_init(&m, f.blob.data() + 4, f.blob.bytes - 4), RC_ERR_ALIGNMENT);
}

TEST(InferModelHandle, PredictChecksEveryArgument) {
  Fixture f;
  rc_model m;
  ASSERT_EQ(rc_model_init(&m, f.blob.data(), f.blob.bytes), RC_OK);
  const int batch = 2;
  const size_t bytes = rc_model_arena_bytes(&m, batch);
  Aligned arena(bytes + 64);
  std::vector<float> x = f.inputs(batch), y(x.size(), 7.0f);
  EXPECT_EQ(rc_model_predict(nullptr, arena.data(), bytes, x.data(), batch, y.data()), RC_ERR_NULL);
  EXPECT_EQ(rc_model_predict(&m, nullptr, bytes, x.data(), batch, y.data()), RC_ERR_NULL);
  EXPECT_EQ(rc_model_predict(&m, arena.data(), bytes, nullptr, batch, y.data()), RC_ERR_NULL);
  EXPECT_EQ(rc_model_predict(&m, arena.data(), bytes, x.data(), batch, nullptr), RC_ERR_NULL);
  EXPECT_EQ(rc_model_predict(&m, arena.data() + 8, bytes, x.data(), batch, y.data()), RC_ERR_ALIGNMENT);
  EXPECT_EQ(rc_model_predict(&m, arena.data(), bytes, x.data(), 0, y.data()), RC_ERR_BATCH);
  EXPECT_EQ(rc_model_predict(&m, arena.data(), bytes, x.data(), std::numeric_limits<int>::min(), y.data()), RC_ERR_BATCH);
  EXPECT_EQ(rc_model_predict(&m, arena.data(), bytes - 1, x.data(), batch, y.data()), RC_ERR_ARENA_SMALL);
  // Overlaps: x inside the arena, y on x, the arena on the blob.
  float* in_arena = reinterpret_cast<float*>(arena.data() + 64);
  EXPECT_EQ(rc_model_predict(&m, arena.data(), bytes, in_arena, batch, y.data()), RC_ERR_OVERLAP);
  EXPECT_EQ(rc_model_predict(&m, arena.data(), bytes, x.data(), batch, x.data() + 1), RC_ERR_OVERLAP);
  EXPECT_EQ(rc_model_predict(&m, f.blob.data(), bytes, x.data(), batch, y.data()), RC_ERR_OVERLAP);
  x[5] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(rc_model_predict(&m, arena.data(), bytes, x.data(), batch, y.data()), RC_ERR_INPUT);
  for (float v : y) ASSERT_EQ(v, 7.0f);
}

// The documented assumption: after init the blob's bytes are not checked again, so changing a
// weight changes the prediction without an error (rc_predict would refuse it: checksum).
TEST(InferModelHandle, DoesNotRevalidateTheBlobAfterInit) {
  Fixture f;
  rc_model m;
  ASSERT_EQ(rc_model_init(&m, f.blob.data(), f.blob.bytes), RC_OK);
  Aligned arena(rc_model_arena_bytes(&m, 1));
  const std::vector<float> x = f.inputs(1);
  std::vector<float> before(x.size()), after(x.size());
  ASSERT_EQ(rc_model_predict(&m, arena.data(), arena.bytes, x.data(), 1, before.data()), RC_OK);
  const size_t data = load_u32(f.blob.data() + hdr::data_offset);
  store_u32(f.blob.data() + data, std::bit_cast<uint32_t>(2.5f));  // start_gcn's first weight
  ASSERT_EQ(rc_model_predict(&m, arena.data(), arena.bytes, x.data(), 1, after.data()), RC_OK);
  EXPECT_FALSE(same_bits(before, after));
  EXPECT_EQ(rc_predict(f.blob.data(), f.blob.bytes, arena.data(), arena.bytes, x.data(), 1, after.data()), RC_ERR_CHECKSUM);
}

}  // namespace
}  // namespace rc::infer
