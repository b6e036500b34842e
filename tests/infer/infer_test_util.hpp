// Helpers for the inference-core tests: a blob from an oracle bundle's trained (after.) state,
// an aligned buffer for blobs and arenas, and the oracle's comparison rule.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/bundle.hpp"
#include "deploy/blob_writer.hpp"
#include "infer/reschunk_infer.h"
#include "model/reschunk.hpp"

namespace rc::infer::testing {

// 16-byte aligned bytes (std::vector<unsigned char> guarantees only malloc's alignment).
struct Aligned {
  std::vector<uint64_t> words;
  size_t bytes = 0;
  Aligned() = default;
  explicit Aligned(size_t n) : words((n + 7) / 8 + 2, 0), bytes(n) {}
  explicit Aligned(const std::vector<unsigned char>& v) : Aligned(v.size()) {
    if (!v.empty()) std::memcpy(data(), v.data(), v.size());  // memcpy from an empty vector's null data() is UB
  }
  unsigned char* data() {
    auto p = reinterpret_cast<uintptr_t>(words.data());
    return reinterpret_cast<unsigned char*>(words.data()) + (16 - p % 16) % 16;
  }
};

// The model of a bundle loaded from `prefix` state, and its blob (BatchNorm kept: version 1,
// unless `bn` says fold).
struct BundleModel {
  model::Config cfg;
  model::ResChunk model;
  std::vector<unsigned char> blob;
  BundleModel(const core::Bundle& b, const std::string& prefix,
              deploy::BatchNormStorage bn = deploy::BatchNormStorage::keep)
      : cfg(model::config_from_bundle(b)), model(cfg, 0) {
    model.load_state(b, prefix);
    core::Bundle state;
    state.source = b.source;
    model.save_state(state);
    blob = deploy::make_blob(cfg, state, bn);
  }
};

// y = rc_predict(blob, x) with an arena of rc_arena_bytes(); empty if the core refuses.
inline std::vector<float> core_predict(const std::vector<unsigned char>& bytes, const float* x, int batch) {
  Aligned blob(bytes);
  rc_info info{};
  if (rc_blob_info(blob.data(), blob.bytes, &info) != RC_OK) return {};
  Aligned arena(rc_arena_bytes(blob.data(), blob.bytes, batch));
  std::vector<float> y(size_t(batch) * size_t(info.nodes) * size_t(info.t_out));
  if (rc_predict(blob.data(), blob.bytes, arena.data(), arena.bytes, x, batch, y.data()) != RC_OK) return {};
  return y;
}

// The oracle's rule (compare_bundle.py): max|a - e| <= factor * err + rtol * max|e|.
inline ::testing::AssertionResult within_oracle_rule(const float* actual, const core::Tensor& expected, double err,
                                                     double factor = 20.0, double rtol = 1e-6) {
  double worst = 0.0, emax = 0.0;
  int64_t at = 0;
  for (int64_t i = 0; i < expected.numel(); ++i) {
    emax = std::max(emax, std::fabs(double(expected[i])));
    const double d = std::fabs(double(actual[i]) - double(expected[i]));
    if (!(d <= worst)) worst = d, at = i;  // NaN counts as worst
  }
  const double tol = factor * err + rtol * emax;
  if (worst <= tol) return ::testing::AssertionSuccess() << "max abs " << worst << " <= tol " << tol;
  return ::testing::AssertionFailure() << "max abs " << worst << " > tol " << tol << " at " << at << " (actual "
                                       << actual[at] << ", expected " << expected[at] << ")";
}

}  // namespace rc::infer::testing
