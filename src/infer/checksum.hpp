// The blob checksum (docs/blob_format.md "Checksum"): a Fletcher-style sum over the blob's
// little-endian 32-bit words in 8 interleaved lanes, folded to 64 bits with FNV-1a.
//
// Why not CRC-32 as in checkpoints: rc_predict verifies the whole blob on every call (nothing is
// kept between calls), and for the 23 MB paper model a table CRC-32 would cost more than the
// prediction itself; these sums are additions only, which every target vectorises. It detects
// accidental corruption (any single changed word, truncation, reordering), not tampering.
#pragma once

#include <cstddef>
#include <cstdint>

namespace rc::infer {

// bytes % 8 == 0 (the checksummed part of a blob always is).
uint64_t blob_checksum(const unsigned char* data, size_t bytes);

}  // namespace rc::infer
