// `reschunk predict`, `import`, `export` on files: an H3.6M expmap clip in, 25 predicted frames at
// 25 Hz out equal to the library's prediction of the clip's last second; wrong skeleton and too
// short clips refused; an oracle bundle imported and exported again.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/motion_cli.hpp"
#include "io/tns.hpp"
#include "motion/csv_motion.hpp"
#include "motion/skeleton.hpp"
#include "run/checkpoint.hpp"
#include "eval/checkpoint_predictor.hpp"

namespace rc::testing {
namespace {

// The value of frame f, file column v, as written to the clip file (6 decimals).
double clip_value(int f, int v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", 0.2 * std::sin(0.05 * f * (1 + v % 7) + v));
  return std::stod(buf);
}

std::string expmap_clip(int frames, int values) {
  std::string s;
  char buf[64];
  for (int f = 0; f < frames; ++f) {
    for (int v = 0; v < values; ++v) {
      std::snprintf(buf, sizeof buf, "%s%.6f", v ? "," : "", clip_value(f, v));
      s += buf;
    }
    s += "\n";
  }
  return s;
}

TEST(PredictCommand, PredictsTheSecondAfterTheClip) {
  RC_REQUIRE_BINARY();
  TempDir dir;
  run::RunConfig cfg = run::default_run_config("h36m");
  cfg.model.hidden = 8;
  cfg.model.encoder_hidden = 8;
  cfg.model.encoder_mlp_hidden = 8;
  model::ResChunk m(cfg.model, 4);
  core::Bundle f;
  run::put_model(f, cfg, m, run::kKindModel);
  const std::string ckpt = dir.file("m.ckpt");
  io::write_checkpoint_file(ckpt, f);
  const std::string clip = dir.write("clip.txt", expmap_clip(60, 99));  // 60 frames at 50 Hz

  CliResult r = run_reschunk(dir, {"predict", "--checkpoint", ckpt, "--input", clip, "--out", dir.file("pred.csv")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("seeded Gumbel noise"), std::string::npos) << r.output;
  const motion::CsvTable t = motion::read_csv_motion(dir.file("pred.csv"));
  ASSERT_EQ(t.rows, 25);
  ASSERT_EQ(t.columns.size(), 99u);

  // Library prediction of clip frames 11, 13, ..., 59 (the last second at 25 Hz).
  const auto& used = motion::h36m_used_joints();
  core::Tensor x({1, 63, 25});
  for (int t25 = 0; t25 < 25; ++t25) {
    const int frame = 59 - 2 * (24 - t25);
    for (size_t j = 0; j < used.size(); ++j)
      for (int c = 0; c < 3; ++c) {
        x[(static_cast<int64_t>(3 * j) + c) * 25 + t25] = static_cast<float>(clip_value(frame, 3 + 3 * used[j] + c));
      }
  }
  eval::CheckpointPredictor p(f);
  const core::Tensor want = p.predict(x, 25);
  for (int t25 = 0; t25 < 25; ++t25)
    for (size_t j = 0; j < used.size(); ++j)
      for (int c = 0; c < 3; ++c) {
        const double got = t.data[static_cast<size_t>(t25) * 99 + 3 + 3 * static_cast<size_t>(used[j]) + static_cast<size_t>(c)];
        EXPECT_EQ(got, static_cast<double>(want[(static_cast<int64_t>(3 * j) + c) * 25 + t25])) << t25 << " " << j;
      }
  // Joints the model does not predict (e.g. 5, RightToeSite) keep the last frame's values.
  EXPECT_EQ(t.data[24 * 99 + 3 + 15], clip_value(59, 18));

  // Expmap text out.
  r = run_reschunk(dir, {"predict", "--checkpoint", ckpt, "--input", clip, "--out", dir.file("pred.txt"), "--deterministic"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("deterministic path"), std::string::npos) << r.output;

  const std::string cmu = dir.write("cmu.txt", expmap_clip(60, 117));
  r = run_reschunk(dir, {"predict", "--checkpoint", ckpt, "--input", cmu});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("is not the H3.6M skeleton"), std::string::npos) << r.output;
  const std::string shrt = dir.write("short.txt", expmap_clip(40, 99));
  r = run_reschunk(dir, {"predict", "--checkpoint", ckpt, "--input", shrt});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("needs at least 49 frames"), std::string::npos) << r.output;
}

TEST(ExportImportCommands, OracleBundleRoundTrip) {
  RC_REQUIRE_BINARY();
  const std::string bundle = shared_dir() + "/oracle/bundles/tiny.tns";
  RC_REQUIRE_PATH(bundle);
  TempDir dir;
  CliResult r = run_reschunk(dir, {"import", "--tns", bundle, "--out", dir.file("tiny.ckpt")});
  ASSERT_EQ(r.status, 0) << r.output;
  r = run_reschunk(dir, {"export", "--checkpoint", dir.file("tiny.ckpt"), "--out", dir.file("tiny_sd.tns")});
  ASSERT_EQ(r.status, 0) << r.output;
  const core::Bundle in = io::read_tns(bundle), out = io::read_tns(dir.file("tiny_sd.tns"));
  EXPECT_GT(out.names().size(), 100u);
  for (const auto& name : out.names()) {
    ASSERT_TRUE(in.has(name)) << name;  // reference state_dict names only
    if (in.has_f32(name)) {
      EXPECT_EQ(in.f32(name).values(), out.f32(name).values()) << name;
    }
  }
  r = run_reschunk(dir, {"import", "--tns", dir.file("tiny_sd.tns"), "--out", dir.file("again.ckpt")});
  EXPECT_EQ(r.status, 0) << r.output;
}

}  // namespace
}  // namespace rc::testing
