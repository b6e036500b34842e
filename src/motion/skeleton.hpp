// The two fixed skeletons of the benchmark datasets: H3.6M (32 joints, offsets in mm,
// docs/protocols.md §3b) and CMU Mocap (38 joints, offsets = 70 x docs/protocols.md §4), with the joint
// subsets ResChunk models (docs/skeletons.md). A Skeleton is flat arrays: parents before children.
// Does not read skeletons from files (see bvh.hpp) and holds no motion.
#pragma once

#include <string>
#include <vector>

#include "motion/rotation.hpp"

namespace rc::motion {

struct Skeleton {
  std::vector<std::string> names;
  std::vector<int> parents;   // parents[j] < j, -1 for the root (checked by validate())
  std::vector<Vec3> offsets;  // bone vector from the parent, in the parent's frame
  // Offset units per unit of a clip's root_position: 1, except CMU (70), whose data stores the
  // root translation in the ASF units the offsets were multiplied from.
  double root_scale = 1.0;
  std::string length_unit;  // of the offsets, for file headers; empty: unknown (a file's own unit)

  int num_joints() const { return static_cast<int>(parents.size()); }
  int find(const std::string& name) const;  // index of a joint name, -1 if absent
  void validate() const;                    // rc::Error on inconsistent sizes or parent order
};

const Skeleton& h36m_skeleton();  // 32 joints, offsets in mm (docs/protocols.md §3b)
const Skeleton& cmu_skeleton();   // 38 joints, offsets = 70 x values of docs/protocols.md §4, root_scale 70
// The H3.6M or CMU skeleton if `names` are its joint names in order, else nullptr.
const Skeleton* dataset_skeleton(const std::vector<std::string>& names);
const std::vector<int>& h36m_used_joints();  // the 21 ResChunk joints
const std::vector<int>& cmu_used_joints();   // the 24 ResChunk joints

}  // namespace rc::motion
