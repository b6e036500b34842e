// Tests for src/motion/skeleton.cpp: the constants of docs/skeletons.md / docs/protocols.md §3b and 4
// (sizes, parents, offsets, the joint twins docs/protocols.md names) and validate().
#include "motion/skeleton.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace rc::motion {
namespace {

TEST(Skeleton, H36mConstants) {
  const Skeleton& s = h36m_skeleton();
  ASSERT_EQ(s.num_joints(), 32);
  EXPECT_EQ(s.names.size(), 32u);
  EXPECT_EQ(s.offsets.size(), 32u);
  const std::vector<int> parents = {-1, 0, 1, 2, 3, 4, 0, 6, 7, 8, 9, 0, 11, 12, 13, 14,
                                    12, 16, 17, 18, 19, 20, 19, 22, 12, 24, 25, 26, 27, 28, 27, 30};
  EXPECT_EQ(s.parents, parents);
  EXPECT_EQ(s.names[0], "Hips");
  EXPECT_EQ(s.names[3], "RightFoot");
  EXPECT_EQ(s.names[17], "LeftArm");
  EXPECT_EQ(s.names[31], "RightWristSite");
  EXPECT_EQ(s.find("Head"), 14);
  EXPECT_EQ(s.find("NoSuchJoint"), -1);
  EXPECT_EQ(s.offsets[1], (Vec3{-132.948591, 0, 0}));
  EXPECT_EQ(s.offsets[26], (Vec3{0, 278.892924, 0}));
  EXPECT_EQ(s.offsets[30], (Vec3{0, 137.499922, 0}));
  // docs/protocols.md §3b: 16 and 24 share parent and offset with 13; 20, 23, 28, 31 have zero offsets.
  for (int j : {16, 24}) {
    EXPECT_EQ(s.parents[j], s.parents[13]);
    EXPECT_EQ(s.offsets[j], s.offsets[13]);
  }
  for (int j : {20, 23, 28, 31}) EXPECT_EQ(s.offsets[j], (Vec3{0, 0, 0}));
  EXPECT_NO_THROW(s.validate());
}

TEST(Skeleton, CmuConstants) {
  const Skeleton& s = cmu_skeleton();
  ASSERT_EQ(s.num_joints(), 38);
  const std::vector<int> parents = {-1, 0, 1, 2, 3, 4, 5, 0, 7, 8, 9, 10, 11, 0, 13, 14, 15, 16, 17, 18,
                                    15, 20, 21, 22, 23, 24, 25, 23, 27, 15, 29, 30, 31, 32, 33, 34, 32, 36};
  EXPECT_EQ(s.parents, parents);
  // 70 x docs/protocols.md §4.
  EXPECT_DOUBLE_EQ(s.offsets[2][0], 70 * 1.65674);
  EXPECT_DOUBLE_EQ(s.offsets[2][1], 70 * -1.80282);
  EXPECT_DOUBLE_EQ(s.offsets[2][2], 70 * 0.62477);
  EXPECT_DOUBLE_EQ(s.offsets[37][0], 70 * -0.59786);
  EXPECT_DOUBLE_EQ(s.offsets[37][2], 70 * 0.59786);
  EXPECT_DOUBLE_EQ(s.offsets[22][0], 70 * 4.86513);
  EXPECT_EQ(s.offsets[0], (Vec3{0, 0, 0}));
  // Names are unique.
  for (int a = 0; a < 38; ++a)
    for (int b = a + 1; b < 38; ++b) EXPECT_NE(s.names[static_cast<size_t>(a)], s.names[static_cast<size_t>(b)]);
  EXPECT_NO_THROW(s.validate());
}

TEST(Skeleton, UsedJoints) {
  EXPECT_EQ(h36m_used_joints(), (std::vector<int>{0, 1, 2, 3, 4, 6, 7, 8, 9, 11, 12, 13, 14, 16, 17, 18, 19, 24, 25, 26, 27}));
  EXPECT_EQ(cmu_used_joints(),
            (std::vector<int>{0, 1, 2, 3, 4, 5, 8, 9, 10, 11, 13, 14, 15, 16, 17, 18, 21, 22, 23, 26, 29, 30, 31, 34}));
  EXPECT_EQ(h36m_used_joints().size() * 3, 63u);  // K = 63 graph nodes
  EXPECT_EQ(cmu_used_joints().size() * 3, 72u);   // K = 72
}

TEST(Skeleton, ValidateRejectsBadSkeletons) {
  Skeleton s;
  EXPECT_THROW(s.validate(), rc::Error);  // empty
  s.names = {"a", "b"};
  s.parents = {-1, 1};  // parent not before child
  s.offsets = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_THROW(s.validate(), rc::Error);
  s.parents = {-1, 0};
  EXPECT_NO_THROW(s.validate());
  s.offsets.pop_back();
  EXPECT_THROW(s.validate(), rc::Error);
  s.offsets = {{0, 0, 0}, {1, 0, 0}};
  s.parents = {0, 0};
  EXPECT_THROW(s.validate(), rc::Error);
}

}  // namespace
}  // namespace rc::motion
