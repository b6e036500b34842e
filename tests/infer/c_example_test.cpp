// The documented C example (docs/examples/infer_example.c, built by `make test` with the C
// compiler, the header and libreschunk_infer.a + -lm only) run on a blob exported from a golden
// bundle's trained state: it must write exactly the prediction rc_predict gives in this process,
// which the equivalence tests tie to the oracle. RESCHUNK_INFER_EXAMPLE names the program
// (default: build/infer_example; cross builds pass a qemu wrapper).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <sys/wait.h>

#include "io/tns.hpp"
#include "infer/reschunk_infer.h"
#include "infer_test_util.hpp"
#include "motion/temp_dir.hpp"
#include "support/paths.hpp"

namespace rc::infer {
namespace {

void write_bytes(const std::string& path, const void* data, size_t n) {
  std::ofstream f(path, std::ios::binary);
  f.write(static_cast<const char*>(data), std::streamsize(n));
  ASSERT_TRUE(f.good()) << path;
}

std::vector<float> read_floats(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<float> v(bytes.size() / sizeof(float));
  std::memcpy(v.data(), bytes.data(), v.size() * sizeof(float));
  return v;
}

TEST(InferCExample, PredictsWhatTheLibraryPredicts) {
  const std::string exe =
      rc::testing::env_or("RESCHUNK_INFER_EXAMPLE", rc::testing::source_dir() + "/build/infer_example");
  RC_REQUIRE_PATH(exe);
  const core::Bundle b = io::read_tns(rc::testing::golden_dir() + "/j5_t9_n4.tns");
  testing::BundleModel bm(b, "after.");
  const core::Tensor& x = b.f32("x");
  const int batch = int(x.dim(0));
  rc::testing::TempDir dir;
  write_bytes(dir.file("m.rcb"), bm.blob.data(), bm.blob.size());
  write_bytes(dir.file("x.f32"), x.data(), size_t(x.numel()) * sizeof(float));
  const std::string cmd = "'" + exe + "' '" + dir.file("m.rcb") + "' '" + dir.file("x.f32") + "' '" + dir.file("y.f32") +
                          "' " + std::to_string(batch) + " > '" + dir.file("log.txt") + "' 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(status >= 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
  const std::vector<float> y = read_floats(dir.file("y.f32"));

  testing::Aligned blob(bm.blob);
  testing::Aligned arena(rc_arena_bytes(blob.data(), blob.bytes, batch));
  std::vector<float> expect(size_t(batch) * bm.cfg.nodes() * bm.cfg.t_out);
  ASSERT_EQ(rc_predict(blob.data(), blob.bytes, arena.data(), arena.bytes, x.data(), batch, expect.data()), RC_OK);
  ASSERT_EQ(y.size(), expect.size());
  for (size_t i = 0; i < y.size(); ++i) ASSERT_EQ(y[i], expect[i]) << "value " << i;

  // Bad input: a truncated blob is reported with the library's message and exit status 2.
  write_bytes(dir.file("cut.rcb"), bm.blob.data(), bm.blob.size() / 2);
  const std::string bad = "'" + exe + "' '" + dir.file("cut.rcb") + "' '" + dir.file("x.f32") + "' '" +
                          dir.file("y2.f32") + "' 1 > '" + dir.file("log2.txt") + "' 2>&1";
  const int st2 = std::system(bad.c_str());
  ASSERT_TRUE(st2 >= 0 && WIFEXITED(st2));
  EXPECT_EQ(WEXITSTATUS(st2), 2);
  std::ifstream log(dir.file("log2.txt"));
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find(rc_error_string(RC_ERR_TRUNCATED)), std::string::npos) << text;
  EXPECT_FALSE(std::filesystem::exists(dir.file("y2.f32")));

  // The output is written under a temporary name and renamed: nothing of it is left behind, and
  // an unwritable destination is an error (status 2) that leaves no file.
  EXPECT_FALSE(std::filesystem::exists(dir.file("y.f32.partial")));
  const std::string nowhere = dir.file("missing") + "/y3.f32";
  const std::string unwritable = "'" + exe + "' '" + dir.file("m.rcb") + "' '" + dir.file("x.f32") + "' '" + nowhere +
                                 "' " + std::to_string(batch) + " > '" + dir.file("log3.txt") + "' 2>&1";
  const int st3 = std::system(unwritable.c_str());
  ASSERT_TRUE(st3 >= 0 && WIFEXITED(st3));
  EXPECT_EQ(WEXITSTATUS(st3), 2);
  EXPECT_FALSE(std::filesystem::exists(nowhere));
  EXPECT_FALSE(std::filesystem::exists(nowhere + ".partial"));
}

}  // namespace
}  // namespace rc::infer
