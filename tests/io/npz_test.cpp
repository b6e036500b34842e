// Tests for the .npz writer / reader: a .npy file's bytes written out by hand from NumPy's format
// description (numpy.lib.format, NEP 1), a zip local header's fields by hand from the zip
// specification, exact round trips of float32 bit patterns and int64 extremes, and every class of
// malformed archive or .npy refused with the entry's name.
#include "io/npz.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "io/checkpoint_file.hpp"
#include "support/bundle_equal.hpp"

namespace rc::io {
namespace {

using core::Bundle;
using core::IntTensor;
using core::Tensor;

std::string bytes(std::initializer_list<int> v) {
  std::string s;
  for (int b : v) s += static_cast<char>(b);
  return s;
}

void expect_error(const std::string& npz, std::initializer_list<std::string> needles) {
  try {
    parse_npz(npz, "bad.npz");
    ADD_FAILURE() << "accepted";
  } catch (const rc::Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("bad.npz: ", 0), 0u) << what;
    for (const std::string& n : needles) EXPECT_NE(what.find(n), std::string::npos) << "message: " << what << "\nmissing: " << n;
  }
}

// A one-entry archive "a.npy" with the given .npy bytes, laid out by hand (stored, CRC filled in).
std::string one_entry_zip(const std::string& npy, int method = 0) {
  const uint32_t crc = crc32(reinterpret_cast<const uint8_t*>(npy.data()), npy.size());
  auto le = [](uint64_t v, int n) {
    std::string s;
    for (int i = 0; i < n; ++i) s += static_cast<char>((v >> (8 * i)) & 0xFF);
    return s;
  };
  const std::string local = "PK" + bytes({3, 4}) + le(20, 2) + le(0, 2) + le(static_cast<uint64_t>(method), 2) + le(0, 4) + le(crc, 4) +
                            le(npy.size(), 4) + le(npy.size(), 4) + le(5, 2) + le(0, 2) + "a.npy";
  const std::string central = "PK" + bytes({1, 2}) + le(20, 2) + le(20, 2) + le(0, 2) + le(static_cast<uint64_t>(method), 2) + le(0, 4) +
                              le(crc, 4) + le(npy.size(), 4) + le(npy.size(), 4) + le(5, 2) + le(0, 6) + le(0, 2) + le(0, 4) + le(0, 4) +
                              "a.npy";
  const std::string end = "PK" + bytes({5, 6}) + le(0, 4) + le(1, 2) + le(1, 2) + le(central.size(), 4) +
                          le(local.size() + npy.size(), 4) + le(0, 2);
  return local + npy + central + end;
}

// float32 [1, -2], shape (2,). NumPy's format: magic "\x93NUMPY", version 1 0, header length as
// little-endian uint16, the dict as a Python literal, padded with spaces and a final '\n' so that
// 10 + header length is a multiple of 64. The dict is 57 characters, so the header is 118 bytes
// (57 + 60 spaces + '\n') and the data start at byte 128; 1.0f is 0x3F800000, -2.0f 0xC0000000.
const std::string kTinyNpy = std::string("\x93NUMPY") + bytes({1, 0, 118, 0}) +
                             "{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }" + std::string(60, ' ') + "\n" +
                             bytes({0x00, 0x00, 0x80, 0x3F, 0x00, 0x00, 0x00, 0xC0});

TEST(Npz, NpyBytesFollowNumpyFormatSpec) {
  const std::string npy = format_npy(Tensor({2}, {1.0f, -2.0f}), "a");
  EXPECT_EQ(npy.size(), 136u);
  EXPECT_EQ(npy, kTinyNpy);
  // int64 scalar 258: shape (), 8 bytes 02 01 00 .. 00 after a 64-byte-aligned header.
  const std::string dict = "{'descr': '<i8', 'fortran_order': False, 'shape': (), }";
  ASSERT_EQ(dict.size(), 55u);
  const std::string want = std::string("\x93NUMPY") + bytes({1, 0, 118, 0}) + dict + std::string(62, ' ') + "\n" +
                           bytes({2, 1, 0, 0, 0, 0, 0, 0});
  EXPECT_EQ(format_npy(IntTensor({}, std::vector<int64_t>{258}), "s"), want);
  // Two dimensions: "(2, 3)".
  EXPECT_NE(format_npy(Tensor({2, 3}), "m").find("'shape': (2, 3), }"), std::string::npos);
}

TEST(Npz, ZipHeadersFollowZipSpec) {
  Bundle b;
  b.set("a", Tensor({2}, {1.0f, -2.0f}));
  const std::string z = format_npz(b);
  const std::string hand = one_entry_zip(kTinyNpy);
  // Everything but the date fields (local header byte 12, central record byte 14: the writer dates
  // entries 1980-01-01, 0x0021) as laid out by hand.
  const size_t central_date = 30 + 5 + kTinyNpy.size() + 14;
  ASSERT_GT(z.size(), central_date);
  EXPECT_EQ(z[12], '\x21');
  EXPECT_EQ(z[central_date], '\x21');
  std::string z_undated = z;
  z_undated[12] = 0;
  z_undated[central_date] = 0;
  EXPECT_EQ(z_undated, hand);
  const Bundle back = parse_npz(hand, "hand.npz");
  ASSERT_EQ(back.names(), std::vector<std::string>{"a"});
  EXPECT_EQ(back.f32("a").values(), (std::vector<float>{1.0f, -2.0f}));
}

TEST(Npz, RoundTripIsBitExact) {
  Bundle b;
  const float qnan_payload = [] {
    float f;
    const uint32_t bits = 0x7FC01234u;
    std::memcpy(&f, &bits, 4);
    return f;
  }();
  b.set("model.w", Tensor({2, 3}, {-0.0f, std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::infinity(),
                                   -std::numeric_limits<float>::max(), qnan_payload, 0.1f}));
  b.set("s", Tensor::scalar(3.5f));
  b.set("empty", Tensor({0, 4}));
  b.set("n.num_batches_tracked", IntTensor({3}, std::vector<int64_t>{std::numeric_limits<int64_t>::min(), -1,
                                                                      std::numeric_limits<int64_t>::max()}));
  const Bundle back = parse_npz(format_npz(b), "x.npz");
  ASSERT_EQ(back.names(), b.names());
  for (const std::string& n : b.names()) rc::testing::expect_entry_bits_equal(b, back, n);
  Bundle text;
  text.set_text("t", "hello");
  EXPECT_THROW(format_npz(text), rc::Error);
}

TEST(Npz, RefusesMalformedArchives) {
  const std::string good = one_entry_zip(kTinyNpy);
  expect_error("PK", {"not an .npz"});
  expect_error(std::string(100, 'x'), {"no end-of-central-directory"});
  std::string bad_crc = good;
  bad_crc[30 + 5 + 130] ^= 1;  // a data byte
  expect_error(bad_crc, {"'a.npy'", "CRC-32"});
  expect_error(one_entry_zip(kTinyNpy, 8), {"'a.npy'", "compressed"});
  std::string cut = good;  // the central directory's offset points past the end
  cut[cut.size() - 3] = '\x7F';
  expect_error(cut, {"central directory"});
  std::string local_off = good;  // the record's local header offset (central record byte 42)
  local_off[30 + 5 + kTinyNpy.size() + 42] = 9;
  expect_error(local_off, {"'a.npy'", "local file header"});
}

TEST(Npz, RefusesMalformedNpy) {
  auto with_header = [](const std::string& dict, const std::string& data) {
    std::string h = dict;
    h.append((64 - (10 + h.size() + 1) % 64) % 64, ' ');
    h += '\n';
    return std::string("\x93NUMPY") + bytes({1, 0, static_cast<int>(h.size()), 0}) + h + data;
  };
  const std::string eight(8, '\0');
  expect_error(one_entry_zip("not numpy at all"), {"'a.npy'", "magic"});
  expect_error(one_entry_zip(with_header("{'descr': '<f8', 'fortran_order': False, 'shape': (1,), }", eight)), {"'a.npy'", "'<f8'"});
  expect_error(one_entry_zip(with_header("{'descr': '>f4', 'fortran_order': False, 'shape': (2,), }", eight)), {"'a.npy'", "'>f4'"});
  expect_error(one_entry_zip(with_header("{'descr': '<f4', 'fortran_order': False, 'shape': (3,), }", eight)),
               {"'a.npy'", "shape [3]", "8 data bytes"});
  expect_error(one_entry_zip(with_header("{'descr': '<f4', 'fortran_order': False, 'shape': (99999999999, 99999999999), }", eight)),
               {"'a.npy'", "does not match"});
  expect_error(one_entry_zip(with_header("{'descr': '<f4', 'fortran_order': True, 'shape': (1, 2), }", eight)), {"fortran_order True"});
  expect_error(one_entry_zip(with_header("{'descr': '<f4', 'shape': (2,), }", eight)), {"'a.npy'", "'fortran_order'"});
  expect_error(one_entry_zip(with_header("{'descr': '<f4', 'fortran_order': False, 'shape': (-2,), }", eight)), {"non-negative"});
  std::string long_header = kTinyNpy;
  long_header[8] = '\xFF';  // header length 0x00FF > the entry
  expect_error(one_entry_zip(long_header), {"'a.npy'", "header length 255"});
  std::string v4 = kTinyNpy;
  v4[6] = 4;
  expect_error(one_entry_zip(v4), {"'a.npy'", "version 4.0"});
}

}  // namespace
}  // namespace rc::io
