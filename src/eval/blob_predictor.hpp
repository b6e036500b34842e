// A weights blob (.rcb, docs/blob_format.md) as an evaluation Predictor (eval/predictor.hpp):
// observed [B, K, t_in] -> pred_1 [B, K, n_future], computed by the inference core (src/infer)
// through its public C API alone (reschunk_infer.h: rc_blob_info, rc_arena_bytes, rc_predict).
// This is how `reschunk eval / render --model M.rcb` and `reschunk predict --checkpoint M.rcb`
// run a shipped model: the core holds only the trunk pred_1 needs (paper Sec. 3.2-3.4, eval-mode
// BatchNorm), so it agrees with the checkpoint's prediction within the oracle's rule
// (docs/inference.md "Equivalence"). The file is validated once on loading (a failing blob is an
// rc::Error naming the file and the core's error) and again by the core on every call.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "eval/predictor.hpp"
#include "infer/reschunk_infer.h"

namespace rc::eval {

class BlobPredictor : public Predictor {
 public:
  // Reads and validates the blob file (rc::Error naming `path`: missing file, not a blob,
  // validation failure with the core's own description).
  explicit BlobPredictor(const std::string& path);

  std::string name() const override;  // "reschunk FILE [inference core: ...]"
  int64_t observed_frames() const override { return info_.t_in; }
  // The core runs serially; 32 windows keep the arena near 16 MB for the paper configuration.
  int64_t preferred_batch() const override { return 32; }
  core::Tensor predict(const core::Tensor& observed, int64_t n_future) override;

  const rc_info& info() const { return info_; }
  uint32_t version() const { return version_; }  // the blob format version the file records
  std::string inference_note() const;             // "inference core (rc_predict) on weights blob version N"

 private:
  const void* blob() const;
  // The arena bytes for `batch` windows; rc::Error when the blob, that arena and the output
  // exceed model::memory_limit().
  size_t check_arena(int batch) const;
  std::string source_;
  rc_info info_{};
  uint32_t version_ = 0;
  size_t blob_bytes_ = 0;
  std::vector<uint64_t> blob_words_;   // the file's bytes, 16-byte aligned inside (RC_BLOB_ALIGN)
  std::vector<uint64_t> arena_words_;  // the core's arena, grown to the largest batch seen
};

// True if the file starts with the blob magic "RCBLOB\r\n" (how the --model factory recognises one).
bool looks_like_blob(const std::string& path);
// Null when `spec` is not a blob file (so the factory can try other models); rc::Error when it
// is one but fails validation. "FILE:deterministic" is accepted too (the core is always the
// deterministic trunk-only path).
std::unique_ptr<BlobPredictor> try_make_blob_predictor(const std::string& spec);

}  // namespace rc::eval
