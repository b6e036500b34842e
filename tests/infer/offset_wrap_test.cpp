// Tensor offsets that wrap 64-bit arithmetic, behind a valid checksum: the core proves every
// offset and size without forming a sum that can wrap, so such a blob is refused with the
// directory field named, through the C API and through every command that reads a blob
// (inspect, predict, eval). The unguarded form `off + bytes > end` accepted an offset of
// 2^64 - bytes (the sum wraps to 0) and then read memory before the blob.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "app/motion_cli.hpp"
#include "infer/blob_format.hpp"
#include "infer/blob_view.hpp"
#include "infer/checksum.hpp"
#include "infer/reschunk_infer.h"
#include "infer_test_util.hpp"
#include "io/tns.hpp"
#include "motion/temp_dir.hpp"
#include "support/paths.hpp"

namespace rc::infer {
namespace {

using testing::Aligned;

constexpr const char* kField = "tensor offset (entry bytes 16-23)";

// The golden bundle's blob with directory entry `entry`'s offset set to `offset`, resealed.
std::vector<unsigned char> with_offset(size_t entry, uint64_t offset) {
  const core::Bundle bundle = io::read_tns(rc::testing::golden_dir() + "/j3_t8_n3.tns");
  std::vector<unsigned char> blob = testing::BundleModel(bundle, "after.").blob;
  const size_t dir = load_u32(blob.data() + hdr::dir_offset);
  store_u64(blob.data() + dir + kDirEntryBytes * entry + 16, offset);
  store_u64(blob.data() + blob.size() - 8, blob_checksum(blob.data(), blob.size() - 8));
  return blob;
}

// Bytes of directory entry `entry`'s tensor (d0 x d1 floats).
uint64_t tensor_bytes(const std::vector<unsigned char>& blob, size_t entry) {
  const unsigned char* e = blob.data() + load_u32(blob.data() + hdr::dir_offset) + kDirEntryBytes * entry;
  return 4ull * load_u32(e + 8) * load_u32(e + 12);
}

// Offsets whose end wraps past 2^64: exactly to 0, to just below the blob start, and the largest
// aligned offset; for the first tensor (every later one still ascends) and the last one.
std::vector<std::vector<unsigned char>> wrapped_blobs() {
  std::vector<std::vector<unsigned char>> out;
  const std::vector<unsigned char> plain = with_offset(0, 0);  // only for the sizes
  const size_t last = load_u32(plain.data() + hdr::n_tensors) - 1;
  for (size_t entry : {size_t(0), last}) {
    const uint64_t bytes = tensor_bytes(plain, entry);
    for (uint64_t off : {(0 - bytes) & ~uint64_t(15), (0 - bytes - 96) & ~uint64_t(15), ~uint64_t(15)})
      out.push_back(with_offset(entry, off));
  }
  return out;
}

TEST(InferOffsetWrap, EveryEntryPointRefusesAWrappingOffsetAndNamesTheField) {
  for (const std::vector<unsigned char>& bytes : wrapped_blobs()) {
    Aligned blob(bytes);
    rc_info info{};
    EXPECT_EQ(rc_blob_info(blob.data(), blob.bytes, &info), RC_ERR_MALFORMED);
    EXPECT_EQ(rc_arena_bytes(blob.data(), blob.bytes, 1), 0u);
    BlobView v;
    const char* detail = nullptr;
    EXPECT_EQ(parse_blob(blob.data(), blob.bytes, &v, &detail), RC_ERR_MALFORMED);
    ASSERT_NE(detail, nullptr);
    EXPECT_NE(std::string(detail).find(kField), std::string::npos) << detail;
    // rc_predict refuses before it reads a weight: y keeps its contents.
    std::vector<float> x(9 * 8, 0.25f), y(9 * 8, 7.0f);
    Aligned arena(1 << 20);
    EXPECT_EQ(rc_predict(blob.data(), blob.bytes, arena.data(), arena.bytes, x.data(), 1, y.data()), RC_ERR_MALFORMED);
    for (float f : y) ASSERT_EQ(f, 7.0f);
  }
}

TEST(InferOffsetWrap, InspectPredictAndEvalRefuseItWithExitTwo) {
  RC_REQUIRE_BINARY();
  rc::testing::TempDir dir;
  const std::string path = dir.file("wrapped.rcb");
  const std::vector<unsigned char> bytes = wrapped_blobs().front();
  dir.write("wrapped.rcb", std::string(bytes.begin(), bytes.end()));
  const std::string clip = dir.write("clip.txt", "0 0 0\n");
  const std::vector<std::vector<std::string>> commands = {
      {"inspect", path},
      {"predict", "--checkpoint", path, "--input", clip},
      {"eval", "--model", path, "--data", dir.path()},
  };
  for (const std::vector<std::string>& args : commands) {
    const rc::testing::CliResult r = rc::testing::run_reschunk(dir, args);
    EXPECT_EQ(r.status, 2) << args[0] << ": " << r.output;
    EXPECT_NE(r.output.find(kField), std::string::npos) << args[0] << ": " << r.output;
    EXPECT_EQ(r.output.find("offset 18446744"), std::string::npos) << args[0] << ": " << r.output;
  }
}

}  // namespace
}  // namespace rc::infer
