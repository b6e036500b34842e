// Average-linkage clustering and scikit-learn's labelling on hand-worked examples.
// Expected trees/labels were worked out by hand (UPGMA on a line) and agree with
// scipy.cluster.hierarchy.linkage(X, 'average') and sklearn AgglomerativeClustering(
// linkage='average', metric='euclidean') (values quoted in the comments).
#include "cluster/average_linkage.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.hpp"

namespace rc::cluster {
namespace {

// Points 0, 1, 3, 7 on a line. d01 = 1 -> cluster 4; d(4,2) = (3 + 2)/2 = 2.5 -> cluster 5 =
// {0,1,2}; d(5,3) = (1*4 + 2*6.5)/3 = 17/3 -> root 6. scipy: [[0,1,1,2],[2,4,2.5,3],[3,5,5.667,4]]
Dendrogram line_tree() {
  const std::vector<double> p{0.0, 1.0, 3.0, 7.0};
  return average_linkage(p.data(), 4, 1);
}

TEST(AverageLinkage, HandWorkedLineTree) {
  const Dendrogram t = line_tree();
  ASSERT_EQ(t.merges.size(), 3u);
  EXPECT_EQ(t.merges[0].a, 0);
  EXPECT_EQ(t.merges[0].b, 1);
  EXPECT_DOUBLE_EQ(t.merges[0].distance, 1.0);
  EXPECT_EQ(t.merges[1].a, 2);
  EXPECT_EQ(t.merges[1].b, 4);
  EXPECT_DOUBLE_EQ(t.merges[1].distance, 2.5);
  EXPECT_EQ(t.merges[1].size, 3);
  EXPECT_EQ(t.merges[2].a, 3);
  EXPECT_EQ(t.merges[2].b, 5);
  EXPECT_DOUBLE_EQ(t.merges[2].distance, 17.0 / 3.0);
  EXPECT_EQ(members(t, 5), (std::vector<int64_t>{0, 1, 2}));
}

TEST(AverageLinkage, LabelRuleMostRecentMergeGetsZero) {
  const Dendrogram t = line_tree();
  // the two clusters under the root: 5 = {0,1,2} (newer) -> 0, leaf 3 -> 1.  sklearn: [0 0 0 1]
  EXPECT_EQ(cut_labels(t, 2), (std::vector<int64_t>{0, 0, 0, 1}));
  EXPECT_EQ(cut_labels(t, 1), (std::vector<int64_t>{0, 0, 0, 0}));
  // heap order of -id after splitting 6 then 5: [-4, -3, -2].  sklearn: [0 0 2 1]
  EXPECT_EQ(cut_labels(t, 3), (std::vector<int64_t>{0, 0, 2, 1}));
  // all leaves: sklearn [3 1 2 0]
  EXPECT_EQ(cut_labels(t, 4), (std::vector<int64_t>{3, 1, 2, 0}));
}

TEST(AverageLinkage, TwoPointsJointOneGetsLabelZero) {
  const std::vector<double> p{0.0, 5.0, 1.0, 2.0};  // two 2-d points
  const Dendrogram t = average_linkage(p.data(), 2, 2);
  ASSERT_EQ(t.merges.size(), 1u);
  EXPECT_EQ(cut_labels(t, 2), (std::vector<int64_t>{1, 0}));  // sklearn: [1 0]
}

TEST(AverageLinkage, DistanceThresholdCountsMergesAtOrAbove) {
  const Dendrogram t = line_tree();  // merge distances 1, 2.5, 5.667
  EXPECT_EQ(clusters_for_threshold(t, 2.0), 3);   // sklearn distance_threshold=2.0: [0 0 2 1]
  EXPECT_EQ(clusters_for_threshold(t, 2.5), 3);   // >= : 2.5 itself counts (sklearn: 3 clusters)
  EXPECT_EQ(clusters_for_threshold(t, 3.0), 2);
  EXPECT_EQ(clusters_for_threshold(t, 10.0), 1);
  EXPECT_EQ(clusters_for_threshold(t, 0.0), 4);
}

TEST(AverageLinkage, TwoDimensionalFivePoints) {
  // scipy: [[0,2,1,2],[1,3,2,2],[5,6,10.0744,4],[4,7,19.8899,5]]; sklearn k=2 [0 0 0 0 1],
  // k=3 [2 0 2 0 1], k=4 [0 3 0 2 1]
  const std::vector<double> p{0, 0, 10, 0, 0, 1, 10, 2, 5, 20};
  const Dendrogram t = average_linkage(p.data(), 5, 2);
  EXPECT_EQ(t.merges[2].a, 5);
  EXPECT_EQ(t.merges[2].b, 6);
  EXPECT_NEAR(t.merges[2].distance, 10.07444757, 1e-8);
  EXPECT_NEAR(t.merges[3].distance, 19.88987016, 1e-8);
  EXPECT_EQ(cut_labels(t, 2), (std::vector<int64_t>{0, 0, 0, 0, 1}));
  EXPECT_EQ(cut_labels(t, 3), (std::vector<int64_t>{2, 0, 2, 0, 1}));
  EXPECT_EQ(cut_labels(t, 4), (std::vector<int64_t>{0, 3, 0, 2, 1}));
}

TEST(AverageLinkage, ExactTiesGoToTheSmallestPair) {
  const std::vector<double> p{0.0, 1.0, 2.0};  // d01 = d12 = 1
  const Dendrogram t = average_linkage(p.data(), 3, 1);
  EXPECT_EQ(t.merges[0].a, 0);
  EXPECT_EQ(t.merges[0].b, 1);
}

TEST(AverageLinkage, BadInputIsAnError) {
  const std::vector<double> p{0.0, 1.0};
  EXPECT_THROW(average_linkage(p.data(), 0, 1), rc::Error);
  const std::vector<double> nan{0.0, std::nan("")};
  EXPECT_THROW(average_linkage(nan.data(), 2, 1), rc::Error);
  const Dendrogram t = average_linkage(p.data(), 2, 1);
  EXPECT_THROW(cut_labels(t, 3), rc::Error);
  EXPECT_THROW(cut_labels(t, 0), rc::Error);
  EXPECT_THROW(members(t, 7), rc::Error);
}

}  // namespace
}  // namespace rc::cluster
