// Little-endian integers in byte buffers, the same bytes on every host (checkpoints, .npz).
#pragma once

#include <cstdint>

namespace rc::io {

// Appends the low `bytes` bytes of v to `out` (a std::string or std::vector of bytes), least
// significant first.
template <class Bytes>
void append_le(Bytes& out, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<typename Bytes::value_type>((v >> (8 * i)) & 0xFFu));
}

// The `bytes`-byte little-endian unsigned integer that starts at p.
inline uint64_t load_le(const unsigned char* p, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<uint64_t>(p[i]) << (8 * i);
  return v;
}

}  // namespace rc::io
