// The header `reschunk export --format c-array` writes (deploy/model_header.hpp): its arena macro
// must cover what rc_arena_bytes asks for on the target this suite runs on (x86-64, and under
// cross-test aarch64, armhf with 32-bit pointers, big-endian s390x), for every batch size.
#include <gtest/gtest.h>

#include <bit>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "deploy/model_header.hpp"
#include "infer/infer_test_util.hpp"
#include "io/tns.hpp"
#include "support/paths.hpp"

namespace rc::deploy {
namespace {

// The value `#define NAME value` gives, read from the header text; for the _FOR(B) table, the
// entry of the branch this target's byte order selects.
size_t arena_for(const std::string& header, int batch) {
  const bool big = std::endian::native == std::endian::big;
  const std::string def = "#define NET_ARENA_BYTES_FOR(B) (";
  size_t at = header.find(def);
  if (!big) at = header.find(def, at + 1);  // the #else branch comes second
  EXPECT_NE(at, std::string::npos) << header;
  const std::string table = header.substr(at + def.size(), header.find('\n', at) - at - def.size());
  // "(B) <= 1 ? 4528u : (B) == 2 ? ...u : ...u)": the numbers ending in 'u' are batch 1 .. 8
  std::vector<size_t> values;
  for (size_t i = 0; i < table.size(); ++i) {
    size_t j = i;
    while (j < table.size() && table[j] >= '0' && table[j] <= '9') ++j;
    if (j > i && j < table.size() && table[j] == 'u') values.push_back(size_t(std::strtoull(table.c_str() + i, nullptr, 10)));
    i = j;
  }
  EXPECT_EQ(values.size(), 8u) << table;
  const size_t entry = size_t(batch < 1 ? 1 : batch > 8 ? 8 : batch);
  return values.size() == 8 ? values[entry - 1] : 0;
}

TEST(ModelHeader, ArenaMacroCoversRcArenaBytesForEveryBatch) {
  const core::Bundle b = io::read_tns(rc::testing::golden_dir() + "/j3_t8_n3.tns");
  infer::testing::BundleModel bm(b, "after.", BatchNormStorage::fold);
  const std::string h = blob_c_header(bm.blob, "net");
  EXPECT_NE(h.find("extern const unsigned char net[" + std::to_string(bm.blob.size()) + "];"), std::string::npos) << h;
  EXPECT_NE(h.find("#define NET_BYTES " + std::to_string(bm.blob.size()) + "u"), std::string::npos) << h;
  EXPECT_NE(h.find("#define NET_ARENA_BYTES NET_ARENA_BYTES_FOR(1)"), std::string::npos) << h;
  infer::testing::Aligned blob(bm.blob);
  for (int batch : {1, 2, 3, 7, 8, 9, 64}) {
    const size_t need = rc_arena_bytes(blob.data(), blob.bytes, batch), macro = arena_for(h, batch);
    EXPECT_GT(need, 0u);
    EXPECT_LE(need, macro) << "batch " << batch;
    // at most the largest register block's extra packing: the bound is not a blanket over-estimate
    EXPECT_LE(macro, need + 64 * 1024) << "batch " << batch;
  }
  // One sample predicts with an arena of exactly the macro's size.
  const core::Tensor& x = b.f32("x");
  infer::testing::Aligned arena(arena_for(h, 1));
  std::vector<float> y(size_t(bm.cfg.nodes()) * size_t(bm.cfg.t_out));
  EXPECT_EQ(rc_predict(blob.data(), blob.bytes, arena.data(), arena.bytes, x.data(), 1, y.data()), RC_OK);
}

// The arena is what the model needs: this 28 KB blob (9 nodes, hidden 6) needs a few KiB, not
// the 128 KiB of GEMM packing a large product takes. A big-endian host's arena also holds the
// native-order copy of the weights (docs/inference.md), at most the blob's size.
TEST(ModelHeader, SmallModelHasSmallArena) {
  const core::Bundle b = io::read_tns(rc::testing::golden_dir() + "/j3_t8_n3.tns");
  infer::testing::BundleModel bm(b, "after.", BatchNormStorage::fold);
  infer::testing::Aligned blob(bm.blob);
  const size_t weight_copy = std::endian::native == std::endian::big ? blob.bytes : 0;
  EXPECT_LT(rc_arena_bytes(blob.data(), blob.bytes, 1), size_t(16 * 1024) + weight_copy);
  EXPECT_LT(arena_bytes_any_target(bm.blob, 1, false), size_t(16 * 1024));
}

TEST(ModelHeader, BadSymbolIsRefused) {
  EXPECT_THROW(blob_c_header({}, "1net"), rc::Error);
}

}  // namespace
}  // namespace rc::deploy
