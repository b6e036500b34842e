// Bit-for-bit comparison of two bundles' f32 / i64 entries, for round-trip tests of file formats.
#pragma once

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "core/bundle.hpp"

namespace rc::testing {

// Expects `got` to hold entry `name` of `want` with the same type, shape and bits.
inline void expect_entry_bits_equal(const core::Bundle& want, const core::Bundle& got, const std::string& name) {
  ASSERT_TRUE(got.has(name)) << name;
  ASSERT_EQ(got.type(name), want.type(name)) << name;
  if (want.type(name) == core::EntryType::F32) {
    const core::Tensor &a = want.f32(name), &b = got.f32(name);
    ASSERT_EQ(b.shape(), a.shape()) << name;
    EXPECT_EQ(std::memcmp(a.data(), b.data(), 4 * static_cast<size_t>(a.numel())), 0) << name;
  } else {
    ASSERT_EQ(got.i64(name).shape(), want.i64(name).shape()) << name;
    EXPECT_EQ(got.i64(name).values(), want.i64(name).values()) << name;
  }
}

}  // namespace rc::testing
