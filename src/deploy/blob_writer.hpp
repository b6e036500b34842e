// Packaging a trained model for the inference core (src/infer): the weights blob of
// docs/blob_format.md, the same bytes as a C array for flash, and a readable summary of a blob
// (reschunk export --format blob|c-array, reschunk inspect M.rcb). Host-side code: it may
// allocate and throw rc::Error; the core that reads the blob does neither.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/bundle.hpp"
#include "model/config.hpp"

namespace rc::deploy {

// Reference (state-dict) name of blob tensor (layer, role) for a model with n chunks.
std::string blob_tensor_name(uint32_t n_chunks, uint32_t layer, uint32_t role);

// The blob for `cfg` from a state dict under the reference names (un-prefixed, as
// ResChunk::save_state writes it): every tensor pred_1 needs must be there with its shape and
// finite values (rc::Error naming the entry otherwise). Nothing is folded.
std::vector<unsigned char> make_blob(const model::Config& cfg, const core::Bundle& state);

// C source defining `const unsigned char SYMBOL[N]` (16-byte aligned, GCC/Clang attribute) and
// `const size_t SYMBOL_bytes`, holding exactly the blob's bytes.
std::string blob_c_array(const std::vector<unsigned char>& blob, const std::string& symbol);

// Multi-line summary: configuration, chunk lengths, sizes, checksum, footprint (arena bytes
// at batch 1 and 128), per-tensor table. rc::Error naming `source` if the blob is invalid.
std::string describe_blob(const std::vector<unsigned char>& blob, const std::string& source);

}  // namespace rc::deploy
