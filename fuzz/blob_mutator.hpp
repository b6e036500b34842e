// fuzz_blob's structure-aware mutator (LLVMFuzzerCustomMutator, docs/fuzzing.md). A byte-level
// mutation almost never gets past the blob's checksum, and almost never writes a 64-bit offset
// that makes `offset + bytes` wrap; this mutator knows the layout (infer/blob_format.hpp):
//   - it writes one header field, chunk length or directory field (layer, role, dims, offset)
//     with a value chosen for the checks it meets: 0, 1, small, the field's neighbours, 2^31,
//     2^32 and 2^64 minus a little, the tensor's own byte size subtracted from 2^64 or 2^32
//     (so that `offset + size` wraps to a small number), another entry's offset;
//   - or it leaves the structure to libFuzzer's own byte mutations (LLVMFuzzerMutate);
// and then recomputes the checksum at the total size the header records (when that lies inside
// the bytes), so each mutated blob is one the reader checks field by field. The first byte is the
// harness's mode byte and is mutated rarely.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "infer/blob_format.hpp"
#include "infer/checksum.hpp"

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

namespace rc::fuzz {

// A value near a boundary for a field whose current value is `now` and whose tensor (for a
// directory offset) spans `span` bytes.
inline uint64_t boundary_value(std::mt19937_64& rng, uint64_t now, uint64_t span, bool wide) {
  const uint64_t small = rng() % 33;
  const uint64_t top = wide ? ~uint64_t{0} : uint64_t{0xFFFFFFFFu};
  switch (rng() % 12) {
    case 0: return small;
    case 1: return now + small;
    case 2: return now - small;
    case 3: return (uint64_t{1} << 31) - 16 + small;
    case 4: return (uint64_t{1} << 32) - small;
    case 5: return top - small;
    case 6: return uint64_t{0} - span + 16 * (rng() % 4);           // offset + span wraps to 0, 16, ...
    case 7: return (uint64_t{1} << 32) - span + 16 * (rng() % 4);   // the same in 32 bits
    case 8: return now * 2;
    case 9: return now << (1 + rng() % 32);
    case 10: return uint64_t{1} << (rng() % 64);
    default: return (top / 4) + small;  // a count times 4 (bytes per float) wraps
  }
}

// Writes the header's total size and the checksum, when the recorded total fits the bytes.
inline void reseal_blob(uint8_t* blob, size_t n) {
  using namespace rc::infer;
  if (n < kHeaderBytes + kTrailerBytes) return;
  const uint64_t total = load_u64(blob + hdr::total_bytes);
  if (total > n || total < kHeaderBytes + kTrailerBytes || total % 8 != 0) return;
  const std::vector<unsigned char> copy(blob, blob + total);  // blob_checksum reads bytes, any alignment
  store_u64(blob + total - kTrailerBytes, blob_checksum(copy.data(), size_t(total - kTrailerBytes)));
}

// One semantic mutation of the blob in place; false when the blob is too short to have fields.
inline bool mutate_blob_field(std::mt19937_64& rng, uint8_t* b, size_t n) {
  using namespace rc::infer;
  if (n < kHeaderBytes + kTrailerBytes) return false;
  const uint32_t n_chunks = load_u32(b + hdr::n_chunks);
  const uint64_t dir = load_u32(b + hdr::dir_offset);
  const uint32_t n_tensors = load_u32(b + hdr::n_tensors);
  const bool has_dir = dir >= kHeaderBytes && dir < n && n_tensors > 0 && (n - dir) / kDirEntryBytes > 0;
  const uint64_t entries = has_dir ? std::min<uint64_t>(n_tensors, (n - dir) / kDirEntryBytes) : 0;
  const unsigned what = unsigned(rng() % 8);
  if (what < 4 && entries > 0) {  // a directory entry: most checks (and the reported wrap) live here
    uint8_t* e = b + dir + kDirEntryBytes * (rng() % entries);
    const uint64_t span = 4 * uint64_t(load_u32(e + 8)) * load_u32(e + 12);
    const unsigned field = unsigned(rng() % 6);
    if (field >= 3) {  // the offset, three times out of six
      uint64_t v = boundary_value(rng, load_u64(e + 16), span, true);
      if (rng() % 4 == 0) {  // another entry's offset (overlap, reordering)
        v = load_u64(b + dir + kDirEntryBytes * (rng() % entries) + 16);
      }
      store_u64(e + 16, rng() % 4 == 0 ? v : v & ~uint64_t{15});  // usually aligned: past the alignment check
    } else {
      const size_t at = field == 0 ? 8 : field == 1 ? 12 : size_t(4 * (rng() % 2));  // dims, or layer/role
      store_u32(e + at, uint32_t(boundary_value(rng, load_u32(e + at), span, false)));
    }
    return true;
  }
  if (what == 4 && n_chunks > 0 && n_chunks < 4096 && kHeaderBytes + 4 * uint64_t(n_chunks) <= n) {
    uint8_t* c = b + kHeaderBytes + 4 * (rng() % n_chunks);
    store_u32(c, uint32_t(boundary_value(rng, load_u32(c), 0, false)));
    return true;
  }
  // A header field: the u32 ones (joints .. n_tensors, directory and data offsets) or the total size.
  static constexpr size_t kU32Fields[] = {hdr::joints, hdr::nodes, hdr::t_in, hdr::t_out, hdr::hidden,
                                          hdr::n_chunks, hdr::flags, hdr::n_tensors, hdr::dir_offset,
                                          hdr::data_offset, hdr::version};
  const size_t k = rng() % (std::size(kU32Fields) + 1);
  if (k == std::size(kU32Fields)) {
    const uint64_t v = rng() % 2 ? (n & ~size_t{7}) - 8 * (rng() % 4) : boundary_value(rng, load_u64(b + hdr::total_bytes), 0, true);
    store_u64(b + hdr::total_bytes, v);
  } else {
    uint8_t* f = b + kU32Fields[k];
    store_u32(f, uint32_t(boundary_value(rng, load_u32(f), 0, false)));
  }
  return true;
}

// The mutator for inputs [mode byte][blob].
inline size_t mutate_blob_input(uint8_t* data, size_t size, size_t max_size, unsigned seed) {
  std::mt19937_64 rng(seed);
  if (size < 2 || rng() % 4 == 0) {  // libFuzzer's byte mutations (lengths, insertions, crossover with the dictionary)
    size = LLVMFuzzerMutate(data, size, max_size);
  } else {
    const unsigned rounds = 1 + unsigned(rng() % 3);
    for (unsigned r = 0; r < rounds; ++r) mutate_blob_field(rng, data + 1, size - 1);
    if (rng() % 16 == 0) data[0] ^= uint8_t(1u << (rng() % 3));
  }
  if (size >= 2) reseal_blob(data + 1, size - 1);
  return size;
}

}  // namespace rc::fuzz
