// The one extension rule of every command: the last '.' of the file name on, any ASCII case.
#include "core/file_extension.hpp"

#include <gtest/gtest.h>

namespace rc::core {
namespace {

TEST(FileExtension, LowerCaseFromTheLastDotOfTheFileName) {
  EXPECT_EQ(lower_extension("takes/Walk.BVH"), ".bvh");
  EXPECT_EQ(lower_extension("a.tar.NpZ"), ".npz");
  EXPECT_EQ(lower_extension("dir.bvh/clip"), "");   // the folder's dot is not the file's
  EXPECT_EQ(lower_extension("README"), "");
  EXPECT_EQ(lower_extension(".bvh"), "");           // a hidden file's name, not an extension
  EXPECT_EQ(lower_extension("clip."), ".");
  EXPECT_TRUE(has_extension("clip.BVH", ".bvh"));
  EXPECT_TRUE(has_extension("m.C", ".c"));
  EXPECT_FALSE(has_extension("clip.bvh.txt", ".bvh"));
  EXPECT_FALSE(has_extension("clipbvh", ".bvh"));
}

}  // namespace
}  // namespace rc::core
