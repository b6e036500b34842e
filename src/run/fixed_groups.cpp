// Torso / limbs labels per dataset (docs/ablations.md has the same tables with joint names).
#include "run/fixed_groups.hpp"

#include "core/error.hpp"

namespace rc::run {

std::vector<int> limbs_torso_labels(int num_joints, const std::string& where) {
  switch (num_joints) {
    case 21:
      // H3.6M used joints [0 1 2 3 4 6 7 8 9 11 12 13 14 16 17 18 19 24 25 26 27]:
      // torso = Hips, Spine, Spine1, Neck, Head, LeftShoulder, RightShoulder.
      return {0, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 1, 1, 1, 0, 1, 1, 1};
    case 24:
      // CMU used joints [0 1 2 3 4 5 8 9 10 11 13 14 15 16 17 18 21 22 23 26 29 30 31 34]:
      // torso = 0 root, 1 hip joint (pelvis bone), 13-18 spine/neck/head, 29 clavicle.
      return {0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 0, 1, 1, 1};
    case 11:
      // synthetic figure [hips spine neck l_shoulder l_elbow r_shoulder r_elbow l_hip l_knee r_hip r_knee].
      return {0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1};
    default:
      rc::fail(where + "fixed_labels = limbs_torso is defined for 21 (H3.6M), 24 (CMU) or 11 (synthetic) joints, not " +
               std::to_string(num_joints) + "; give one label per joint instead");
  }
}

}  // namespace rc::run
