// Predefined joint groups for the "Fixed" ablation (paper Table 3, Sec. 4.3 "Automatic Joint
// Grouping"): the learned grouping is replaced by a fixed body-part split in the spirit of
// MSR-GCN's part-based coarse scales (Dang et al. 2021). With ResChunk's two groups we use
// torso (label 0) vs limbs (label 1); the exact joint lists per dataset, in model joint indices,
// are in docs/ablations.md. A joint belongs to the limbs when its rotation swings a limb bone
// (hip/shoulder joint and below), to the torso otherwise (root, pelvis, spine, neck, head, clavicles).
#pragma once

#include <string>
#include <vector>

namespace rc::run {

// Labels for model joints 0..nj-1. nj = 21 (H3.6M used joints), 24 (CMU), 11 (synthetic figure);
// anything else is an rc::Error naming `where`.
std::vector<int> limbs_torso_labels(int num_joints, const std::string& where);

}  // namespace rc::run
