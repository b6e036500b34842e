// Loading the sets of a training run (see train_data.hpp).
#include "train/train_data.hpp"

#include <filesystem>
#include <map>

#include "core/error.hpp"
#include "core/quote.hpp"
#include "train/synthetic_motion.hpp"

namespace rc::train {

namespace {

std::string dataset_dir(const std::string& dir, const std::string& name) {
  if (dir.empty()) rc::fail("--data: a data folder is needed for dataset " + name);
  const std::filesystem::path sub = std::filesystem::path(dir) / name;
  if (std::filesystem::is_directory(sub)) return sub.string();
  if (!std::filesystem::is_directory(dir)) rc::fail("--data: " + core::quote_untrusted(dir, core::kShownPathBytes) + " is not a folder");
  return dir;
}

std::string subjects_str(const std::vector<int>& s) {
  std::string o;
  for (int x : s) o += (o.empty() ? "S" : " S") + std::to_string(x);
  return o;
}

// Moves the highest-numbered file of every action with >= 2 files to the validation set.
void hold_out_one_per_action(motion::MotionSet& train, motion::MotionSet& val) {
  std::map<std::string, size_t> last;  // action -> index of its highest-numbered sequence
  std::map<std::string, int> count;
  for (size_t i = 0; i < train.sequences.size(); ++i) {
    const auto& s = train.sequences[i];
    ++count[s.action];
    if (!last.count(s.action) || s.subaction > train.sequences[last[s.action]].subaction) last[s.action] = i;
  }
  val.dataset = train.dataset;
  val.fps = train.fps;
  val.channels = train.channels;
  std::vector<motion::MotionSequence> kept;
  for (size_t i = 0; i < train.sequences.size(); ++i) {
    const auto& s = train.sequences[i];
    if (count[s.action] >= 2 && last[s.action] == i) val.sequences.push_back(s);
    else kept.push_back(s);
  }
  train.sequences = std::move(kept);
}

int64_t count_records(const motion::MotionSet& set, const motion::WindowConfig& w) {
  return static_cast<int64_t>(motion::make_window_records(set, w).size());
}

}  // namespace

motion::WindowConfig validation_windows(const motion::WindowConfig& train_windows) {
  motion::WindowConfig v = train_windows;
  v.shuffle = false;
  return v;
}

motion::MotionSet synthetic_test_set(const run::TrainOptions& t) {
  return make_synthetic_motion({t.synthetic_test, t.synthetic_frames, 3003});
}

TrainData load_train_data(const run::RunConfig& cfg, const std::string& data_dir) {
  const run::TrainOptions& t = cfg.train;
  TrainData d;
  const bool authors = t.protocol == "authors";
  if (t.dataset == "synthetic") {
    d.train = make_synthetic_motion({t.synthetic_train, t.synthetic_frames, 1001});
    d.validation = make_synthetic_motion({t.synthetic_val, t.synthetic_frames, 2002});
    d.windows = motion::WindowConfig::paper();
    if (authors) d.windows.stride = 1;
    d.description = "synthetic: " + std::to_string(t.synthetic_train) + " training / " + std::to_string(t.synthetic_val) +
                    " validation sequences of " + std::to_string(t.synthetic_frames) + " frames at 25 Hz";
  } else if (t.dataset == "h36m") {
    const auto split = authors ? motion::h36m_split_authors() : motion::h36m_split_paper();
    motion::LoadOptions lo;
    lo.downsample = authors ? 1 : 2;
    const std::string dir = dataset_dir(data_dir, "h36m");
    d.train = motion::load_h36m(dir, split.train, lo);
    d.validation = motion::load_h36m(dir, split.validation, lo);
    d.windows = authors ? motion::WindowConfig::authors() : motion::WindowConfig::paper();
    d.description = "h36m " + t.protocol + ": train " + subjects_str(split.train) + ", validation " + subjects_str(split.validation);
  } else if (t.dataset == "cmu") {
    motion::LoadOptions lo;
    lo.downsample = authors ? 1 : 2;
    const std::string dir = dataset_dir(data_dir, "cmu");
    d.train = motion::load_cmu(dir, "train", lo);
    if (authors) {
      d.validation = motion::load_cmu(dir, "test", lo);
      d.description = "cmu authors: train split, validation = test split";
    } else {
      hold_out_one_per_action(d.train, d.validation);
      d.description = "cmu paper: train split minus one held-out file per action (validation)";
    }
    d.windows = authors ? motion::WindowConfig::authors() : motion::WindowConfig::paper();
  } else {
    rc::fail("dataset must be h36m, cmu or synthetic, found " + core::quote_untrusted(t.dataset));
  }
  if (cfg.model.t_in != d.windows.t_in || cfg.model.t_out != d.windows.t_out)
    rc::fail("model t_in/t_out (" + std::to_string(cfg.model.t_in) + "/" + std::to_string(cfg.model.t_out) +
             ") must equal the training windows' 25/25 frames");
  if (d.train.channels != cfg.model.nodes())
    rc::fail("the " + t.dataset + " data have " + std::to_string(d.train.channels) + " channels but the model has num_joints = " +
             std::to_string(cfg.model.num_joints) + " (K = " + std::to_string(cfg.model.nodes()) + ")");
  if (d.train.sequences.empty()) rc::fail("no training sequences found for " + t.dataset + " in " + core::quote_untrusted(data_dir, core::kShownPathBytes));
  if (d.validation.sequences.empty()) rc::fail("no validation sequences found for " + t.dataset + " in " + core::quote_untrusted(data_dir, core::kShownPathBytes));
  d.description += " (" + std::to_string(d.train.sequences.size()) + " + " + std::to_string(d.validation.sequences.size()) +
                   " sequences, " + std::to_string(count_records(d.train, d.windows)) + " training / " +
                   std::to_string(count_records(d.validation, validation_windows(d.windows))) + " validation windows)";
  return d;
}

}  // namespace rc::train
