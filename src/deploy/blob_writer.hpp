// Packaging a trained model for the inference core (src/infer): the weights blob of
// docs/blob_format.md, the same bytes as a C array for flash, and a readable summary of a blob
// (reschunk export --format blob|c-array [--batchnorm fold|keep], reschunk inspect M.rcb). Host-side code: it may
// allocate and throw rc::Error; the core that reads the blob does neither.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/bundle.hpp"
#include "infer/blob_format.hpp"
#include "infer/blob_view.hpp"
#include "model/config.hpp"

namespace rc::deploy {

// Reference (state-dict) name of blob tensor (layer, role) for a trunk of this layout. In a
// folded blob roles 3 and 4 are derived tensors, named after their BatchNorm module:
// "gc_block_1.0.bn1.scale", "gc_block_1.0.bn1.shift" (not state-dict names).
std::string blob_tensor_name(const infer::TrunkLayout& layout, uint32_t layer, uint32_t role, bool folded = false);

// How the blob stores each eval-mode BatchNorm (docs/blob_format.md):
//   keep: weight, bias, running_mean, running_var (version 1; the core's prediction equals the
//         full model's bit for bit);
//   fold: scale = weight / sqrt(running_var + eps), shift = bias - running_mean * scale, each
//         computed in double and rounded once to float32 (version 2, flag kFlagBnFolded; half the
//         BatchNorm bytes, no square root per call; differs from the model by float32 rounding).
enum class BatchNormStorage { keep, fold };

// The blob for `cfg` from a state dict under the reference names (un-prefixed, as
// ResChunk::save_state writes it): every tensor pred_1 needs must be there with its shape and
// finite values (rc::Error naming the entry otherwise), and, to fold, running_var + eps > 0.
std::vector<unsigned char> make_blob(const model::Config& cfg, const core::Bundle& state,
                                     BatchNormStorage bn = BatchNormStorage::keep);

// C source defining `const unsigned char SYMBOL[N]` (16-byte aligned, GCC/Clang attribute) and
// `const size_t SYMBOL_bytes`, holding exactly the blob's bytes.
std::string blob_c_array(const std::vector<unsigned char>& blob, const std::string& symbol);
// rc::Error unless `symbol` can name a C array: a C identifier (letters, digits, '_', not starting
// with a digit), no C23 keyword or size_t, not reserved to the implementation (_X, __x).
void check_c_identifier(const std::string& symbol);

// A blob the inference core accepts, in a 16-byte aligned copy of its bytes (RC_BLOB_ALIGN; a
// vector's data may not be) that `view` points into. rc::Error "WHERE: <the core's error>: <field>"
// if the core refuses the bytes.
struct CheckedBlob {
  std::vector<uint64_t> words;
  infer::BlobView view;
};
CheckedBlob check_blob(const std::vector<unsigned char>& bytes, const std::string& where);

// Multi-line summary: configuration, chunk lengths, sizes, checksum, footprint (arena bytes
// at batch 1 and 128), per-tensor table. rc::Error naming `source` if the blob is invalid.
std::string describe_blob(const std::vector<unsigned char>& blob, const std::string& source);

}  // namespace rc::deploy
