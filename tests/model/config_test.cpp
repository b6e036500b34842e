// Config: the chunk-length rule, the coarse tap, validation messages.
#include "model/config.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace rc::model {
namespace {

TEST(Config, ChunkLengthsFirstChunkTakesTheRemainder) {
  Config c;  // T = 25, 6 chunks: floor(25/6) = 4, first 25 - 5*4 = 5
  EXPECT_EQ(c.chunk_lengths(), (std::vector<int>{5, 4, 4, 4, 4, 4}));
  c.t_in = c.t_out = 12;
  EXPECT_EQ(c.chunk_lengths(), (std::vector<int>{2, 2, 2, 2, 2, 2}));
  c.t_in = c.t_out = 14, c.n_chunks = 4;
  EXPECT_EQ(c.chunk_lengths(), (std::vector<int>{5, 3, 3, 3}));
  c.n_chunks = 1;
  EXPECT_EQ(c.chunk_lengths(), (std::vector<int>{14}));
  c.t_in = c.t_out = 25, c.n_chunks = 7;  // paper "7ch": floor(25/7) = 3, first 25 - 18 = 7
  EXPECT_EQ(c.chunk_lengths(), (std::vector<int>{7, 3, 3, 3, 3, 3, 3}));
  c.one_chunk_global_residual = true;
  EXPECT_EQ(c.chunk_lengths(), (std::vector<int>{25}));
}

TEST(Config, CoarseTapIsTheSecondToLastChunk) {
  Config c;
  EXPECT_EQ(c.coarse_tap(), 5);
  c.n_chunks = 2;
  EXPECT_EQ(c.coarse_tap(), 1);
  c.n_chunks = 1;
  EXPECT_EQ(c.coarse_tap(), 1);
}

TEST(Config, SizesOfThePaperConfig) {
  Config c;
  EXPECT_EQ(c.nodes(), 63);
  EXPECT_EQ(c.edges(), 420);
  EXPECT_NO_THROW(c.validate());
}

TEST(Config, NonsenseIsRejected) {
  auto bad = [](auto change) {
    Config c;
    change(c);
    EXPECT_THROW(c.validate(), rc::Error);
  };
  bad([](Config& c) { c.t_out = 24; });
  bad([](Config& c) { c.num_joints = 1; });
  bad([](Config& c) { c.n_chunks = 0; });
  bad([](Config& c) { c.n_chunks = 26; });
  bad([](Config& c) { c.n_groups = 22; });
  bad([](Config& c) { c.gcn_dropout = 1.0f; });
  bad([](Config& c) { c.fixed_labels = {0, 1}; });
  bad([](Config& c) { c.encoder_mlp_num_layers = 1; });
  bad([](Config& c) { c.distance_threshold = -1; });
}

}  // namespace
}  // namespace rc::model
