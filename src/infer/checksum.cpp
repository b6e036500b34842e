// Fletcher-style blob checksum (see checksum.hpp; definition in docs/blob_format.md).
#include "infer/checksum.hpp"

#include "infer/blob_format.hpp"

namespace rc::infer {

uint64_t blob_checksum(const unsigned char* data, size_t bytes) {
  constexpr int kLanes = 8;
  uint64_t a[kLanes] = {}, b[kLanes] = {};
  const size_t words = bytes / 4;
  const size_t full = words / kLanes * kLanes;
  size_t i = 0;
  for (; i < full; i += kLanes) {
    const unsigned char* p = data + 4 * i;
    for (int j = 0; j < kLanes; ++j) {  // independent lanes: vectorised
      a[j] += load_u32(p + 4 * j);
      b[j] += a[j];
    }
  }
  for (int j = 0; i < words; ++i, ++j) {
    a[j] += load_u32(data + 4 * i);
    b[j] += a[j];
  }
  uint64_t h = 14695981039346656037ull;  // FNV-1a offset basis, prime 2^40 + 2^8 + 0xb3
  for (int j = 0; j < kLanes; ++j) {
    h = (h ^ a[j]) * 1099511628211ull;
    h = (h ^ b[j]) * 1099511628211ull;
  }
  return h;
}

}  // namespace rc::infer
