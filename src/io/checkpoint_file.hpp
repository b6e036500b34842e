// The checkpoint file format: a core::Bundle (named f32 / i64 / u64 arrays and UTF-8 texts) in a
// versioned little-endian binary file with a CRC-32 trailer (docs/checkpoint_format.md). This
// file only knows bytes and names; what the names mean (model state, Adam moments, RNG and
// sampler state) is run/checkpoint.hpp and train/trainer.cpp.
//
// Reading refuses, with a message naming the file and the problem, anything that is not exactly
// a complete, uncorrupted file of a version this build reads. Writing goes to a temporary file
// that is renamed into place, so an interrupted write never leaves a truncated checkpoint.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/bundle.hpp"

namespace rc::io {

inline constexpr char kCheckpointMagic[8] = {'R', 'C', 'H', 'K', 'P', 'T', '\r', '\n'};
inline constexpr uint32_t kCheckpointVersion = 1;
inline constexpr uint32_t kByteOrderMark = 0x0A0B0C0Du;

// CRC-32 (IEEE 802.3 polynomial, reflected, as zlib's crc32): crc32(data, n) of "123456789" is
// 0xCBF43926. `crc` continues a previous value.
uint32_t crc32(const uint8_t* data, size_t n, uint32_t crc = 0);

// Every entry type is stored; a bundle with comments is refused (they would be lost).
std::vector<uint8_t> encode_checkpoint(const core::Bundle& file);
// `source` names the bytes in error messages.
core::Bundle decode_checkpoint(const std::vector<uint8_t>& bytes, const std::string& source);

void write_checkpoint_file(const std::string& path, const core::Bundle& file);  // io/atomic_file.hpp
core::Bundle read_checkpoint_file(const std::string& path);

}  // namespace rc::io
