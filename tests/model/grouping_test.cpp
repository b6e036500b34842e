// Coarse scale group means and the per-sample grouping of relation-matrix rows.
#include "model/grouping.hpp"

#include <gtest/gtest.h>

namespace rc::model {
namespace {

TEST(Grouping, GroupMeansPerCoordinateAndFrame) {
  // 3 joints (K = 9), T = 2; joints 0 and 2 in group 5, joint 1 alone in group 0
  core::Tensor x({1, 9, 2});
  for (int k = 0; k < 9; ++k)
    for (int t = 0; t < 2; ++t) x[k * 2 + t] = float(10 * k + t);
  const core::IntTensor lab({1, 3}, {5, 0, 5});
  const core::Tensor m = group_means(x, lab, 3);
  for (int c = 0; c < 3; ++c)
    for (int t = 0; t < 2; ++t) {
      const float want = (x[(0 + c) * 2 + t] + x[(6 + c) * 2 + t]) / 2;  // joints 0 and 2
      EXPECT_EQ(m[(0 + c) * 2 + t], want);
      EXPECT_EQ(m[(6 + c) * 2 + t], want);
      EXPECT_EQ(m[(3 + c) * 2 + t], x[(3 + c) * 2 + t]);  // a group of one keeps its value
    }
}

TEST(Grouping, RowsOfTheRelationMatrixAreClustered) {
  // 4 joints: d(row 0, row 1) = d(row 2, row 3) = sqrt(0.5), every cross distance sqrt(0.9)
  // -> {0, 1} vs {2, 3}
  core::Tensor rel({1, 4, 4}, {0, .5f, .7f, .7f, .5f, 0, .7f, .7f, .6f, .6f, 0, .5f, .6f, .6f, .5f, 0});
  const Grouping g = group_joints(rel, GroupingMode::NClusters, 2, 0.0);
  EXPECT_EQ(g.labels[0], g.labels[1]);
  EXPECT_EQ(g.labels[2], g.labels[3]);
  EXPECT_NE(g.labels[0], g.labels[2]);
  EXPECT_EQ(g.merge_ids.shape(), (core::Shape{1, 3, 2}));
  // threshold above every merge distance: one group; 0: every joint its own group
  EXPECT_EQ(group_joints(rel, GroupingMode::DistanceThreshold, 2, 100.0).labels.values(),
            (std::vector<int64_t>{0, 0, 0, 0}));
  const Grouping all = group_joints(rel, GroupingMode::DistanceThreshold, 2, 0.0);
  std::vector<int64_t> s(all.labels.values().begin(), all.labels.values().end());
  std::sort(s.begin(), s.end());
  EXPECT_EQ(s, (std::vector<int64_t>{0, 1, 2, 3}));
}

}  // namespace
}  // namespace rc::model
