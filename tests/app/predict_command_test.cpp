// `reschunk predict`, `import`, `export` on files: an H3.6M expmap clip in, 25 predicted frames at
// 25 Hz out equal to the library's prediction of the clip's last second; wrong skeleton and too
// short clips refused; an oracle bundle imported and exported again.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/motion_cli.hpp"
#include "infer/blob_format.hpp"
#include "infer/checksum.hpp"
#include "io/checkpoint_file.hpp"
#include "io/tns.hpp"
#include "motion/clip.hpp"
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

// A small untrained H3.6M model (width 8) as a weights-only checkpoint DIR/m.ckpt; its path.
std::string write_small_h36m_checkpoint(TempDir& dir, uint64_t seed) {
  run::RunConfig cfg = run::default_run_config("h36m");
  cfg.model.hidden = 8;
  cfg.model.encoder_hidden = 8;
  cfg.model.encoder_mlp_hidden = 8;
  model::ResChunk m(cfg.model, seed);
  core::Bundle f;
  run::put_model(f, cfg, m, run::kKindModel);
  const std::string ckpt = dir.file("m.ckpt");
  io::write_checkpoint_file(ckpt, f);
  return ckpt;
}

// That checkpoint exported as a weights blob DIR/m.rcb (the checkpoint stays at DIR/m.ckpt); its path.
std::string write_small_h36m_blob(TempDir& dir, uint64_t seed) {
  const std::string ckpt = write_small_h36m_checkpoint(dir, seed), blob = dir.file("m.rcb");
  const CliResult r = run_reschunk(dir, {"export", "--checkpoint", ckpt, "--format", "blob", "--out", blob});
  EXPECT_EQ(r.status, 0) << r.output;
  return blob;
}

TEST(PredictCommand, PredictsTheSecondAfterTheClip) {
  RC_REQUIRE_BINARY();
  TempDir dir;
  const std::string ckpt = write_small_h36m_checkpoint(dir, 4);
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
  eval::CheckpointPredictor p(io::read_checkpoint_file(ckpt));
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
  EXPECT_TRUE(refused_with(dir, {"predict", "--checkpoint", ckpt, "--input", cmu}, "is not the H3.6M skeleton"));
  // BVH out: the observed second (the 25 frames the model read) and the predicted second.
  r = run_reschunk(dir, {"predict", "--checkpoint", ckpt, "--input", clip, "--out", dir.file("pred.bvh")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("frames 1-25 are the observed last second"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("frame 26 (t = 1 s; 1-based, as viewers count) is the first predicted frame"), std::string::npos) << r.output;
  {
    const motion::Clip b = motion::load_clip(dir.file("pred.bvh"));
    ASSERT_EQ(b.frames, 50);
    EXPECT_EQ(b.fps, 25.0);
    EXPECT_EQ(b.skeleton.names, motion::h36m_skeleton().names);
    auto same_rotation = [](const motion::Vec3& a, const motion::Vec3& q) {
      const motion::Mat3 x = motion::expmap_to_rotmat(a), y = motion::expmap_to_rotmat(q);
      double m = 0;
      for (size_t i = 0; i < 9; ++i) m = std::max(m, std::fabs(x[i] - y[i]));
      return m;
    };
    // Observed frame t is clip frame 59 - 2 (24 - t); predicted frame t is CSV row t.
    for (int t25 = 0; t25 < 25; ++t25)
      for (int j = 0; j < 32; ++j) {
        const int frame = 59 - 2 * (24 - t25);
        const motion::Vec3 want{clip_value(frame, 3 + 3 * j), clip_value(frame, 4 + 3 * j), clip_value(frame, 5 + 3 * j)};
        EXPECT_LT(same_rotation(b.rotation(t25, j), want), 1e-9) << t25 << " " << j;
        const double* row = t.data.data() + static_cast<size_t>(t25) * 99 + 3 + 3 * static_cast<size_t>(j);
        EXPECT_LT(same_rotation(b.rotation(25 + t25, j), {row[0], row[1], row[2]}), 1e-9) << t25 << " " << j;
      }
    EXPECT_NEAR(b.root_position[0][1], clip_value(11, 1), 1e-12);
  }
  // A BVH input of another skeleton: the error names both and what would be needed.
  const std::string other = dir.write(
      "other.bvh", "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
                   " JOINT Spine\n {\n  OFFSET 0 1 0\n  CHANNELS 3 Zrotation Yrotation Xrotation\n  End Site\n  {\n   OFFSET 0 1 0\n  }\n"
                   " }\n}\nMOTION\nFrames: 1\nFrame Time: 0.02\n0 0 0 0 0 0 0 0 0\n");
  r = run_reschunk(dir, {"predict", "--checkpoint", ckpt, "--input", other, "--out", dir.file("other_pred.bvh")});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("the clip's skeleton (2 joints, first 'Hips'; joint 1 is 'Spine' where H3.6M has 'RightUpLeg')"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("is not the H3.6M skeleton (32 joints"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("it needs a clip of that skeleton"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("other_pred.bvh")));
  // The H3.6M clip written as BVH by convert is accepted as input and predicts the same.
  r = run_reschunk(dir, {"convert", "--in", clip, "--out", dir.file("clip.bvh")});
  ASSERT_EQ(r.status, 0) << r.output;
  r = run_reschunk(dir, {"predict", "--checkpoint", ckpt, "--input", dir.file("clip.bvh"), "--out", dir.file("pred2.csv")});
  ASSERT_EQ(r.status, 0) << r.output;
  const motion::CsvTable t2 = motion::read_csv_motion(dir.file("pred2.csv"));
  ASSERT_EQ(t2.data.size(), t.data.size());
  double worst = 0;
  for (size_t i = 0; i < t.data.size(); ++i) worst = std::max(worst, std::fabs(t2.data[i] - t.data[i]));
  EXPECT_LT(worst, 1e-4);  // float32 model input: expmaps via Euler angles agree to ~1e-15, then float rounding
  // Rendering the user's clip, alone and with the model's prediction after it.
  r = run_reschunk(dir, {"render", "--bvh", dir.file("clip.bvh"), "--out", dir.file("clip.svg")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(read_all(dir.file("clip.svg")).find("<svg"), std::string::npos);
  r = run_reschunk(dir, {"render", "--bvh", dir.file("clip.bvh"), "--model", ckpt + ":deterministic", "--out", dir.file("pred.html")});
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string page = read_all(dir.file("pred.html"));
  // The animated page: the observed second and the predicted one, 25 frames each at 25 Hz.
  EXPECT_NE(page.find("{\"fps\":25.0,\"zero\":24,\"frames\":50,"), std::string::npos);
  EXPECT_NE(page.find("<figcaption>observed, then its last frame (no ground truth after the clip)</figcaption>"), std::string::npos);
  EXPECT_NE(page.find("<figcaption>prediction</figcaption>"), std::string::npos);
  EXPECT_TRUE(refused_with(dir, {"render", "--bvh", other, "--model", ckpt, "--out", dir.file("bad.svg")},
                           "neither the H3.6M (32 joints) nor the CMU"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.svg")));

  const std::string shrt = dir.write("short.txt", expmap_clip(40, 99));
  EXPECT_TRUE(refused_with(dir, {"predict", "--checkpoint", ckpt, "--input", shrt}, "needs at least 49 frames"));
}

// The one extension rule (core/file_extension.hpp) in export, inspect and predict: a capitalised
// name is the same kind of file, and --fps, meant for text inputs, leaves a .BVH input's rate.
TEST(PredictCommand, CapitalisedExtensionsAreTheSameFormats) {
  RC_REQUIRE_BINARY();
  TempDir dir;
  const std::string ckpt = write_small_h36m_checkpoint(dir, 6), blob = dir.file("M.RCB");
  CliResult r = run_reschunk(dir, {"export", "--checkpoint", ckpt, "--format", "blob", "--out", blob});
  ASSERT_EQ(r.status, 0) << r.output;
  r = run_reschunk(dir, {"inspect", blob});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("\nconfig:"), std::string::npos) << r.output;  // the blob summary
  r = run_reschunk(dir, {"export", "--checkpoint", ckpt, "--format", "c-array", "--out", dir.file("model.C")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir.file("model.h"))) << r.output;  // beside model.C, not model.C.h

  const std::string clip = dir.write("CLIP.TXT", expmap_clip(60, 99));
  r = run_reschunk(dir, {"predict", "--checkpoint", blob, "--input", clip, "--out", dir.file("PRED.CSV"), "--figure", dir.file("FIG.SVG")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(motion::read_csv_motion(dir.file("PRED.CSV")).rows, 25);
  EXPECT_EQ(read_all(dir.file("FIG.SVG")).rfind("<?xml", 0), 0u);
  r = run_reschunk(dir, {"convert", "--in", clip, "--out", dir.file("CLIP.BVH")});  // 50 Hz, stated in the file
  ASSERT_EQ(r.status, 0) << r.output;
  r = run_reschunk(dir, {"predict", "--checkpoint", blob, "--input", dir.file("CLIP.BVH"), "--out", dir.file("own.csv")});
  ASSERT_EQ(r.status, 0) << r.output;
  r = run_reschunk(dir, {"predict", "--checkpoint", blob, "--input", dir.file("CLIP.BVH"), "--fps", "25", "--out", dir.file("fps.csv")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(read_all(dir.file("fps.csv")), read_all(dir.file("own.csv")));
}

// A weights blob as --checkpoint runs the inference core and predicts what the checkpoint
// predicts (to float32 rounding: the exact rule, 20 x err + 1e-6 x max, is held on the golden
// bundles in tests/eval/blob_predictor_test.cpp); --hold-out predicts from the clip without its
// last second (the same numbers as predicting from that shorter clip) and scores against it;
// --figure draws it; files that are neither format are refused by name.
TEST(PredictCommand, BlobRunsTheInferenceCoreAndHoldOutScoresTheLastSecond) {
  RC_REQUIRE_BINARY();
  TempDir dir;
  const std::string blob = write_small_h36m_blob(dir, 5), ckpt = dir.file("m.ckpt");
  CliResult r;
  const std::string clip = dir.write("clip.txt", expmap_clip(120, 99));  // 120 frames at 50 Hz
  const std::string head = dir.write("head.txt", expmap_clip(70, 99));   // its first 70 frames

  r = run_reschunk(dir, {"predict", "--checkpoint", blob, "--input", clip, "--out", dir.file("blob.csv")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("inference core (rc_predict, src/infer) on weights blob version"), std::string::npos) << r.output;
  r = run_reschunk(dir, {"predict", "--checkpoint", ckpt, "--input", clip, "--out", dir.file("ckpt.csv"), "--deterministic"});
  ASSERT_EQ(r.status, 0) << r.output;
  const motion::CsvTable a = motion::read_csv_motion(dir.file("blob.csv")), b = motion::read_csv_motion(dir.file("ckpt.csv"));
  ASSERT_EQ(a.data.size(), b.data.size());
  double worst = 0, largest = 0;
  for (size_t i = 0; i < a.data.size(); ++i) {
    worst = std::max(worst, std::fabs(a.data[i] - b.data[i]));
    largest = std::max(largest, std::fabs(b.data[i]));
  }
  EXPECT_LE(worst, 1e-5 * largest) << "blob vs checkpoint";

  // --hold-out: frames 70..119 are the truth, the model observes frames 21, 23, ..., 69.
  r = run_reschunk(dir, {"predict", "--checkpoint", blob, "--input", clip, "--hold-out", "--out", dir.file("held.csv"), "--figure",
                         dir.file("held.svg")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("frames 21-69"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ground truth = frames 71-119"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("| mpjpe (mm) | 80 ms | 160 ms | 320 ms | 400 ms | 560 ms | 1000 ms | mean of 25 frames |"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("| zero-velocity |"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("predict held_out mpjpe_mm_1000="), std::string::npos) << r.output;
  EXPECT_NE(read_all(dir.file("held.svg")).find("ground truth (held out)"), std::string::npos);
  r = run_reschunk(dir, {"predict", "--checkpoint", blob, "--input", head, "--out", dir.file("head.csv")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(read_all(dir.file("held.csv")), read_all(dir.file("head.csv")));
  r = run_reschunk(dir, {"predict", "--checkpoint", blob, "--input", head, "--figure", dir.file("head.svg"), "--out", dir.file("x.csv")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(read_all(dir.file("head.svg")).find("last observed frame (no ground truth after the clip)"), std::string::npos);

  // Too short to hold a second out; neither format; a CMU blob for an H3.6M clip.
  EXPECT_TRUE(refused_with(dir, {"predict", "--checkpoint", blob, "--input", head, "--hold-out"},
                           "head.txt: 70 frames at 50 Hz; --hold-out keeps the last 50 frames as ground truth"));
  const std::string junk = dir.write("junk.rcb", "RCBL");
  EXPECT_TRUE(refused_with(dir, {"predict", "--checkpoint", junk, "--input", clip}, "junk.rcb: neither a checkpoint"));
  std::string bytes = read_all(blob);
  bytes[bytes.size() - 20] = static_cast<char>(bytes[bytes.size() - 20] ^ 1);
  const std::string corrupt = dir.write("corrupt.rcb", bytes);
  EXPECT_TRUE(refused_with(dir, {"predict", "--checkpoint", corrupt, "--input", clip},
                           "corrupt.rcb: the weights blob fails validation"));
  const std::string shipped = source_dir() + "/docs/models/cmu.rcb";
  if (std::filesystem::exists(shipped)) {
    EXPECT_TRUE(refused_with(dir, {"predict", "--checkpoint", shipped, "--input", clip}, "is not the CMU skeleton"));
  }
}

// A weights blob with NaN weights behind a valid checksum: the prediction is not finite, and
// predict names the model as the cause (never the output file, never exit 0 printing nan), with
// and without --hold-out, and writes nothing.
TEST(PredictCommand, NonFinitePredictionBlamesTheModel) {
  RC_REQUIRE_BINARY();
  TempDir dir;
  const std::string bytes = read_all(write_small_h36m_blob(dir, 3));
  CliResult r;
  std::vector<unsigned char> raw(bytes.begin(), bytes.end());
  const uint32_t data_offset = raw[infer::hdr::data_offset] | raw[infer::hdr::data_offset + 1] << 8 |
                               raw[infer::hdr::data_offset + 2] << 16 | static_cast<uint32_t>(raw[infer::hdr::data_offset + 3]) << 24;
  ASSERT_LT(data_offset, raw.size());
  for (size_t at = data_offset; at + 4 <= raw.size() - infer::kTrailerBytes; at += 4) {  // every weight NaN (little-endian)
    raw[at] = 0x00;
    raw[at + 1] = 0x00;
    raw[at + 2] = 0xc0;
    raw[at + 3] = 0x7f;
  }
  infer::store_u64(raw.data() + raw.size() - infer::kTrailerBytes, infer::blob_checksum(raw.data(), raw.size() - infer::kTrailerBytes));
  const std::string nan_blob = dir.write("nan.rcb", std::string(raw.begin(), raw.end()));
  const std::string clip = dir.write("clip.txt", expmap_clip(120, 99));
  for (bool hold_out : {false, true}) {
    std::vector<std::string> args = {"predict", "--checkpoint", nan_blob, "--input", clip, "--out", dir.file("p.csv")};
    if (hold_out) args.push_back("--hold-out");
    r = run_reschunk(dir, args);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("nan.rcb"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("is not finite for finite input: the model's weights hold NaN, inf or values that overflow float32"),
              std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("nan mm"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("cannot write"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir.file("p.csv")));
  }
}

// The weights blob `bytes` with element `element` of directory tensor `index` set to NaN and the
// checksum recomputed, so that the blob passes validation and only its numbers are wrong.
std::string with_nan_tensor(const std::string& bytes, uint32_t index, uint64_t element) {
  std::vector<unsigned char> raw(bytes.begin(), bytes.end());
  EXPECT_LT(index, infer::load_u32(raw.data() + infer::hdr::n_tensors));
  const unsigned char* entry = raw.data() + infer::load_u32(raw.data() + infer::hdr::dir_offset) + index * infer::kDirEntryBytes;
  EXPECT_LT(element, uint64_t{infer::load_u32(entry + 8)} * infer::load_u32(entry + 12));  // dim0 x dim1
  const size_t at = static_cast<size_t>(infer::load_u64(entry + 16) + 4 * element);
  const unsigned char nan_le[4] = {0x00, 0x00, 0xc0, 0x7f};  // float32 quiet NaN, little-endian
  std::copy(nan_le, nan_le + 4, raw.begin() + static_cast<std::ptrdiff_t>(at));
  infer::store_u64(raw.data() + raw.size() - infer::kTrailerBytes, infer::blob_checksum(raw.data(), raw.size() - infer::kTrailerBytes));
  return std::string(raw.begin(), raw.end());
}

// `reschunk eval` with a weights blob one of whose tensors holds NaN behind a valid checksum:
// refused with exit status 2 and one line naming the blob and the non-finite prediction; no table,
// no JSON file. The data: two synthetic H3.6M walking sequences (srnn8 reads S5's walking_1/2).
TEST(EvalCommand, BlobWithANanTensorIsRefusedNamingTheModel) {
  RC_REQUIRE_BINARY();
  TempDir dir;
  const std::string blob = write_small_h36m_blob(dir, 3);
  const std::string bytes = read_all(blob);
  const std::string nan_blob = dir.write("nan.rcb", with_nan_tensor(bytes, 9, 3));
  std::filesystem::create_directories(dir.file("data/h36m/S5"));
  for (const char* f : {"data/h36m/S5/walking_1.txt", "data/h36m/S5/walking_2.txt"}) dir.write(f, expmap_clip(400, 99));
  const std::string json = dir.file("r.json");
  const std::vector<std::string> eval = {"eval", "--dataset", "h36m", "--data", dir.file("data"), "--actions", "walking", "--json", json,
                                         "--model"};
  auto with_model = [&](const std::string& m) {
    std::vector<std::string> a = eval;
    a.push_back(m);
    return a;
  };
  CliResult r = run_reschunk(dir, with_model(blob));  // the blob as written evaluates
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("| walking |"), std::string::npos) << r.output;
  std::filesystem::remove(json);
  r = run_reschunk(dir, with_model(nan_blob));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("reschunk eval: error: model reschunk " + nan_blob), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("returned a non-finite value"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_EQ(r.output.find("| walking |"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(json));
}

// A checkpoint whose weights hold NaN (or inf) behind a valid CRC: predict and eval refuse it
// when it is loaded, naming the file, the first bad state entry and its element, instead of
// failing later on NaN deep inside the prediction; nothing is written.
TEST(PredictCommand, CheckpointWithNanWeightsIsRefusedWhenLoadedByPredictAndEval) {
  RC_REQUIRE_BINARY();
  TempDir dir;
  const core::Bundle good = io::read_checkpoint_file(write_small_h36m_checkpoint(dir, 4));
  auto with_value = [&](const std::string& file, const std::string& entry, int64_t element, float v) {
    core::Bundle f = good;
    EXPECT_TRUE(f.has_f32(entry)) << entry;
    core::Tensor t = f.f32(entry);
    t[element] = v;
    f.set(entry, t);
    const std::string path = dir.file(file);
    io::write_checkpoint_file(path, f);
    return path;
  };
  const std::string nan_ckpt = with_value("nan.ckpt", "model/gc_block_2.0.bn1.weight", 3, std::nanf(""));
  const std::string inf_ckpt = with_value("inf.ckpt", "model/start_gcn.gcn.weight", 0, -INFINITY);
  const std::string clip = dir.write("clip.txt", expmap_clip(60, 99));
  const std::string nan_message = nan_ckpt + ": state entry 'gc_block_2.0.bn1.weight' holds NaN at element 3 (of [";
  CliResult r = run_reschunk(dir, {"predict", "--checkpoint", nan_ckpt, "--input", clip, "--out", dir.file("p.csv")});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(nan_message), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("average_linkage"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("p.csv")));
  r = run_reschunk(dir, {"predict", "--checkpoint", inf_ckpt, "--input", clip, "--out", dir.file("p.csv")});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(inf_ckpt + ": state entry 'start_gcn.gcn.weight' holds -inf at element 0 (of ["), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("p.csv")));
  // eval builds the model before it reads any data: an empty data folder is enough.
  const std::string json = dir.file("r.json");
  r = run_reschunk(dir, {"eval", "--dataset", "h36m", "--data", dir.path(), "--model", nan_ckpt, "--json", json});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(nan_message), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("average_linkage"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(json));
  // The same checkpoint with finite weights loads and predicts.
  r = run_reschunk(dir, {"predict", "--checkpoint", with_value("ok.ckpt", "model/gc_block_2.0.bn1.weight", 3, 0.5f), "--input", clip,
                         "--out", dir.file("p.csv")});
  EXPECT_EQ(r.status, 0) << r.output;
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
