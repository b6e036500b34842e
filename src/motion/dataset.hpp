// The two benchmark datasets as ResChunk trains on them (paper, "Datasets"): H3.6M subjects /
// CMU folders read from the expmap text files, downsampled 50 -> 25 Hz by keeping every second
// frame (Python x[0::2], docs/protocols.md §1) and reduced to the used joints (21 / 24, docs/skeletons.md):
// channel k = 3 j + c is component c of the expmap of used joint j (joint 0 = root orientation).
// Files that the standard layout names but the folder lacks are listed by name in
// MotionSet::missing (never an error); a malformed file is an rc::Error naming it.
// Training windows are in windows.hpp; the evaluation protocols read the files themselves (eval/).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "motion/expmap_text.hpp"
#include "motion/skeleton.hpp"

namespace rc::motion {

enum class DatasetId { h36m, cmu };

// Constants of one dataset (names fixed by the literature; docs/protocols.md §1).
struct DatasetInfo {
  DatasetId id;
  std::string name;                  // "h36m" or "cmu"
  int64_t values_per_frame;          // 99 / 117: root position + num_joints expmap triplets
  int num_joints;                    // 32 / 38
  const Skeleton* skeleton;          // h36m_skeleton() / cmu_skeleton()
  const std::vector<int>* used_joints;  // the 21 / 24 ResChunk joints
  std::vector<std::string> actions;  // 15 / 8, in the literature's order

  int64_t channels() const { return 3 * static_cast<int64_t>(used_joints->size()); }  // K = 63 / 72
};

const DatasetInfo& dataset_info(DatasetId id);
// "h36m" or "cmu"; anything else is an rc::Error naming `what` (e.g. "--dataset").
DatasetId parse_dataset(const std::string& name, const std::string& what = "dataset");

// The H3.6M splits. Paper: train S1 S6 S7 S8 S9, validation S11, test S5. The authors' code
// (preprocess_datasets.py): train S1 S6 S7 S8 S9 S11, validation = test = S5.
struct H36mSplit {
  std::vector<int> train, validation, test;
};
H36mSplit h36m_split_paper();
H36mSplit h36m_split_authors();

// One motion sequence reduced to the used joints.
struct MotionSequence {
  std::string name;      // "S1/walking_1" or "train/walking/walking_3"
  std::string action;    // "walking"
  std::string subject;   // "S1" (H3.6M) or the CMU split folder "train" / "test"
  int subaction = 0;     // 1 or 2 (H3.6M), the file number n (CMU)
  int64_t frames = 0;
  int64_t channels = 0;  // K
  std::vector<float> data;  // frames x K, row-major: data[f*K + k]

  const float* frame(int64_t f) const { return data.data() + f * channels; }
};

struct MotionSet {
  DatasetId dataset = DatasetId::h36m;
  double fps = 25.0;                       // 50 / downsample step
  int64_t channels = 0;                    // K
  std::vector<MotionSequence> sequences;   // subject/split order, then action order, then number
  std::vector<std::string> missing;        // files the layout names but the folder lacks ("S5/waiting_1.txt")

  int64_t total_frames() const;
};

struct LoadOptions {
  std::vector<std::string> actions;  // empty = all actions of the dataset
  int downsample = 2;                // keep frames 0, step, 2 step, ...; 2 = 25 Hz, 1 = 50 Hz
};

// H3.6M: dir holds S{n}/{action}_{1,2}.txt. rc::Error if dir is not a folder, a subject number
// is not one of 1 5 6 7 8 9 11 or an action is unknown.
MotionSet load_h36m(const std::string& dir, const std::vector<int>& subjects, const LoadOptions& options = {});
// CMU: dir holds {train,test}/{action}/{action}_{n}.txt; split = "train" or "test". Every file
// {action}_{n}.txt present is read (any n, in increasing n); the standard layout's files
// (train n = 1..5, test n = 1) that are absent are listed in missing.
MotionSet load_cmu(const std::string& dir, const std::string& split, const LoadOptions& options = {});

// The used-joint channels of one full frame (values_per_frame doubles): out[3 j + c] =
// frame[3 + 3 used[j] + c]. Shared by the loaders and the evaluator.
void select_used_channels(const DatasetInfo& info, const double* full_frame, float* out);
void select_used_channels(const DatasetInfo& info, const double* full_frame, double* out);
// Writes K used-joint channels back into a full frame (the other values are left as they are).
void scatter_used_channels(const DatasetInfo& info, const float* channels, double* full_frame);

// Reads one expmap file if it exists; returns false (and appends `relative` to *missing) if not.
bool read_if_present(const std::string& dir, const std::string& relative, int64_t values_per_frame,
                     ExpmapSequence* out, std::vector<std::string>* missing);

}  // namespace rc::motion
