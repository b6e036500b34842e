// ResChunk's state visit and the layer table (infer/blob_format.hpp) describe the same trunk: for
// several configurations every table tensor is a state entry of the table's name and shape, and
// every trunk entry of the model (start_gcn, gc_block_1..n, end_gcn_1) is a table tensor. The
// blob writer, the core's reader and forward walk the trunk through the same table.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "core/bundle.hpp"
#include "infer/blob_format.hpp"
#include "model/reschunk.hpp"

namespace rc::model {
namespace {

struct Case {
  int joints, t_in, t_out, hidden, n_chunks;
  bool single_scale;
};

std::string name_of(uint32_t n, uint32_t layer, uint32_t role, bool folded = false) {
  char buf[96];
  const size_t len = infer::tensor_name(n, layer, role, folded, buf, sizeof buf);
  return std::string(buf, len);
}

TEST(LayerTable, ResChunkStateMatchesTheTableForSeveralConfigurations) {
  const Case cases[] = {{3, 8, 8, 4, 3, false}, {4, 7, 7, 6, 1, true}, {5, 12, 12, 3, 6, false}, {2, 4, 4, 2, 2, true}};
  for (const Case& c : cases) {
    Config cfg;
    cfg.num_joints = c.joints, cfg.t_in = c.t_in, cfg.t_out = c.t_out, cfg.hidden = c.hidden;
    cfg.encoder_hidden = cfg.encoder_mlp_hidden = 4;
    cfg.n_chunks = c.n_chunks, cfg.single_scale = c.single_scale;
    ResChunk model(cfg, 1);
    core::Bundle state;
    model.save_state(state);
    const uint32_t n = uint32_t(c.n_chunks), K = uint32_t(cfg.nodes());
    const infer::TrunkDims dims{K, uint32_t(c.t_in), uint32_t(c.t_out), uint32_t(c.hidden), n};
    std::set<std::string> table;
    for (uint32_t layer = 0; layer < infer::layer_count(n); ++layer)
      for (uint32_t role = 0; role < infer::layer_roles(n, layer, false); ++role) {
        const std::string name = name_of(n, layer, role);
        table.insert(name);
        ASSERT_TRUE(state.has_f32(name)) << name;
        const infer::Shape2 s = infer::tensor_shape(dims, layer, role);
        const bool matrix = role == infer::kWeight || role == infer::kAtt;
        const core::Shape want = matrix ? core::Shape{s.d0, s.d1} : core::Shape{s.d0};
        EXPECT_EQ(state.f32(name).shape(), want) << name;
      }
    EXPECT_EQ(table.size(), size_t(infer::tensor_count(n))) << "names are unique";
    // The other direction: the model's trunk entries (f32, not the coarse gc_block_{n+1}) are the table's.
    size_t trunk = 0;
    const std::string coarse = "gc_block_" + std::to_string(n + 1) + ".";
    for (const std::string& name : state.names()) {
      const bool in_trunk = name.rfind("start_gcn.", 0) == 0 || name.rfind("end_gcn_1.", 0) == 0 ||
                            (name.rfind("gc_block_", 0) == 0 && name.rfind(coarse, 0) != 0);
      if (!in_trunk || !state.has_f32(name)) continue;
      ++trunk;
      EXPECT_TRUE(table.count(name)) << name << " is not in the layer table";
    }
    EXPECT_EQ(trunk, table.size());
  }
}

TEST(LayerTable, PlacesNamesAndIndicesAgree) {
  const uint32_t n = 4;
  EXPECT_EQ(infer::layer_count(n), 1 + (n + 1) * infer::kStackLayers + 1);
  EXPECT_EQ(name_of(n, infer::chunk_layer(2, 1, 1), infer::kBnVar), "gc_block_3.1.bn2.running_var");
  EXPECT_EQ(name_of(n, infer::decoder_layer(n, 2, 0), infer::kAtt), "end_gcn_1.2.gc1.att");
  EXPECT_EQ(name_of(n, infer::out_layer(n), infer::kBias), "end_gcn_1.3.gcn.bias");
  EXPECT_EQ(name_of(n, infer::stem_layer(), infer::kBnMean), "start_gcn.bn1d.running_mean");
  EXPECT_EQ(name_of(n, infer::stem_layer(), infer::kBnShift, true), "start_gcn.bn1d.shift");
  for (uint32_t c = 0; c < n; ++c)
    for (uint32_t b = 0; b < infer::kStackBlocks; ++b)
      for (uint32_t l = 0; l < infer::kBlockLayers; ++l) {
        const infer::LayerPlace p = infer::layer_place(n, infer::chunk_layer(c, b, l));
        EXPECT_TRUE(p.place == infer::Place::kChunk && p.chunk == c && p.block == b && p.layer == l);
        const infer::LayerPlace d = infer::layer_place(n, infer::decoder_layer(n, b, l));
        EXPECT_TRUE(d.place == infer::Place::kDecoder && d.block == b && d.layer == l);
      }
  EXPECT_TRUE(infer::layer_place(n, infer::out_layer(n)).place == infer::Place::kOut);
  char small[8];
  EXPECT_EQ(infer::tensor_name(n, 1, infer::kWeight, false, small, sizeof small), 0u) << "too small a buffer";
  EXPECT_EQ(small[7], '\0');
}

}  // namespace
}  // namespace rc::model
