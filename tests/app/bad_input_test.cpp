// Hostile input through the real program (RESCHUNK_BIN): a corpus of bad files and flags for
// every command, each of which must end with exit status 2 and exactly one printable line on
// stderr within a time limit. No crash, no "internal error" (status 3), no run-away allocation,
// no silent success. The files are made here: folders where files are expected, empty and binary
// files under every extension, sizes in headers that the file cannot hold, configurations and
// checkpoints whose dimensions or memory estimate exceed the limits, a 20,000-level BVH, damaged
// weights blobs, and file names with control bytes or 10 kB long (the message quotes them cut).
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "app/motion_cli.hpp"
#include "io/tns.hpp"
#include "model/reschunk.hpp"
#include "motion/temp_dir.hpp"
#include "support/paths.hpp"
#include "run/checkpoint.hpp"
#include "run/run_config.hpp"

namespace rc::testing {
namespace {

struct Outcome {
  int status = -1;
  std::string err;
  double seconds = 0;
};

// Runs the program with stdout discarded and stderr captured; `timeout` kills a run-away.
Outcome run_bad(const TempDir& dir, const std::vector<std::string>& args) {
  auto quote = [](std::string& out, const std::string& word) {
    out += '\'';
    for (char c : word) {
      if (c == '\'') out += "'\\''";
      else out += c;
    }
    out += '\'';
  };
  std::string cmd = "timeout -s KILL 60 ";
  quote(cmd, bin_path());
  for (const auto& a : args) {
    cmd += ' ';
    quote(cmd, a);
  }
  const std::string err = dir.file("stderr.txt");
  cmd += " > /dev/null 2> ";
  quote(cmd, err);
  const auto t0 = std::chrono::steady_clock::now();
  const int raw = std::system(cmd.c_str());
  Outcome o;
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  o.status = (raw >= 0 && WIFEXITED(raw)) ? WEXITSTATUS(raw) : -1;
  o.err = read_all(err);
  return o;
}

bool one_printable_line(const std::string& s) {
  if (s.empty() || s.back() != '\n' || s.size() > 2000) return false;
  for (size_t i = 0; i + 1 < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c >= 0x7f) return false;
  }
  return true;
}

std::string binary_garbage() {
  std::string s = "tns 1\n";
  for (int i = 0; i < 3000; ++i) s += static_cast<char>((i * 131 + 7) % 256);
  s += std::string("\0\x1b[31m\n\r", 8);
  return s;
}

// A weights-only checkpoint of a small synthetic model whose config text is then replaced.
std::string checkpoint_with_config(const TempDir& dir, const std::string& name, const std::string& extra) {
  run::RunConfig cfg = run::default_run_config("synthetic");
  cfg.model.hidden = cfg.model.encoder_hidden = cfg.model.encoder_mlp_hidden = 8;
  model::ResChunk m(cfg.model, 0);
  core::Bundle f;
  run::put_model(f, cfg, m, run::kKindModel);
  if (!extra.empty()) f.set_text("config", run::format_run_config(cfg) + extra);
  const std::string path = dir.file(name);
  io::write_checkpoint_file(path, f);
  return path;
}

// The config text of a checkpoint with some keys replaced: `key = value` lines appended after
// removing the key's own line.
std::string replaced_config(const std::vector<std::pair<std::string, std::string>>& kv) {
  run::RunConfig cfg = run::default_run_config("synthetic");
  cfg.model.hidden = cfg.model.encoder_hidden = cfg.model.encoder_mlp_hidden = 8;
  std::string text = run::format_run_config(cfg), out;
  size_t p = 0;
  while (p < text.size()) {
    size_t e = text.find('\n', p);
    const std::string line = text.substr(p, e - p);
    p = e + 1;
    bool drop = false;
    for (const auto& [k, v] : kv) drop = drop || line.rfind(k + " = ", 0) == 0;
    if (!drop) out += line + "\n";
  }
  for (const auto& [k, v] : kv) out += k + " = " + v + "\n";
  return out;
}

std::string checkpoint_with_replaced(const TempDir& dir, const std::string& name,
                                     const std::vector<std::pair<std::string, std::string>>& kv) {
  run::RunConfig cfg = run::default_run_config("synthetic");
  cfg.model.hidden = cfg.model.encoder_hidden = cfg.model.encoder_mlp_hidden = 8;
  model::ResChunk m(cfg.model, 0);
  core::Bundle f;
  run::put_model(f, cfg, m, run::kKindModel);
  f.set_text("config", replaced_config(kv));
  const std::string path = dir.file(name);
  io::write_checkpoint_file(path, f);
  return path;
}

std::string golden_with(const TempDir& dir, const std::string& name, const std::string& key, int64_t value) {
  core::Bundle b = io::read_tns(golden_dir() + "/j2_t6_n6.tns");
  b.set(key, core::IntTensor(core::Shape{}, value));
  const std::string path = dir.file(name);
  io::write_tns(path, b);
  return path;
}

const char* kGoodBvh =
    "HIERARCHY\nROOT hip\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "  JOINT knee\n  {\n    OFFSET 0 -10 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "    End Site\n    {\n      OFFSET 0 -10 0\n    }\n  }\n}\nMOTION\nFrames: 2\nFrame Time: 0.02\n"
    "0 0 0 0 0 0 0 0 0\n0 0 0 1 2 3 4 5 6\n";

TEST(BadInput, EveryCommandEndsWithExitTwoAndOneLine) {
  RC_REQUIRE_BINARY();
  if (std::system("timeout --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "no timeout(1) on this system";
  TempDir dir;
  namespace fs = std::filesystem;
  const std::string folder = dir.file("a_folder");
  fs::create_directories(folder);
  const std::string empty_dir = dir.file("empty_data");
  fs::create_directories(empty_dir);
  std::map<std::string, std::string> empty, bin;
  for (const char* ext : {"txt", "csv", "bvh", "tns", "ckpt", "cfg"}) {
    empty[ext] = dir.write(std::string("empty.") + ext, "");
    bin[ext] = dir.write(std::string("binary.") + ext, binary_garbage());
  }
  // Folders named like files.
  const std::string dir_bvh = dir.file("dir.bvh"), dir_ckpt = dir.file("dir.ckpt"), dir_tns = dir.file("dir.tns"),
                    dir_cfg = dir.file("dir.cfg"), dir_csv = dir.file("dir.csv"), dir_txt = dir.file("dir.txt");
  for (const auto& d : {dir_bvh, dir_ckpt, dir_tns, dir_cfg, dir_csv, dir_txt}) fs::create_directories(d);

  const std::string good_bvh = dir.write("good.bvh", kGoodBvh);
  const std::string regular = dir.write("regular_file", "x\n");
  std::string deep = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  for (int i = 0; i < 20000; ++i) deep += "JOINT j\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  const std::string deep_bvh = dir.write("deep.bvh", deep);
  const std::string huge_tns = dir.write("huge_dims.tns", "tns 1\nx f32 2 4000000000 4000000000\n1 2\n");
  const std::string ndim_tns = dir.write("ndim.tns", "tns 1\nx f32 70\n");
  const std::string name_tns = dir.write("long_name.tns", "tns 1\n" + std::string(200000, 'a') + " f32 0\n1\n");
  const std::string hidden_tns = dir.write("hidden.tns",
                                           "tns 1\nconfig.num_joints i64 0\n2\nconfig.t_in i64 0\n6\nconfig.t_out i64 0\n6\n"
                                           "config.hidden i64 0\n4294967304\n");
  const std::string steps_tns = golden_with(dir, "steps.tns", "config.steps", 1000000000000);
  const std::string joints_tns = golden_with(dir, "joints.tns", "config.num_joints", 1000);
  std::string long_field = "a\n";
  for (int i = 0; i < 100000; ++i) long_field += static_cast<char>(i % 3 == 0 ? '\x01' : 'x');
  const std::string long_csv = dir.write("long_field.csv", long_field + "\n");
  const std::string csv_nul = dir.write("nul.csv", std::string("a,b\n1,\0\x1b[2J\n", 12));

  const std::string cfg_hidden = dir.write("hidden.cfg", "dataset = synthetic\nhidden = 65536\n");
  const std::string cfg_synth = dir.write("synth.cfg", "dataset = synthetic\nsynthetic_train = 1048576\nsynthetic_frames = 16777216\n");
  const std::string cfg_synth2 = dir.write("synth2.cfg", "dataset = synthetic\nsynthetic_train = 100000\nsynthetic_frames = 100000\n");
  const std::string cfg_mem = dir.write("mem.cfg", "dataset = synthetic\nnum_joints = 200\nt_in = 1000\nt_out = 1000\n");
  const std::string cfg_big = dir.write("big.cfg", "dataset = synthetic\nnum_joints = 1000\nt_in = 10000\nt_out = 10000\n");

  const std::string good_ckpt = checkpoint_with_config(dir, "good.ckpt", "");
  const std::string ckpt_hidden = checkpoint_with_replaced(dir, "hidden.ckpt", {{"hidden", "65536"}});
  const std::string ckpt_mem = checkpoint_with_replaced(
      dir, "mem.ckpt", {{"num_joints", "256"}, {"t_in", "1000"}, {"t_out", "1000"}, {"hidden", "16384"}, {"fixed_labels", "none"}});
  const std::string ckpt_joints = checkpoint_with_replaced(dir, "joints.ckpt", {{"num_joints", "1000"}, {"t_in", "10000"}, {"t_out", "10000"}});
  std::string good_bytes = read_all(good_ckpt);
  const std::string ckpt_trunc = dir.write("trunc.ckpt", good_bytes.substr(0, good_bytes.size() / 2));
  const std::string resume_dir_ckpt = dir.file("resume_dir");
  fs::create_directories(resume_dir_ckpt + "/last.ckpt");
  const std::string resume_bin = dir.file("resume_bin");
  fs::create_directories(resume_bin);
  dir.write("resume_bin/last.ckpt", binary_garbage());
  const std::string out_file = dir.file("out.csv");
  // Weights blobs: a real one (exported here) cut short, empty, binary, a folder.
  const std::string good_rcb = dir.file("good.rcb");
  ASSERT_EQ(run_bad(dir, {"export", "--checkpoint", good_ckpt, "--format", "blob", "--out", good_rcb}).status, 0);
  const std::string rcb_bytes = read_all(good_rcb);
  const std::string cut_rcb = dir.write("cut.rcb", rcb_bytes.substr(0, rcb_bytes.size() - 9));
  std::string flipped = rcb_bytes;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x40);
  const std::string flip_rcb = dir.write("flipped.rcb", flipped);
  const std::string empty_rcb = dir.write("empty.rcb", ""), bin_rcb = dir.write("binary.rcb", binary_garbage());
  const std::string dir_rcb = dir.file("dir.rcb");
  fs::create_directories(dir_rcb);
  // Hostile file names: control bytes (an existing file of bad content), and 10 kB (no such file;
  // longer than the system allows). Messages must quote them, cut, on one line.
  const std::string ctrl = "evil\n\x1b[2J\x07\x01name";
  const std::string ctrl_bvh = dir.write(ctrl + ".bvh", "HIERARCHY\nROOT\n");
  const std::string ctrl_csv = dir.write(ctrl + ".csv", "a,b\n1,x\n");
  const std::string ctrl_tns = dir.write(ctrl + ".tns", "tns 1\nx f32 1 5\n1\n");
  const std::string ctrl_ckpt = dir.write(ctrl + ".ckpt", "not a checkpoint");
  const std::string ctrl_cfg = dir.write(ctrl + ".cfg", "dataset = synthetic\nhidden = x\n");
  const std::string ctrl_dir = dir.file(ctrl + "_data");
  fs::create_directories(ctrl_dir);
  std::string long_name = dir.file("");
  while (long_name.size() < 10000) long_name += "\x1b[31m\x01x/";
  const std::string long_bvh = long_name + "a.bvh", long_ckpt = long_name + "a.ckpt", long_tns = long_name + "a.tns";

  using A = std::vector<std::string>;
  const std::vector<A> cases = {
      // unknown command / flags (binary text in them)
      {std::string("no\x01such\x1b[0m command")},
      {"inspect", std::string("--\x01\x02weird")},
      {"train", "--dataset", "synthetic", "--out", dir.file("r0"), "--batch", "1e9"},
      {"train", "--dataset", "synthetic", "--out", dir.file("r0"), "--batch", "1000000000"},
      {"train", "--dataset", "synthetic", "--out", dir.file("r0"), "--seed", "-1"},
      {"train", "--dataset", "synthetic", "--out", dir.file("r0"), "--threads", "0"},
      {"train", "--dataset", "synthetic", "--out", dir.file("r0"), "--memory-limit", "0.0001"},
      {"train", "--dataset", "synthetic", "--out", dir.file("r0"), "--memory-limit", "-3"},
      {"train", "--dataset", std::string("\x1b]0;x\x07"), "--out", dir.file("r0")},
      // inspect: folders, empty and binary files, a 20,000-level BVH, a long binary CSV field
      {"inspect", dir_bvh}, {"inspect", dir_csv}, {"inspect", dir_txt}, {"inspect", folder},
      {"inspect", empty["txt"]}, {"inspect", empty["csv"]}, {"inspect", empty["bvh"]},
      {"inspect", bin["txt"]}, {"inspect", bin["csv"]}, {"inspect", bin["bvh"]},
      {"inspect", deep_bvh}, {"inspect", long_csv}, {"inspect", csv_nul}, {"inspect", dir.file("missing.bvh")},
      // fk, convert
      {"fk", "--bvh", dir_bvh, "--out", out_file}, {"fk", "--bvh", bin["bvh"], "--out", out_file},
      {"fk", "--bvh", deep_bvh, "--out", out_file}, {"fk", "--bvh", good_bvh, "--out", folder},
      {"convert", "--in", dir_csv, "--out", out_file}, {"convert", "--in", bin["csv"], "--out", out_file},
      {"convert", "--in", long_csv, "--out", out_file}, {"convert", "--in", bin["txt"], "--out", out_file},
      {"convert", "--in", good_bvh, "--out", folder},
      // checkpoints: predict, export, eval, render
      {"predict", "--checkpoint", dir_ckpt, "--input", good_bvh}, {"predict", "--checkpoint", bin["ckpt"], "--input", good_bvh},
      {"predict", "--checkpoint", empty["ckpt"], "--input", good_bvh}, {"predict", "--checkpoint", ckpt_trunc, "--input", good_bvh},
      {"predict", "--checkpoint", ckpt_hidden, "--input", good_bvh}, {"predict", "--checkpoint", ckpt_mem, "--input", good_bvh},
      {"predict", "--checkpoint", ckpt_joints, "--input", good_bvh}, {"predict", "--checkpoint", good_ckpt, "--input", dir_bvh},
      {"predict", "--checkpoint", good_ckpt, "--input", bin["csv"]},
      {"export", "--checkpoint", dir_ckpt, "--out", dir.file("e.tns")}, {"export", "--checkpoint", bin["ckpt"], "--out", dir.file("e.tns")},
      {"export", "--checkpoint", ckpt_hidden, "--out", dir.file("e.tns")}, {"export", "--checkpoint", ckpt_mem, "--out", dir.file("e.tns")},
      {"export", "--checkpoint", good_ckpt, "--out", folder},
      {"eval", "--data", empty_dir}, {"eval", "--dataset", "cmu", "--data", empty_dir}, {"eval", "--data", regular},
      {"eval", "--data", empty_dir, "--model", dir_ckpt}, {"eval", "--data", empty_dir, "--model", bin["ckpt"]},
      {"eval", "--data", empty_dir, "--model", ckpt_mem}, {"eval", "--data", empty_dir, "--batch", "100000000"},
      {"render", "--data", empty_dir, "--out", dir.file("f.svg")}, {"render", "--data", empty_dir, "--sequence", "99999999999", "--out", dir.file("f.svg")},
      // tns: import, crosscheck
      {"import", "--tns", dir_tns, "--out", dir.file("i.ckpt")}, {"import", "--tns", bin["tns"], "--out", dir.file("i.ckpt")},
      {"import", "--tns", empty["tns"], "--out", dir.file("i.ckpt")}, {"import", "--tns", huge_tns, "--out", dir.file("i.ckpt")},
      {"import", "--tns", name_tns, "--out", dir.file("i.ckpt")}, {"import", "--tns", hidden_tns, "--out", dir.file("i.ckpt")},
      {"import", "--tns", ndim_tns, "--out", dir.file("i.ckpt")},
      {"import", "--tns", golden_dir() + "/j2_t6_n6.tns", "--prefix", "after.", "--config", dir_cfg, "--out", dir.file("i.ckpt")},
      {"import", "--tns", golden_dir() + "/j2_t6_n6.tns", "--prefix", "after.", "--config", bin["cfg"], "--out", dir.file("i.ckpt")},
      {"crosscheck", dir_tns}, {"crosscheck", bin["tns"]}, {"crosscheck", huge_tns}, {"crosscheck", hidden_tns},
      {"crosscheck", steps_tns}, {"crosscheck", joints_tns}, {"crosscheck", name_tns},
      // train: configs, run folders, resume
      {"train", "--config", dir_cfg, "--out", dir.file("r1")}, {"train", "--config", bin["cfg"], "--out", dir.file("r1")},
      {"train", "--dataset", "synthetic", "--config", dir_cfg, "--out", dir.file("r1")},
      {"train", "--config", cfg_hidden, "--out", dir.file("r1")}, {"train", "--config", cfg_synth, "--out", dir.file("r1")},
      {"train", "--config", cfg_synth2, "--out", dir.file("r1")}, {"train", "--config", cfg_mem, "--out", dir.file("r1")},
      {"train", "--config", cfg_big, "--out", dir.file("r1")}, {"train", "--dataset", "synthetic", "--out", regular},
      {"train", "--config", "/dev/zero", "--out", dir.file("r1")}, {"demo", "--config", "/dev/urandom", "--out", dir.file("d")},
      {"train", "--out", resume_dir_ckpt, "--resume"}, {"train", "--out", resume_bin, "--resume"},
      {"train", "--dataset", "h36m", "--data", empty_dir, "--out", dir.file("r2")},
      {"train", "--dataset", "cmu", "--data", regular, "--out", dir.file("r2")},
      // demo, bench
      {"demo", "--out", regular}, {"demo", "--config", dir_cfg, "--out", dir.file("d")},
      {"demo", "--hidden", "4294967304", "--out", dir.file("d")}, {"demo", "--steps", "0", "--out", dir.file("d")},
      {"demo", "--config", cfg_synth, "--out", dir.file("d")},
      {"bench", "gemm", "--reps", "0"}, {"bench", "train", "--batch", "100000000"}, {"bench", "infer", "--batch", "0"},
      {"bench", "nothing"},
      // weights blobs: export --format blob | c-array, inspect M.rcb
      {"export", "--checkpoint", dir_ckpt, "--format", "blob", "--out", dir.file("e.rcb")},
      {"export", "--checkpoint", bin["ckpt"], "--format", "blob", "--out", dir.file("e.rcb")},
      {"export", "--checkpoint", ckpt_hidden, "--format", "blob", "--out", dir.file("e.rcb")},
      {"export", "--checkpoint", ckpt_trunc, "--format", "c-array", "--out", dir.file("e.c")},
      {"export", "--checkpoint", empty["ckpt"], "--format", "c-array", "--out", dir.file("e.c")},
      {"export", "--checkpoint", good_ckpt, "--format", "blob", "--out", folder},
      {"export", "--checkpoint", good_ckpt, "--format", "c-array", "--symbol", "1 bad\x1b", "--out", dir.file("e.c")},
      {"export", "--checkpoint", good_ckpt, "--format", "c-array", "--out", folder},
      {"export", "--checkpoint", good_ckpt, "--format", std::string("b\x01lob"), "--out", dir.file("e.rcb")},
      {"inspect", empty_rcb}, {"inspect", bin_rcb}, {"inspect", cut_rcb}, {"inspect", flip_rcb}, {"inspect", dir_rcb},
      {"inspect", bin["tns"]}, {"inspect", bin["ckpt"]}, {"inspect", empty["ckpt"]}, {"inspect", ckpt_trunc},
      {"inspect", empty["tns"]}, {"inspect", huge_tns}, {"inspect", name_tns}, {"inspect", regular},
      {"render", "--bvh", deep_bvh, "--out", dir.file("f.svg")}, {"render", "--bvh", bin["bvh"], "--out", dir.file("f.svg")},
      {"bench", "infer", "--engine", "core", "--batch", "0"},
  };
  // File names with control bytes, and 10 kB long, for every command that reads or writes one.
  // The message shows at most kShownPathBytes (200) bytes of a name, escaped (<= 4 characters
  // each): far below the front end's last-resort cut at 1500 bytes, which these must not need.
  const std::vector<A> hostile_names = {
      {"inspect", ctrl_bvh}, {"inspect", ctrl_csv}, {"inspect", ctrl_tns}, {"inspect", ctrl_ckpt}, {"inspect", ctrl_dir},
      {"inspect", long_bvh}, {"inspect", long_ckpt},
      {"fk", "--bvh", ctrl_bvh, "--out", out_file}, {"fk", "--bvh", long_bvh, "--out", out_file},
      {"fk", "--bvh", good_bvh, "--out", long_name + "o.csv"},
      {"convert", "--in", ctrl_csv, "--out", out_file}, {"convert", "--in", long_bvh, "--out", out_file},
      {"convert", "--in", good_bvh, "--out", long_name + "o.csv"},
      {"predict", "--checkpoint", ctrl_ckpt, "--input", good_bvh}, {"predict", "--checkpoint", long_ckpt, "--input", good_bvh},
      {"predict", "--checkpoint", good_ckpt, "--input", ctrl_bvh}, {"predict", "--checkpoint", good_ckpt, "--input", long_bvh},
      {"export", "--checkpoint", ctrl_ckpt, "--out", dir.file("e.tns")}, {"export", "--checkpoint", long_ckpt, "--out", dir.file("e.tns")},
      {"export", "--checkpoint", good_ckpt, "--format", "blob", "--out", long_name + "e.rcb"},
      {"import", "--tns", ctrl_tns, "--out", dir.file("i.ckpt")}, {"import", "--tns", long_tns, "--out", dir.file("i.ckpt")},
      {"import", "--tns", golden_dir() + "/j2_t6_n6.tns", "--prefix", "after.", "--config", ctrl_cfg, "--out", dir.file("i.ckpt")},
      {"crosscheck", ctrl_tns}, {"crosscheck", long_tns},
      {"train", "--config", ctrl_cfg, "--out", dir.file("r3")}, {"train", "--config", long_name + "c.cfg", "--out", dir.file("r3")},
      {"train", "--dataset", "synthetic", "--out", long_name + "run"}, {"train", "--out", ctrl_dir, "--resume"},
      {"train", "--dataset", "h36m", "--data", ctrl_dir, "--out", dir.file("r4")},
      {"eval", "--data", ctrl_dir}, {"eval", "--data", long_name}, {"eval", "--data", empty_dir, "--model", ctrl_ckpt},
      {"eval", "--data", empty_dir, "--model", long_ckpt},
      {"render", "--bvh", ctrl_bvh, "--out", dir.file("f.svg")}, {"render", "--data", long_name, "--out", dir.file("f.svg")},
      {"demo", "--out", long_name + "d"}, {"demo", "--config", ctrl_cfg, "--out", dir.file("d2")},
  };
  double total = 0;
  std::vector<A> all = cases;
  all.insert(all.end(), hostile_names.begin(), hostile_names.end());
  for (size_t i = 0; i < all.size(); ++i) {
    const A& args = all[i];
    const Outcome o = run_bad(dir, args);
    total += o.seconds;
    std::string shown;
    for (const auto& a : args) {
      if (!shown.empty()) shown += ' ';
      shown.append(a, 0, 60);
    }
    EXPECT_EQ(o.status, 2) << shown << "\n" << o.err;
    EXPECT_TRUE(one_printable_line(o.err)) << shown << "\nstderr: " << o.err.substr(0, 3000);
    EXPECT_EQ(o.err.find("internal error"), std::string::npos) << shown << "\n" << o.err;
    EXPECT_LT(o.seconds, 20.0 * time_scale()) << shown;
    if (i >= cases.size()) {
      EXPECT_LE(o.err.size(), 1100u) << shown << "\nstderr: " << o.err.substr(0, 3000);
    }
  }
  std::cout << "bad-input corpus: " << all.size() << " runs (" << hostile_names.size() << " with hostile file names), "
            << total << " s\n";
}

// Special files as inputs and sizes a file or flag implies: each refused at once (well under the
// corpus's 20 s: unrefused, a FIFO without a writer would block for ever, /dev/zero be read to 4 GB) with
// exit 2 and one line naming the cause.
TEST(BadInput, SpecialFilesAndImpliedSizesRefusedAtOnce) {
  RC_REQUIRE_BINARY();
  if (std::system("timeout --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "no timeout(1) on this system";
  if (!std::filesystem::exists("/dev/zero") || !std::filesystem::exists("/dev/urandom")) GTEST_SKIP() << "no /dev/zero";
  TempDir dir;
  namespace fs = std::filesystem;
  const std::string good_bvh = dir.write("good.bvh", kGoodBvh), out = dir.file("out.csv");
  const std::string good_ckpt = checkpoint_with_config(dir, "good.ckpt", "");
  const std::string good_rcb = dir.file("good.rcb");
  ASSERT_EQ(run_bad(dir, {"export", "--checkpoint", good_ckpt, "--format", "blob", "--out", good_rcb}).status, 0);
  const std::string empty_dir = dir.file("empty_data");
  fs::create_directories(empty_dir);
  // FIFOs without a writer, devices under format extensions, a symlink loop.
  std::map<std::string, std::string> fifo, zero;
  for (const char* ext : {"bvh", "txt", "csv", "tns", "ckpt", "rcb", "cfg"}) {
    fifo[ext] = dir.file(std::string("pipe.") + ext);
    ASSERT_EQ(::mkfifo(fifo[ext].c_str(), 0600), 0);
    zero[ext] = dir.file(std::string("zero.") + ext);
    fs::create_symlink(std::string(ext) == std::string("rcb") ? "/dev/urandom" : "/dev/zero", zero[ext]);
  }
  const std::string loop = dir.file("loop.bvh");
  fs::create_symlink(dir.file("loop2.bvh"), loop);
  fs::create_symlink(loop, dir.file("loop2.bvh"));
  // 10,000 joints x 200,000 frames in 0.4 MB; Frame Times whose frame rate overflows.
  std::string big = "HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  for (int j = 1; j < 10000; ++j) big += "JOINT j\n{\nOFFSET 0 0 0\n}\n";
  big += "}\nMOTION\nFrames: 200000\nFrame Time: 0.04\n";
  for (int f = 0; f < 200000; ++f) big += "0\n";
  const std::string big_bvh = dir.write("big.bvh", big);
  auto with_frame_time = [&](const std::string& name, const std::string& ft) {
    std::string b = kGoodBvh;
    b.replace(b.find("Frame Time: 0.02"), 16, "Frame Time: " + ft);
    return dir.write(name, b);
  };
  const std::string tiny_ft = with_frame_time("tiny.bvh", "5e-324"), small_ft = with_frame_time("small.bvh", "1e-300");
  const std::string steps_cfg = dir.write("steps.cfg", "dataset = synthetic\nepochs = 2\nsteps_per_epoch = 9223372036854775807\n");

  struct Case {
    std::vector<std::string> args;
    std::string expect;  // a fragment of the message
  };
  const std::vector<Case> cases = {
      {{"inspect", fifo["bvh"]}, "FIFO"}, {{"inspect", fifo["rcb"]}, "FIFO"}, {{"inspect", fifo["ckpt"]}, "FIFO"},
      {{"predict", "--checkpoint", fifo["ckpt"], "--input", good_bvh}, "FIFO"},
      {{"predict", "--checkpoint", fifo["rcb"], "--input", good_bvh}, "FIFO"},
      {{"predict", "--checkpoint", good_ckpt, "--input", fifo["bvh"]}, "FIFO"},
      {{"fk", "--bvh", fifo["bvh"], "--out", out}, "FIFO"}, {{"convert", "--in", fifo["txt"], "--out", out}, "FIFO"},
      {{"import", "--tns", fifo["tns"], "--out", dir.file("i.ckpt")}, "FIFO"},
      {{"train", "--config", fifo["cfg"], "--out", dir.file("r")}, "FIFO"},
      {{"eval", "--data", empty_dir, "--model", fifo["rcb"]}, ""},
      {{"fk", "--bvh", zero["bvh"], "--out", out}, "character device"},
      {{"convert", "--in", zero["txt"], "--out", out}, "character device"},
      {{"convert", "--in", zero["csv"], "--out", dir.file("o.txt")}, "character device"},
      {{"render", "--bvh", zero["bvh"], "--out", dir.file("f.svg")}, "character device"},
      {{"inspect", zero["tns"]}, "character device"}, {{"import", "--tns", zero["tns"], "--out", dir.file("i.ckpt")}, "character device"},
      {{"predict", "--checkpoint", zero["ckpt"], "--input", good_bvh}, "character device"},
      {{"predict", "--checkpoint", zero["rcb"], "--input", good_bvh}, "character device"},
      {{"inspect", zero["rcb"]}, "character device"}, {{"train", "--out", dir.file("r"), "--config", zero["cfg"]}, "character device"},
      {{"inspect", loop}, "symlink loop"}, {{"fk", "--bvh", loop, "--out", out}, "symlink loop"},
      {{"fk", "--bvh", big_bvh, "--out", out}, "joint-frames"}, {{"convert", "--in", big_bvh, "--out", out}, "joint-frames"},
      {{"render", "--bvh", big_bvh, "--out", dir.file("f.svg")}, "joint-frames"},
      {{"render", "--bvh", tiny_ft, "--out", dir.file("f.svg")}, "frame time"},
      {{"render", "--bvh", small_ft, "--out", dir.file("f.svg")}, "frame time"},
      {{"train", "--config", steps_cfg, "--out", dir.file("r")}, "epochs x steps_per_epoch"},
      {{"train", "--dataset", "synthetic", "--steps-per-epoch", "9223372036854775807", "--out", dir.file("r")}, "epochs x steps_per_epoch"},
      {{"train", "--dataset", "synthetic", "--memory-limit", "1e-10", "--out", dir.file("r")}, "below one byte"},
      {{"predict", "--checkpoint", good_rcb, "--input", good_bvh, "--memory-limit", "1e-6"}, "more than the memory limit"},
      {{"eval", "--data", empty_dir, "--model", good_rcb, "--memory-limit", "1e-6"}, "more than the memory limit"},
  };
  for (const Case& c : cases) {
    const Outcome o = run_bad(dir, c.args);
    std::string shown;
    for (const auto& a : c.args) {
      if (!shown.empty()) shown += ' ';
      shown.append(a, 0, 60);
    }
    EXPECT_EQ(o.status, 2) << shown << "\n" << o.err;
    EXPECT_TRUE(one_printable_line(o.err)) << shown << "\nstderr: " << o.err.substr(0, 3000);
    EXPECT_NE(o.err.find(c.expect), std::string::npos) << shown << "\nstderr: " << o.err;
    EXPECT_LT(o.seconds, 5.0 * time_scale()) << shown;
    EXPECT_FALSE(fs::exists(dir.file("r"))) << shown;  // a refused train leaves no run folder
  }
}

}  // namespace
}  // namespace rc::testing
