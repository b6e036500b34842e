// The H3.6M (32 joints, mm) and CMU (38 joints, 70 x docs/protocols.md §4) skeleton constants and the
// ResChunk joint subsets, copied from docs/skeletons.md / docs/protocols.md §3b and 4. The CMU joint names
// are descriptive labels chosen here (the field's code leaves them unnamed): each joint is named
// after the segment that starts at it, like the H3.6M names.
#include "motion/skeleton.hpp"

#include "core/error.hpp"

namespace rc::motion {

int Skeleton::find(const std::string& name) const {
  for (size_t j = 0; j < names.size(); ++j)
    if (names[j] == name) return static_cast<int>(j);
  return -1;
}

void Skeleton::validate() const {
  if (parents.empty()) rc::fail("skeleton: no joints");
  if (names.size() != parents.size() || offsets.size() != parents.size())
    rc::fail("skeleton: " + std::to_string(parents.size()) + " parents but " + std::to_string(names.size()) +
             " names and " + std::to_string(offsets.size()) + " offsets");
  for (size_t j = 0; j < parents.size(); ++j) {
    const int p = parents[j];
    if (p < -1 || p >= static_cast<int>(j))
      rc::fail("skeleton: joint " + std::to_string(j) + " (" + names[j] + ") has parent " + std::to_string(p) +
               ", expected -1 or an earlier joint");
  }
  if (parents[0] != -1) rc::fail("skeleton: joint 0 must be a root (parent -1)");
}

const Skeleton& h36m_skeleton() {
  static const Skeleton s = [] {
    Skeleton k;
    k.parents = {-1, 0, 1, 2, 3, 4, 0, 6, 7, 8, 9, 0, 11, 12, 13, 14, 12, 16, 17, 18, 19, 20, 19, 22, 12, 24, 25, 26, 27, 28, 27, 30};
    k.names = {"Hips",         "RightUpLeg",     "RightLeg",      "RightFoot",     "RightToeBase",  "RightToeSite",
               "LeftUpLeg",    "LeftLeg",        "LeftFoot",      "LeftToeBase",   "LeftToeSite",   "Spine",
               "Spine1",       "Neck",           "Head",          "HeadSite",      "LeftShoulder",  "LeftArm",
               "LeftForeArm",  "LeftHand",       "LeftHandThumb", "LeftThumbSite", "LeftWristEnd",  "LeftWristSite",
               "RightShoulder", "RightArm",      "RightForeArm",  "RightHand",     "RightHandThumb", "RightThumbSite",
               "RightWristEnd", "RightWristSite"};
    // docs/protocols.md §3b, millimetres.
    k.offsets = {{0, 0, 0},           {-132.948591, 0, 0}, {0, -442.894612, 0}, {0, -454.206447, 0},
                 {0, 0, 162.767078},  {0, 0, 74.999437},   {132.948826, 0, 0},  {0, -442.894413, 0},
                 {0, -454.206590, 0}, {0, 0, 162.767426},  {0, 0, 74.999948},   {0, 0.1, 0},
                 {0, 233.383263, 0},  {0, 257.077681, 0},  {0, 121.134938, 0},  {0, 115.002227, 0},
                 {0, 257.077681, 0},  {0, 151.034226, 0},  {0, 278.882773, 0},  {0, 251.733451, 0},
                 {0, 0, 0},           {0, 0, 99.999627},   {0, 100.000188, 0},  {0, 0, 0},
                 {0, 257.077681, 0},  {0, 151.031437, 0},  {0, 278.892924, 0},  {0, 251.728680, 0},
                 {0, 0, 0},           {0, 0, 99.999888},   {0, 137.499922, 0},  {0, 0, 0}};
    k.length_unit = "mm";
    k.validate();
    return k;
  }();
  return s;
}

const Skeleton& cmu_skeleton() {
  static const Skeleton s = [] {
    Skeleton k;
    k.parents = {-1, 0, 1, 2, 3, 4, 5, 0, 7, 8, 9, 10, 11, 0, 13, 14, 15, 16, 17, 18,
                 15, 20, 21, 22, 23, 24, 25, 23, 27, 15, 29, 30, 31, 32, 33, 34, 32, 36};
    k.names = {"Hips",          "LHipJoint",       "LeftUpLeg",          "LeftLeg",       "LeftFoot",
               "LeftToeBase",   "LeftToeSite",     "RHipJoint",          "RightUpLeg",    "RightLeg",
               "RightFoot",     "RightToeBase",    "RightToeSite",       "LowerBack",     "Spine",
               "Spine1",        "Neck",            "Neck1",              "Head",          "HeadSite",
               "LeftShoulder",  "LeftArm",         "LeftForeArm",        "LeftHand",      "LeftFingerBase",
               "LeftHandIndex", "LeftHandIndexSite", "LeftThumb",        "LeftThumbSite", "RightShoulder",
               "RightArm",      "RightForeArm",    "RightHand",          "RightFingerBase", "RightHandIndex",
               "RightHandIndexSite", "RightThumb", "RightThumbSite"};
    // docs/protocols.md §4 (values / 70); multiplied by 70 below, the field's convention.
    const std::vector<Vec3> base = {
        {0, 0, 0},                  {0, 0, 0},                  {1.65674, -1.80282, 0.62477}, {2.5972, -7.13576, 0},
        {2.49236, -6.8477, 0},      {0.19704, -0.54136, 2.14581}, {0, 0, 1.11249},          {0, 0, 0},
        {-1.6107, -1.80282, 0.62476}, {-2.59502, -7.12977, 0},  {-2.4678, -6.78024, 0},       {-0.23024, -0.63258, 2.13368},
        {0, 0, 1.11569},            {0, 0, 0},                  {0.01961, 2.0545, -0.14112},  {0.01021, 2.06436, -0.05921},
        {0, 0, 0},                  {0.00713, 1.56711, 0.14968}, {0.03429, 1.56041, -0.10006}, {0.01305, 1.6256, -0.05265},
        {0, 0, 0},                  {3.54205, 0.90436, -0.17364}, {4.86513, 0, 0},            {3.35554, 0, 0},
        {0, 0, 0},                  {0.66117, 0, 0},            {0.53306, 0, 0},              {0, 0, 0},
        {0.5412, 0, 0.5412},        {0, 0, 0},                  {-3.49802, 0.75994, -0.32616}, {-5.02649, 0, 0},
        {-3.36431, 0, 0},           {0, 0, 0},                  {-0.73041, 0, 0},             {-0.58887, 0, 0},
        {0, 0, 0},                  {-0.59786, 0, 0.59786}};
    for (const Vec3& o : base) k.offsets.push_back({70.0 * o[0], 70.0 * o[1], 70.0 * o[2]});
    k.root_scale = 70.0;  // the stored root translation is in the unscaled units
    k.length_unit = "mm as the field scales CMU (70 x the data's units; root position = 70 x the expmap file's)";
    k.validate();
    return k;
  }();
  return s;
}

const Skeleton* dataset_skeleton(const std::vector<std::string>& names) {
  if (names == h36m_skeleton().names) return &h36m_skeleton();
  if (names == cmu_skeleton().names) return &cmu_skeleton();
  return nullptr;
}

const std::vector<int>& h36m_used_joints() {
  static const std::vector<int> v = {0, 1, 2, 3, 4, 6, 7, 8, 9, 11, 12, 13, 14, 16, 17, 18, 19, 24, 25, 26, 27};
  return v;
}

const std::vector<int>& cmu_used_joints() {
  static const std::vector<int> v = {0, 1, 2, 3, 4, 5, 8, 9, 10, 11, 13, 14, 15, 16, 17, 18, 21, 22, 23, 26, 29, 30, 31, 34};
  return v;
}

}  // namespace rc::motion
