// ResChunk's state visit and the layer table (infer/blob_format.hpp) describe the same trunk: for
// several configurations (chunk counts, stack depths) every table tensor is a state entry of the
// table's name and shape, and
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
  int joints, t_in, t_out, hidden, n_chunks, stack_blocks;
  bool single_scale;
};

std::string name_of(const infer::TrunkLayout& t, uint32_t layer, uint32_t role, bool folded = false) {
  char buf[96];
  const size_t len = infer::tensor_name(t, layer, role, folded, buf, sizeof buf);
  return std::string(buf, len);
}

TEST(LayerTable, ResChunkStateMatchesTheTableForSeveralConfigurations) {
  const Case cases[] = {{3, 8, 8, 4, 3, 3, false}, {4, 7, 7, 6, 1, 1, true}, {5, 12, 12, 3, 6, 2, false},
                        {2, 4, 4, 2, 2, 5, true}};
  for (const Case& c : cases) {
    Config cfg;
    cfg.num_joints = c.joints, cfg.t_in = c.t_in, cfg.t_out = c.t_out, cfg.hidden = c.hidden;
    cfg.encoder_hidden = cfg.encoder_mlp_hidden = 4;
    cfg.n_chunks = c.n_chunks, cfg.stack_blocks = c.stack_blocks, cfg.single_scale = c.single_scale;
    ResChunk model(cfg, 1);
    core::Bundle state;
    model.save_state(state);
    const uint32_t n = uint32_t(c.n_chunks), K = uint32_t(cfg.nodes());
    const infer::TrunkLayout t{n, uint32_t(c.stack_blocks)};
    const infer::TrunkDims dims{K, uint32_t(c.t_in), uint32_t(c.t_out), uint32_t(c.hidden), t};
    std::set<std::string> table;
    for (uint32_t layer = 0; layer < infer::layer_count(t); ++layer)
      for (uint32_t role = 0; role < infer::layer_roles(t, layer, false); ++role) {
        const std::string name = name_of(t, layer, role);
        table.insert(name);
        ASSERT_TRUE(state.has_f32(name)) << name;
        const infer::Shape2 s = infer::tensor_shape(dims, layer, role);
        const bool matrix = role == infer::kWeight || role == infer::kAtt;
        const core::Shape want = matrix ? core::Shape{s.d0, s.d1} : core::Shape{s.d0};
        EXPECT_EQ(state.f32(name).shape(), want) << name;
      }
    EXPECT_EQ(table.size(), size_t(infer::tensor_count(t))) << "names are unique";
    EXPECT_EQ(infer::stack_blocks_of(infer::tensor_count(t), n, false), t.stack_blocks);
    EXPECT_EQ(infer::stack_blocks_of(infer::tensor_count(t, true), n, true), t.stack_blocks);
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
  const infer::TrunkLayout t{4, 3};  // the authors' stacks of 3 GC blocks
  const uint32_t n = t.n_chunks;
  EXPECT_EQ(infer::layer_count(t), 1 + (n + 1) * 3 * infer::kBlockLayers + 1);
  EXPECT_EQ(name_of(t, infer::chunk_layer(t, 2, 1, 1), infer::kBnVar), "gc_block_3.1.bn2.running_var");
  EXPECT_EQ(name_of(t, infer::decoder_layer(t, 2, 0), infer::kAtt), "end_gcn_1.2.gc1.att");
  EXPECT_EQ(name_of(t, infer::out_layer(t), infer::kBias), "end_gcn_1.3.gcn.bias");
  EXPECT_EQ(name_of(t, infer::stem_layer(), infer::kBnMean), "start_gcn.bn1d.running_mean");
  EXPECT_EQ(name_of(t, infer::stem_layer(), infer::kBnShift, true), "start_gcn.bn1d.shift");
  for (uint32_t c = 0; c < n; ++c)
    for (uint32_t b = 0; b < t.stack_blocks; ++b)
      for (uint32_t l = 0; l < infer::kBlockLayers; ++l) {
        const infer::LayerPlace p = infer::layer_place(t, infer::chunk_layer(t, c, b, l));
        EXPECT_TRUE(p.place == infer::Place::kChunk && p.chunk == c && p.block == b && p.layer == l);
        const infer::LayerPlace d = infer::layer_place(t, infer::decoder_layer(t, b, l));
        EXPECT_TRUE(d.place == infer::Place::kDecoder && d.block == b && d.layer == l);
      }
  EXPECT_TRUE(infer::layer_place(t, infer::out_layer(t)).place == infer::Place::kOut);
  const infer::TrunkLayout deep{4, 11};  // the output layer is named after the stack's depth
  EXPECT_EQ(name_of(deep, infer::out_layer(deep), infer::kWeight), "end_gcn_1.11.gcn.weight");
  EXPECT_EQ(name_of(deep, infer::decoder_layer(deep, 10, 1), infer::kBnBias), "end_gcn_1.10.bn2.bias");
  char small[8];
  EXPECT_EQ(infer::tensor_name(t, 1, infer::kWeight, false, small, sizeof small), 0u) << "too small a buffer";
  EXPECT_EQ(small[7], '\0');
}

// A blob's tensor count implies its stack depth; any count that no depth in 1..kMaxStackBlocks
// gives is refused (0), a count near 2^32 included.
TEST(LayerTable, StackDepthFromTheTensorCount) {
  for (uint32_t n : {1u, 2u, 6u, 4096u})
    for (uint32_t s : {1u, 3u, 7u, infer::kMaxStackBlocks})
      for (bool folded : {false, true}) {
        const uint32_t count = infer::tensor_count(infer::TrunkLayout{n, s}, folded);
        EXPECT_EQ(infer::stack_blocks_of(count, n, folded), s) << n << " chunks, " << s << " blocks";
        EXPECT_EQ(infer::stack_blocks_of(count + 1, n, folded), 0u);
        EXPECT_EQ(infer::stack_blocks_of(count - infer::layer_roles(folded), n, folded), 0u);
      }
  EXPECT_EQ(infer::stack_blocks_of(infer::tensor_count(infer::TrunkLayout{2, infer::kMaxStackBlocks + 1}), 2, false), 0u);
  EXPECT_EQ(infer::stack_blocks_of(0xFFFFFFFFu, 6, false), 0u);
  EXPECT_EQ(infer::stack_blocks_of(0, 6, false), 0u);
  EXPECT_EQ(infer::stack_blocks_of(infer::kOutRoles, 6, false), 0u);
}

}  // namespace
}  // namespace rc::model
