// Checkpoints are little-endian on every host (docs/checkpoint_format.md): the bytes of a small
// file, written out here field by field, must be exactly what the encoder produces and must
// decode to the same values. The s390x cross test runs this on a big-endian host.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "io/checkpoint_file.hpp"

namespace rc::io {
namespace {

void put(std::vector<uint8_t>& b, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) b.push_back(uint8_t(v >> (8 * i)));
}

TEST(CheckpointByteOrder, BytesAreLittleEndianOnEveryHost) {
  core::Bundle f;
  f.set("x", core::Tensor({2}, std::vector<float>{1.0f, -2.5f}));  // 0x3F800000, 0xC0200000
  f.set_i64_scalar("n", -2);
  std::vector<uint8_t> want;
  for (char c : {'R', 'C', 'H', 'K', 'P', 'T', '\r', '\n'}) want.push_back(uint8_t(c));
  put(want, 1, 4);            // version
  put(want, 0x0A0B0C0D, 4);   // byte-order mark
  const size_t total_at = want.size();
  put(want, 0, 8);            // total size, filled in below
  put(want, 2, 8);            // entries
  put(want, 1, 4), want.push_back('x'), want.push_back(1), want.push_back(1), put(want, 0, 2), put(want, 2, 8);
  put(want, 0x3F800000, 4), put(want, 0xC0200000, 4);
  put(want, 1, 4), want.push_back('n'), want.push_back(2), want.push_back(0), put(want, 0, 2);
  put(want, uint64_t(int64_t(-2)), 8);
  const uint64_t total = want.size() + 4;
  for (int i = 0; i < 8; ++i) want[total_at + size_t(i)] = uint8_t(total >> (8 * i));
  put(want, crc32(want.data(), want.size()), 4);

  EXPECT_EQ(encode_checkpoint(f), want);
  const core::Bundle g = decode_checkpoint(want, "handmade");
  EXPECT_EQ(g.f32("x")[0], 1.0f);
  EXPECT_EQ(g.f32("x")[1], -2.5f);
  EXPECT_EQ(g.i64_scalar("n"), -2);
}

}  // namespace
}  // namespace rc::io
