// Dataset loading (see dataset.hpp): file layout, 50 -> 25 Hz downsampling, used-joint channels.
// The layout facts (file names, splits, which files the stored copies lack) are in docs/protocols.md §1 and docs/evaluation.md.
#include "motion/dataset.hpp"

#include <algorithm>
#include <filesystem>
#include <map>

#include "core/error.hpp"
#include "core/quote.hpp"

namespace rc::motion {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string>& h36m_action_list() {
  static const std::vector<std::string> a = {
      "walking", "eating", "smoking", "discussion", "directions", "greeting", "phoning", "posing",
      "purchases", "sitting", "sittingdown", "takingphoto", "waiting", "walkingdog", "walkingtogether"};
  return a;
}

const std::vector<std::string>& cmu_action_list() {
  static const std::vector<std::string> a = {"basketball", "basketball_signal", "directing_traffic", "jumping",
                                             "running", "soccer", "walking", "washwindow"};
  return a;
}

std::vector<std::string> resolve_actions(const DatasetInfo& info, const std::vector<std::string>& wanted) {
  if (wanted.empty()) return info.actions;
  for (const auto& a : wanted) {
    if (std::find(info.actions.begin(), info.actions.end(), a) == info.actions.end()) {
      std::string list;
      for (const auto& n : info.actions) list += (list.empty() ? "" : " ") + n;
      fail(info.name + ": unknown action " + core::quote_untrusted(a) + " (expected one of: " + list + ")");
    }
  }
  return wanted;
}

MotionSequence reduce(const DatasetInfo& info, const ExpmapSequence& full, int step) {
  if (step < 1) fail("dataset: downsample step must be >= 1, got " + std::to_string(step));
  const ExpmapSequence seq = step == 1 ? full : downsample(full, step);
  MotionSequence out;
  out.channels = info.channels();
  out.frames = seq.frames;
  out.data.resize(static_cast<size_t>(out.frames * out.channels));
  for (int64_t f = 0; f < seq.frames; ++f) select_used_channels(info, seq.frame(f), out.data.data() + f * out.channels);
  return out;
}

void require_folder(const std::string& dir, const std::string& what) {
  if (!fs::is_directory(dir)) fail(what + ": data folder " + core::quote_untrusted(dir, core::kShownPathBytes) + " does not exist or is not a folder");
}

}  // namespace

const DatasetInfo& dataset_info(DatasetId id) {
  static const DatasetInfo h36m{DatasetId::h36m, "h36m", 99, 32, &h36m_skeleton(), &h36m_used_joints(),
                                h36m_action_list()};
  static const DatasetInfo cmu{DatasetId::cmu, "cmu", 117, 38, &cmu_skeleton(), &cmu_used_joints(), cmu_action_list()};
  return id == DatasetId::h36m ? h36m : cmu;
}

DatasetId parse_dataset(const std::string& name, const std::string& what) {
  if (name == "h36m") return DatasetId::h36m;
  if (name == "cmu") return DatasetId::cmu;
  fail(what + ": unknown dataset " + core::quote_untrusted(name) + " (expected h36m or cmu)");
}

H36mSplit h36m_split_paper() { return H36mSplit{{1, 6, 7, 8, 9}, {11}, {5}}; }
H36mSplit h36m_split_authors() { return H36mSplit{{1, 6, 7, 8, 9, 11}, {5}, {5}}; }

int64_t MotionSet::total_frames() const {
  int64_t n = 0;
  for (const auto& s : sequences) n += s.frames;
  return n;
}

void select_used_channels(const DatasetInfo& info, const double* full_frame, float* out) {
  const auto& used = *info.used_joints;
  for (size_t j = 0; j < used.size(); ++j)
    for (int c = 0; c < 3; ++c) out[3 * j + c] = static_cast<float>(full_frame[3 + 3 * used[j] + c]);
}

void select_used_channels(const DatasetInfo& info, const double* full_frame, double* out) {
  const auto& used = *info.used_joints;
  for (size_t j = 0; j < used.size(); ++j)
    for (int c = 0; c < 3; ++c) out[3 * j + c] = full_frame[3 + 3 * used[j] + c];
}

void scatter_used_channels(const DatasetInfo& info, const float* channels, double* full_frame) {
  const auto& used = *info.used_joints;
  for (size_t j = 0; j < used.size(); ++j)
    for (int c = 0; c < 3; ++c) full_frame[3 + 3 * used[j] + c] = static_cast<double>(channels[3 * j + c]);
}

bool read_if_present(const std::string& dir, const std::string& relative, int64_t values_per_frame,
                     ExpmapSequence* out, std::vector<std::string>* missing) {
  const fs::path path = fs::path(dir) / relative;
  if (!fs::is_regular_file(path)) {
    if (missing) missing->push_back(relative);
    return false;
  }
  *out = read_expmap_text(path.string(), values_per_frame);
  return true;
}

MotionSet load_h36m(const std::string& dir, const std::vector<int>& subjects, const LoadOptions& options) {
  const DatasetInfo& info = dataset_info(DatasetId::h36m);
  require_folder(dir, "load_h36m");
  static const std::vector<int> known = {1, 5, 6, 7, 8, 9, 11};
  for (int s : subjects)
    if (std::find(known.begin(), known.end(), s) == known.end())
      fail("load_h36m: unknown subject " + std::to_string(s) + " (expected one of 1 5 6 7 8 9 11)");
  const std::vector<std::string> actions = resolve_actions(info, options.actions);
  MotionSet set;
  set.dataset = DatasetId::h36m;
  set.fps = 50.0 / options.downsample;
  set.channels = info.channels();
  for (int s : subjects) {
    std::string subject = "S";
    subject += std::to_string(s);  // (not "S" + ...: GCC 12 -Wrestrict false positive)
    for (const auto& action : actions) {
      for (int sub = 1; sub <= 2; ++sub) {
        const std::string stem = subject + "/" + action + "_" + std::to_string(sub);
        ExpmapSequence full;
        if (!read_if_present(dir, stem + ".txt", info.values_per_frame, &full, &set.missing)) continue;
        MotionSequence seq = reduce(info, full, options.downsample);
        seq.name = stem;
        seq.action = action;
        seq.subject = subject;
        seq.subaction = sub;
        set.sequences.push_back(std::move(seq));
      }
    }
  }
  return set;
}

MotionSet load_cmu(const std::string& dir, const std::string& split, const LoadOptions& options) {
  const DatasetInfo& info = dataset_info(DatasetId::cmu);
  require_folder(dir, "load_cmu");
  if (split != "train" && split != "test") fail("load_cmu: split must be 'train' or 'test', got " + core::quote_untrusted(split));
  const int standard_count = split == "train" ? 5 : 1;
  const std::vector<std::string> actions = resolve_actions(info, options.actions);
  MotionSet set;
  set.dataset = DatasetId::cmu;
  set.fps = 50.0 / options.downsample;
  set.channels = info.channels();
  for (const auto& action : actions) {
    // Files present, by number n (the reference loaders assume 1..count, which this layout breaks).
    std::map<int, std::string> present;
    const fs::path folder = fs::path(dir) / split / action;
    if (fs::is_directory(folder)) {
      const std::string prefix = action + "_";
      for (const auto& entry : fs::directory_iterator(folder)) {
        const std::string file = entry.path().filename().string();
        if (!entry.is_regular_file() || file.rfind(prefix, 0) != 0 || entry.path().extension() != ".txt") continue;
        const std::string digits = file.substr(prefix.size(), file.size() - prefix.size() - 4);
        if (digits.empty() || digits.size() > 6 || !std::all_of(digits.begin(), digits.end(), [](char ch) { return ch >= '0' && ch <= '9'; })) continue;
        present[std::stoi(digits)] = file;
      }
    }
    for (int n = 1; n <= standard_count; ++n)
      if (!present.count(n)) set.missing.push_back(split + "/" + action + "/" + action + "_" + std::to_string(n) + ".txt");
    for (const auto& [n, file] : present) {
      const std::string relative = split + "/" + action + "/" + file;
      ExpmapSequence full;
      read_if_present(dir, relative, info.values_per_frame, &full, nullptr);
      MotionSequence seq = reduce(info, full, options.downsample);
      seq.name = relative.substr(0, relative.size() - 4);
      seq.action = action;
      seq.subject = split;
      seq.subaction = n;
      set.sequences.push_back(std::move(seq));
    }
  }
  return set;
}

}  // namespace rc::motion
