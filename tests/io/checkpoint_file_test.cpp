// Checkpoint container: round trip of every entry type, and refusal (with a message saying what
// is wrong) of truncated, corrupted, wrong-version, wrong-magic and padded files.
#include "io/checkpoint_file.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/error.hpp"

namespace rc::io {
namespace {

core::Bundle sample_file() {
  core::Bundle f;
  core::Tensor t({2, 3});
  for (int i = 0; i < 6; ++i) t[i] = 0.1f * static_cast<float>(i) - 0.25f;
  t[5] = -0.0f;
  f.set("model/a.weight", t);
  f.set("scalar", core::Tensor::scalar(3.5f));
  f.set("model/bn.num_batches_tracked", core::IntTensor(core::Shape{}, 7));
  f.set("perm", core::IntTensor({4}, std::vector<int64_t>{3, -1, 0, int64_t{1} << 40}));
  f.set_u64("rng", {0xFFFFFFFFFFFFFFFFull, 1, 2, 3});
  f.set_text("config", "hidden = 8\n# comment\n");
  return f;
}

std::string error_of(const std::vector<uint8_t>& bytes) {
  try {
    decode_checkpoint(bytes, "x.ckpt");
  } catch (const rc::Error& e) {
    return e.what();
  }
  return "";
}

TEST(CheckpointFile, Crc32KnownValue) {
  const char* s = "123456789";  // the standard CRC-32 check value
  EXPECT_EQ(crc32(reinterpret_cast<const uint8_t*>(s), 9), 0xCBF43926u);
  EXPECT_EQ(crc32(nullptr, 0), 0u);
}

TEST(CheckpointFile, RoundTripIsExact) {
  const core::Bundle f = sample_file();
  const auto bytes = encode_checkpoint(f);
  const core::Bundle g = decode_checkpoint(bytes, "mem");
  ASSERT_EQ(g.names(), f.names());
  const auto& a = f.f32("model/a.weight");
  const auto& b = g.f32("model/a.weight");
  ASSERT_EQ(b.shape(), a.shape());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), 24), 0);  // bit patterns, incl. -0.0
  EXPECT_EQ(g.f32("scalar").shape(), core::Shape{});
  EXPECT_EQ(g.i64_scalar("model/bn.num_batches_tracked"), 7);
  EXPECT_EQ(g.i64("perm").values(), f.i64("perm").values());
  EXPECT_EQ(g.u64("rng"), f.u64("rng"));
  EXPECT_EQ(g.text("config"), f.text("config"));
  // Header fields at their documented offsets.
  EXPECT_EQ(std::memcmp(bytes.data(), "RCHKPT\r\n", 8), 0);
  EXPECT_EQ(bytes[8], 1);            // version 1, little-endian
  EXPECT_EQ(bytes[12], 0x0D);        // byte-order mark 0x0A0B0C0D little-endian
  EXPECT_EQ(bytes[15], 0x0A);
  EXPECT_EQ(bytes[16], bytes.size() & 0xFF);
  EXPECT_EQ(bytes[24], f.names().size());
}

TEST(CheckpointFile, WrongTypeAndMissingEntryNamed) {
  const core::Bundle g = decode_checkpoint(encode_checkpoint(sample_file()), "run/last.ckpt");
  try {
    g.i64("config");
    FAIL();
  } catch (const rc::Error& e) {
    EXPECT_NE(std::string(e.what()).find("entry 'config' is text, expected i64"), std::string::npos) << e.what();
  }
  try {
    g.f32("nope");
    FAIL();
  } catch (const rc::Error& e) {
    EXPECT_NE(std::string(e.what()).find("run/last.ckpt: no entry named 'nope'"), std::string::npos) << e.what();
  }
}

TEST(CheckpointFile, TruncatedFilesRefused) {
  const auto bytes = encode_checkpoint(sample_file());
  for (size_t n : {size_t{0}, size_t{5}, size_t{20}, bytes.size() / 2, bytes.size() - 1}) {
    std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
    const std::string msg = error_of(cut);
    EXPECT_TRUE(msg.find("truncated") != std::string::npos || (n == 0 && msg.find("empty") != std::string::npos))
        << n << ": " << msg;
  }
}

TEST(CheckpointFile, CorruptedByteRefusedByChecksum) {
  auto bytes = encode_checkpoint(sample_file());
  for (size_t at : {size_t{40}, bytes.size() / 2, bytes.size() - 5, bytes.size() - 1}) {
    auto bad = bytes;
    bad[at] ^= 0x10;
    const std::string msg = error_of(bad);
    EXPECT_NE(msg.find("corrupted checkpoint: CRC-32 mismatch"), std::string::npos) << at << ": " << msg;
  }
}

// A payload size is compared in 64 bits on every target: shape {2^30 + 1} of f32 is 4 GiB + 4
// bytes, which a 32-bit size_t (armhf) cut to 4 — the 4 bytes the file holds — so the reader then
// allocated 4 GiB (std::length_error, not a message). Same for text {2^32 + 4}.
TEST(CheckpointFile, PayloadSizeThatWrapsA32BitSizeIsRefused) {
  struct Case {
    core::Bundle file;
    uint64_t dim;
  };
  core::Bundle f32;
  f32.set("w", core::Tensor({1}, 0.5f));
  core::Bundle text;
  text.set_text("t", "abcd");
  for (const Case& c : {Case{f32, (uint64_t{1} << 30) + 1}, Case{text, (uint64_t{1} << 32) + 4}}) {
    auto bytes = encode_checkpoint(c.file);
    // Header (32) + name length (4) + name "w"/"t" (1) + type, ndim (2) + reserved (2): the dimension.
    constexpr size_t kDim = 32 + 4 + 1 + 2 + 2;
    for (int i = 0; i < 8; ++i) bytes[kDim + i] = static_cast<uint8_t>(c.dim >> (8 * i));
    const uint32_t crc = crc32(bytes.data(), bytes.size() - 4);
    for (int i = 0; i < 4; ++i) bytes[bytes.size() - 4 + i] = static_cast<uint8_t>(crc >> (8 * i));
    const std::string msg = error_of(bytes);
    EXPECT_NE(msg.find("x.ckpt: malformed checkpoint: payload at byte 49 runs past the end of the entries"), std::string::npos)
        << c.dim << ": " << msg;
  }
}

TEST(CheckpointFile, WrongVersionMagicAndPaddingRefused) {
  auto bytes = encode_checkpoint(sample_file());
  auto v2 = bytes;
  v2[8] = 2;
  EXPECT_NE(error_of(v2).find("unsupported checkpoint format version 2 (this program reads version 1)"), std::string::npos)
      << error_of(v2);
  auto magic = bytes;
  magic[0] = 'X';
  EXPECT_NE(error_of(magic).find("not a reschunk checkpoint"), std::string::npos);
  auto bom = bytes;
  std::swap(bom[12], bom[15]);
  EXPECT_NE(error_of(bom).find("byte-order mark"), std::string::npos) << error_of(bom);
  auto padded = bytes;
  padded.push_back(0);
  EXPECT_NE(error_of(padded).find("1 unexpected bytes after its end"), std::string::npos) << error_of(padded);
}

TEST(CheckpointFile, AtomicWriteReplacesAndLeavesNoTemp) {
  const auto dir = std::filesystem::temp_directory_path() / "rc_ckpt_file_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "a.ckpt").string();
  {
    std::ofstream(path) << "old";
  }
  write_checkpoint_file(path, sample_file());
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1);
  const core::Bundle g = read_checkpoint_file(path);
  EXPECT_EQ(g.text("config"), "hidden = 8\n# comment\n");
  EXPECT_EQ(g.source, path);
  // A write into a missing folder fails cleanly and creates nothing.
  EXPECT_THROW(write_checkpoint_file((dir / "no" / "b.ckpt").string(), sample_file()), rc::Error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rc::io
