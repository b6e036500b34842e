// Forward kinematics of the field (row vectors, docs/protocols.md §3b): p_j = o_j * G_par + p_par,
// G_j = R_j * G_par with R_j = expmap_to_rotmat_martinez(triplet j). Root rotation/translation
// are applied as given (callers zero them for evaluation); no per-joint translation is added.
// BVH skeletons use a different (column-vector) FK, see bvh.hpp.
#pragma once

#include <vector>

#include "motion/rotation.hpp"
#include "motion/skeleton.hpp"

namespace rc::motion {

// rotations: 3*num_joints doubles (joint j at 3j). Returns num_joints positions (root at 0,0,0
// plus the rotated offset o_0, which is zero for both fixed skeletons).
std::vector<Vec3> fk_expmap(const Skeleton& s, const double* rotations);

// Same, plus a root translation (times s.root_scale, in offset units) added to every joint.
std::vector<Vec3> fk_expmap(const Skeleton& s, const double* rotations, const Vec3& root_position);

}  // namespace rc::motion
