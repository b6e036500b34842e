// Blob-backed Predictor (see blob_predictor.hpp): the inference core through its C API.
#include "eval/blob_predictor.hpp"

#include <cstring>
#include <limits>

#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/quote.hpp"
#include "infer/blob_view.hpp"
#include "model/resources.hpp"

namespace rc::eval {

namespace {

// docs/blob_format.md: bytes 0-7 are the magic, bytes 8-11 the u32 version (little-endian).
constexpr unsigned char kMagic[8] = {'R', 'C', 'B', 'L', 'O', 'B', '\r', '\n'};

// A pointer into `words` that is RC_BLOB_ALIGN-aligned, with `bytes` usable bytes after it
// (the vector holds two spare words for the shift).
unsigned char* aligned_bytes(std::vector<uint64_t>& words, size_t bytes) {
  static_assert(RC_BLOB_ALIGN == 16 && RC_ARENA_ALIGN == 16, "aligned_bytes assumes 16-byte alignment");
  if (words.size() < (bytes + 7) / 8 + 2) words.assign((bytes + 7) / 8 + 2, 0);
  auto* p = reinterpret_cast<unsigned char*>(words.data());
  const auto addr = reinterpret_cast<uintptr_t>(p);
  return p + (16 - addr % 16) % 16;
}

}  // namespace

BlobPredictor::BlobPredictor(const std::string& path) : source_(path) {
  const std::string bytes = core::read_input_file(path, "a weights blob (.rcb, reschunk export --format blob)");
  if (bytes.size() < 12 || std::memcmp(bytes.data(), kMagic, 8) != 0)
    fail(core::shown_path(path) + ": not a ResChunk weights blob (expected the magic \"RCBLOB\\r\\n\" written by "
         "`reschunk export --format blob`)");
  version_ = 0;
  for (int i = 0; i < 4; ++i) version_ |= uint32_t(static_cast<unsigned char>(bytes[8 + i])) << (8 * i);
  blob_bytes_ = bytes.size();
  unsigned char* dst = aligned_bytes(blob_words_, blob_bytes_);
  std::memcpy(dst, bytes.data(), blob_bytes_);
  const int code = rc_blob_info(blob(), blob_bytes_, &info_);
  if (code != RC_OK) {
    // The same validation once more, for the name of the field that is wrong (if it has one).
    infer::BlobView view;
    const char* detail = nullptr;
    infer::parse_blob(blob(), blob_bytes_, &view, &detail);
    fail(core::shown_path(path) + ": the weights blob fails validation: " + rc_error_string(code) +
         (detail ? std::string(": ") + detail : std::string()) + " (error " +
         std::to_string(code) + "; the file says blob version " + std::to_string(version_) + ", this build's format version is " +
         std::to_string(RC_BLOB_VERSION) + "; re-export it with `reschunk export --format blob`)");
  }
  check_arena(1);  // refuse at load a blob whose single-window arena is already above the limit
}

size_t BlobPredictor::check_arena(int batch) const {
  const size_t arena_bytes = rc_arena_bytes(blob(), blob_bytes_, batch);
  if (arena_bytes == 0) fail(source_ + ": the inference core cannot size an arena for a batch of " + std::to_string(batch));
  // The blob, the arena and the output are held at once; the limit is model/resources.hpp's
  // (the machine's physical memory unless --memory-limit says otherwise, 0 = none).
  const double need = static_cast<double>(blob_bytes_) + static_cast<double>(arena_bytes) +
                      4.0 * info_.nodes * info_.t_out * batch;
  const uint64_t limit = model::memory_limit();
  if (limit != 0 && need > static_cast<double>(limit))
    fail(core::shown_path(source_) + ": the inference core needs " + model::format_bytes(need) + " for a batch of " +
         std::to_string(batch) + " (arena " + model::format_bytes(static_cast<double>(arena_bytes)) + ", blob " +
         model::format_bytes(static_cast<double>(blob_bytes_)) + "), more than the memory limit of " +
         model::format_bytes(static_cast<double>(limit)) + " (--memory-limit GIB raises it)");
  return arena_bytes;
}

const void* BlobPredictor::blob() const {
  auto* p = reinterpret_cast<const unsigned char*>(blob_words_.data());
  const auto addr = reinterpret_cast<uintptr_t>(p);
  return p + (16 - addr % 16) % 16;
}

std::string BlobPredictor::inference_note() const {
  return "inference core (rc_predict, src/infer) on weights blob version " + std::to_string(version_) + ": " +
         std::to_string(info_.joints) + " joints, " + std::to_string(info_.t_in) + " -> " + std::to_string(info_.t_out) +
         " frames, width " + std::to_string(info_.hidden) + ", " + std::to_string(info_.n_chunks) + " chunks";
}

std::string BlobPredictor::name() const { return "reschunk " + source_ + " [" + inference_note() + "]"; }

core::Tensor BlobPredictor::predict(const core::Tensor& observed, int64_t n_future) {
  const int64_t K = info_.nodes, T = info_.t_in, F = info_.t_out;
  if (observed.ndim() != 3 || observed.dim(1) != K || observed.dim(2) != T)
    fail(source_ + ": the model reads [B, " + std::to_string(K) + ", " + std::to_string(T) + "] (" +
         std::to_string(info_.joints) + " joints x 3, " + std::to_string(T) + " frames), got " + core::shape_str(observed.shape()));
  if (n_future < 1 || n_future > F)
    fail(source_ + ": the model predicts " + std::to_string(F) + " frames, " + std::to_string(n_future) + " were asked for");
  const int64_t B = observed.dim(0);
  if (B < 1 || B > std::numeric_limits<int>::max()) fail(source_ + ": batch of " + std::to_string(B) + " windows");
  const int batch = static_cast<int>(B);
  const size_t arena_bytes = check_arena(batch);
  void* arena = aligned_bytes(arena_words_, arena_bytes);
  core::Tensor y({B, K, F});
  const int code = rc_predict(blob(), blob_bytes_, arena, arena_bytes, observed.data(), batch, y.data());
  if (code != RC_OK) fail(source_ + ": the inference core refused the prediction: " + rc_error_string(code));
  return first_frames(y, n_future);
}

bool looks_like_blob(const std::string& path) {
  const std::string head = core::read_input_head(path, 8);  // never blocks on a FIFO
  return head.size() == 8 && std::memcmp(head.data(), kMagic, 8) == 0;
}

std::unique_ptr<BlobPredictor> try_make_blob_predictor(const std::string& spec) {
  const std::string suffix = ":deterministic";
  std::string path = spec;
  if (!looks_like_blob(path) && spec.size() > suffix.size() && spec.compare(spec.size() - suffix.size(), suffix.size(), suffix) == 0)
    path = spec.substr(0, spec.size() - suffix.size());
  if (!looks_like_blob(path)) return nullptr;
  return std::make_unique<BlobPredictor>(path);
}

}  // namespace rc::eval
