// Packaging for the inference core: the blob writer's refusals (missing, misshapen or non-finite
// state entries, each named), the tensor names it maps to the state dict, the C array holding
// exactly the blob's bytes, and the `reschunk export --format blob|c-array` / `inspect` commands
// (bad input: one line naming the file, exit status 2).
#include "deploy/blob_writer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "app/motion_cli.hpp"
#include "core/error.hpp"
#include "infer/blob_format.hpp"
#include "io/tns.hpp"
#include "model/reschunk.hpp"
#include "support/golden_state.hpp"
#include "support/paths.hpp"

namespace rc::deploy {
namespace {

using Small = rc::testing::GoldenState;  // the golden bundle's trained state

std::string error_of(const model::Config& cfg, const core::Bundle& state) {
  try {
    make_blob(cfg, state);
  } catch (const rc::Error& e) {
    return e.what();
  }
  return "";
}

TEST(BlobWriter, NamesEveryTrunkTensorOfTheStateDictOnce) {
  Small s;
  const std::vector<std::string> names = s.m.state_names();
  const std::set<std::string> all(names.begin(), names.end());
  std::set<std::string> used;
  const infer::TrunkLayout n{3, uint32_t(s.cfg.stack_blocks)};
  for (uint32_t layer = 0; layer < infer::layer_count(n); ++layer)
    for (uint32_t role = 0; role < (layer == infer::out_layer(n) ? infer::kOutRoles : infer::kRoles); ++role) {
      const std::string name = blob_tensor_name(n, layer, role);
      EXPECT_TRUE(all.count(name)) << name;
      EXPECT_TRUE(used.insert(name).second) << name << " used twice";
    }
  EXPECT_EQ(used.size(), size_t(infer::tensor_count(n)));
  EXPECT_EQ(blob_tensor_name(n, infer::chunk_layer(n, 2, 1, 1), infer::kBnVar), "gc_block_3.1.bn2.running_var");
  EXPECT_EQ(blob_tensor_name(n, infer::decoder_layer(n, 2, 0), infer::kAtt), "end_gcn_1.2.gc1.att");
  // Nothing of the encoder or the coarse branch.
  for (const std::string& u : used) {
    EXPECT_EQ(u.find("joint_grouping"), std::string::npos);
    EXPECT_EQ(u.find("end_gcn_2"), std::string::npos);
    EXPECT_EQ(u.find("gc_block_4"), std::string::npos);
  }
}

TEST(BlobWriter, RefusesMissingMisshapenAndNonFiniteEntries) {
  Small s;
  {
    core::Bundle st;
    st.source = "partial.tns";
    for (const std::string& n : s.state.names())
      if (n != "gc_block_2.0.bn1.running_mean" && s.state.has_f32(n)) st.set(n, s.state.f32(n));
    EXPECT_NE(error_of(s.cfg, st).find("partial.tns: state entry 'gc_block_2.0.bn1.running_mean' is missing"),
              std::string::npos)
        << error_of(s.cfg, st);
  }
  {
    core::Bundle st = s.state;
    st.set("end_gcn_1.3.gcn.weight", core::Tensor({8, 6}));
    EXPECT_NE(error_of(s.cfg, st).find("'end_gcn_1.3.gcn.weight' has shape [8, 6], the blob needs [6, 8]"),
              std::string::npos)
        << error_of(s.cfg, st);
  }
  {
    core::Bundle st = s.state;
    core::Tensor t = st.f32("start_gcn.gcn.att");
    t[4] = std::numeric_limits<float>::quiet_NaN();
    st.set("start_gcn.gcn.att", t);
    EXPECT_NE(error_of(s.cfg, st).find("'start_gcn.gcn.att' holds NaN at element 4 (of ["), std::string::npos);
  }
}

// A GraphConv with a side of 1 (hidden = 1, or t_out = 1) still holds a matrix weight [in, 1]
// in the state dict, as the model and PyTorch write it; the writer takes it (it once wanted a
// vector there, so such models could not be exported) and refuses the vector.
TEST(BlobWriter, TakesMatrixWeightsWithASideOfOne) {
  for (const auto& [hidden, frames] : {std::pair{1, 3}, std::pair{4, 1}}) {
    model::Config cfg;
    cfg.num_joints = 2;
    cfg.t_in = cfg.t_out = frames;
    cfg.hidden = hidden;
    cfg.encoder_hidden = cfg.encoder_mlp_hidden = 4;
    cfg.n_chunks = 1;
    model::ResChunk m(cfg, 0);
    core::Bundle state;
    state.source = "state.tns";
    m.save_state(state);
    const std::vector<unsigned char> blob = make_blob(cfg, state);
    EXPECT_NE(describe_blob(blob, "side1.rcb").find("hidden " + std::to_string(hidden)), std::string::npos);
    const core::Tensor& w = state.f32("end_gcn_1.3.gcn.weight");
    core::Bundle flat = state;
    flat.set("end_gcn_1.3.gcn.weight", core::Tensor({w.numel()}));
    if (frames == 1) {
      EXPECT_NE(error_of(cfg, flat).find("'end_gcn_1.3.gcn.weight' has shape [4], the blob needs [4, 1]"),
                std::string::npos)
          << error_of(cfg, flat);
    }
  }
}

// An empty or cut file is refused with the core's code, naming the file (found by fuzz_blob: an
// empty file once reached memcpy with a null source).
TEST(BlobWriter, DescribeRefusesEmptyAndCutBlobs) {
  Small s;
  const std::vector<unsigned char> blob = make_blob(s.cfg, s.state);
  for (size_t n : {size_t(0), size_t(1), size_t(16), blob.size() - 1}) {
    try {
      (void)describe_blob(std::vector<unsigned char>(blob.begin(), blob.begin() + long(n)), "cut.rcb");
      ADD_FAILURE() << n << " bytes accepted";
    } catch (const rc::Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("cut.rcb: truncated blob", 0), 0u) << e.what();
    }
  }
}

// The C array's initialiser lists exactly the blob's bytes.
TEST(BlobWriter, CArrayHoldsTheBlobBytes) {
  Small s;
  const std::vector<unsigned char> blob = make_blob(s.cfg, s.state);
  const std::string c = blob_c_array(blob, "my_model");
  EXPECT_NE(c.find("const unsigned char my_model[" + std::to_string(blob.size()) + "] = {"), std::string::npos);
  EXPECT_NE(c.find("const size_t my_model_bytes = " + std::to_string(blob.size()) + ";"), std::string::npos);
  EXPECT_NE(c.find("__attribute__((aligned(16)))"), std::string::npos);
  const size_t open = c.find("= {\n") + 4, close = c.find("\n};");
  std::vector<unsigned char> parsed;
  const char* p = c.c_str() + open;
  const char* end = c.c_str() + close;
  while (p < end) {
    char* next = nullptr;
    const long v = std::strtol(p, &next, 10);
    ASSERT_NE(next, p);
    ASSERT_TRUE(v >= 0 && v <= 255);
    parsed.push_back(static_cast<unsigned char>(v));
    p = next;
    while (p < end && (*p == ',' || *p == '\n')) ++p;
  }
  EXPECT_EQ(parsed, blob);
  EXPECT_THROW(blob_c_array(blob, "1bad"), rc::Error);
  EXPECT_THROW(blob_c_array(blob, "bad-name"), rc::Error);
}

// Names that would make the C file fail to compile are refused: keywords of any C standard, the
// file's own size_t, and identifiers C reserves; ordinary names (a leading _ and lower case too) pass.
TEST(BlobWriter, CArraySymbolMustCompile) {
  for (const char* bad : {"int", "const", "while", "bool", "true", "nullptr", "_Bool", "__x", "size_t", "", "a b", "x\n"})
    EXPECT_THROW(check_c_identifier(bad), rc::Error) << bad;
  for (const char* good : {"model", "_model", "m1", "Int", "integer", "x"}) EXPECT_NO_THROW(check_c_identifier(good)) << good;
}

TEST(BlobCli, ExportBlobCArrayAndInspect) {
  RC_REQUIRE_BINARY();
  rc::testing::TempDir dir;
  const std::string golden = rc::testing::golden_dir() + "/j3_t8_n3.tns";
  auto run = [&](const std::vector<std::string>& a) { return rc::testing::run_reschunk(dir, a); };
  ASSERT_EQ(run({"import", "--tns", golden, "--prefix", "after.", "--out", dir.file("m.ckpt")}).status, 0);
  const auto ex = run({"export", "--checkpoint", dir.file("m.ckpt"), "--format", "blob", "--out", dir.file("m.rcb")});
  ASSERT_EQ(ex.status, 0) << ex.output;
  EXPECT_NE(ex.output.find("weights blob (version 2, BatchNorm folded)"), std::string::npos) << ex.output;
  // --batchnorm keep: the version-1 layout, as export wrote before folding existed.
  const auto kept = run({"export", "--checkpoint", dir.file("m.ckpt"), "--format", "blob", "--batchnorm", "keep", "--out",
                         dir.file("k.rcb")});
  ASSERT_EQ(kept.status, 0) << kept.output;
  EXPECT_NE(kept.output.find("weights blob (version 1, BatchNorm kept)"), std::string::npos) << kept.output;
  const std::string kept_blob = rc::testing::read_all(dir.file("k.rcb"));
  ASSERT_GT(kept_blob.size(), 12u);
  EXPECT_EQ(kept_blob[8], 1);
  const auto ki = run({"inspect", dir.file("k.rcb")});
  ASSERT_EQ(ki.status, 0) << ki.output;
  for (const char* want : {"version 1", "batchnorm: kept", "gc_block_1.0.bn1.running_var"})
    EXPECT_NE(ki.output.find(want), std::string::npos) << want << "\n" << ki.output;
  const auto bad_bn = run({"export", "--checkpoint", dir.file("m.ckpt"), "--format", "blob", "--batchnorm", "half",
                           "--out", dir.file("h.rcb")});
  EXPECT_EQ(bad_bn.status, 2);
  EXPECT_NE(bad_bn.output.find("--batchnorm must be fold or keep, got 'half'"), std::string::npos) << bad_bn.output;
  const auto ca = run({"export", "--checkpoint", dir.file("m.ckpt"), "--format", "c-array", "--out", dir.file("m.c")});
  ASSERT_EQ(ca.status, 0) << ca.output;
  const std::string blob = rc::testing::read_all(dir.file("m.rcb"));
  EXPECT_NE(rc::testing::read_all(dir.file("m.c")).find("reschunk_model[" + std::to_string(blob.size()) + "]"),
            std::string::npos);
  const auto in = run({"inspect", dir.file("m.rcb")});
  ASSERT_EQ(in.status, 0) << in.output;
  for (const char* want : {"version 2", "config: joints 3, nodes 9, t_in 8, t_out 8, hidden 6, chunks 3, GC blocks per stack 3",
                           "batchnorm: folded", "chunk lengths: 4 2 2", "checksum: ", "(ok)", "arena at batch 1: ",
                           "gc_block_1.0.bn1.scale", "end_gcn_1.3.gcn.bias"})
    EXPECT_NE(in.output.find(want), std::string::npos) << want << "\n" << in.output;
  // A corrupted blob: one line naming the file and the problem, status 2.
  std::string bad = blob;
  bad[bad.size() / 2] = char(bad[bad.size() / 2] ^ 1);
  dir.write("bad.rcb", bad);
  const auto b = run({"inspect", dir.file("bad.rcb")});
  EXPECT_EQ(b.status, 2);
  EXPECT_NE(b.output.find("bad.rcb: corrupted blob: checksum mismatch"), std::string::npos) << b.output;
  const auto f = run({"export", "--checkpoint", dir.file("m.ckpt"), "--format", "onnx", "--out", dir.file("x")});
  EXPECT_EQ(f.status, 2);
  EXPECT_NE(f.output.find("--format must be tns, npz, blob or c-array"), std::string::npos) << f.output;
}

}  // namespace
}  // namespace rc::deploy
