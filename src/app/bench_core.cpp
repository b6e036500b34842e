// `reschunk bench infer --engine core`: the inference core (src/infer) on the blob exported from
// the benchmark's model (BatchNorm folded, as `reschunk export` writes it, unless --batchnorm keep),
// one thread, the caller's arena allocated once outside the timing.
// Times both entry points (median of --reps calls each): rc_predict, a whole call (argument and
// blob validation, checksum included, and the forward), printed as
// `infer engine=core batch=N threads=1 ms=X`; then rc_model_predict on a handle validated once
// by rc_model_init (argument checks and the forward), printed as
// `infer engine=core api=rc_model_predict batch=N threads=1 ms=X`.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <vector>

#include "app/bench_model.hpp"
#include "core/error.hpp"
#include "deploy/blob_writer.hpp"
#include "infer/reschunk_infer.h"

namespace rc::app {

int bench_infer_core(const model::ResChunk& model, const core::Tensor& x, int64_t warmup, int64_t reps, bool fold) {
  core::Bundle state;
  model.save_state(state);
  const std::vector<unsigned char> bytes =
      deploy::make_blob(model.config(), state, fold ? deploy::BatchNormStorage::fold : deploy::BatchNormStorage::keep);
  std::vector<uint64_t> blob_words(bytes.size() / 8 + 2);  // 8-byte aligned; + offset for 16
  unsigned char* blob = reinterpret_cast<unsigned char*>(blob_words.data());
  blob += (16 - reinterpret_cast<uintptr_t>(blob) % 16) % 16;
  std::memcpy(blob, bytes.data(), bytes.size());
  const int batch = int(x.dim(0));
  const size_t arena_bytes = rc_arena_bytes(blob, bytes.size(), batch);
  if (arena_bytes == 0) rc::fail("bench infer: the core refused the exported blob");
  std::vector<uint64_t> arena_words(arena_bytes / 8 + 2);
  unsigned char* arena = reinterpret_cast<unsigned char*>(arena_words.data());
  arena += (16 - reinterpret_cast<uintptr_t>(arena) % 16) % 16;
  std::vector<float> y(size_t(batch) * size_t(model.config().nodes()) * size_t(model.config().t_out));
  rc_model handle;
  const int init = rc_model_init(&handle, blob, bytes.size());
  if (init != RC_OK) rc::fail(std::string("bench infer: rc_model_init: ") + rc_error_string(init));
  // Median milliseconds of `reps` calls of `call` after `warmup` untimed ones.
  auto median_ms = [&](const char* what, auto&& call) {
    std::vector<double> ms;
    for (int64_t i = 0; i < warmup + reps; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      const int rc = call();
      const double t = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (rc != RC_OK) rc::fail(std::string("bench infer: ") + what + ": " + rc_error_string(rc));
      if (i >= warmup) ms.push_back(t);
    }
    std::sort(ms.begin(), ms.end());
    const size_t n = ms.size();
    return n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
  };
  const double whole = median_ms("rc_predict", [&] { return rc_predict(blob, bytes.size(), arena, arena_bytes, x.data(), batch, y.data()); });
  std::printf("infer engine=core batch=%d threads=1 ms=%.2f\n", batch, whole);
  const double validated = median_ms("rc_model_predict", [&] { return rc_model_predict(&handle, arena, arena_bytes, x.data(), batch, y.data()); });
  std::printf("infer engine=core api=rc_model_predict batch=%d threads=1 ms=%.2f\n", batch, validated);
  return 0;
}

}  // namespace rc::app
