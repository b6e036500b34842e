// Test windows of the srnn8 and all-windows protocols (see protocol.hpp; docs/protocols.md §2-4, 6).
#include "eval/protocol.hpp"

#include <filesystem>

#include "core/error.hpp"
#include "core/quote.hpp"
#include "core/rng.hpp"

namespace rc::eval {

namespace {

constexpr uint32_t kSrnnSeed = 1234567890u;  // docs/protocols.md §2

std::vector<std::string> choose_actions(const motion::DatasetInfo& info, const std::vector<std::string>& wanted) {
  if (wanted.empty()) return info.actions;
  std::vector<std::string> out;
  for (const auto& action : info.actions)  // dataset order, whatever order was asked for
    for (const auto& w : wanted)
      if (w == action) out.push_back(action);
  for (const auto& w : wanted) {
    bool known = false;
    for (const auto& a : info.actions) known = known || a == w;
    if (!known) {
      std::string list;
      for (const auto& a : info.actions) list += (list.empty() ? "" : " ") + a;
      fail("eval: unknown " + info.name + " action " + core::quote_untrusted(w) + " (expected one of: " + list + ")");
    }
  }
  return out;
}

// Reads the files of one action; returns false with `reason` set if one is missing or too short.
bool read_files(const motion::DatasetInfo& info, const std::string& dir, const std::vector<std::string>& files,
                int step, int64_t min_frames, std::vector<motion::ExpmapSequence>* out, std::string* reason) {
  std::vector<std::string> missing;
  for (const auto& f : files) {
    motion::ExpmapSequence seq;
    if (!motion::read_if_present(dir, f, info.values_per_frame, &seq, &missing)) continue;
    if (step > 1) seq = motion::downsample(seq, step);
    if (seq.frames < min_frames && reason->empty())
      *reason = f + " has " + std::to_string(seq.frames) + " frames at the protocol's rate, needs at least " +
                std::to_string(min_frames);
    out->push_back(std::move(seq));
  }
  if (!missing.empty()) {
    *reason = "missing";
    for (const auto& m : missing) *reason += " " + m;
  }
  return reason->empty();
}

void add_all_windows(int sequence, int64_t frames, std::vector<EvalWindow>* windows) {
  // docs/protocols.md §6: the whole-sequence record reads like window 0 (counted twice, as in the code).
  auto window_at = [&](int64_t w) {
    EvalWindow win;
    win.sequence = sequence;
    win.start = w;
    win.observed = FrameRange{w, 2, 25};        // record frames 0, 2, ..., 48
    win.future = FrameRange{w + 50, 2, 25};     // record frames 50, 52, ..., 98
    win.euler_mask = win.future;                // (no Euler metric on this protocol)
    return win;
  };
  windows->push_back(window_at(0));
  for (int64_t w = 0; w + 150 <= frames; ++w) windows->push_back(window_at(w));
}

}  // namespace

Protocol parse_protocol(const std::string& name) {
  if (name == "srnn8") return Protocol::srnn8;
  if (name == "all-windows") return Protocol::all_windows;
  fail("unknown protocol " + core::quote_untrusted(name) + " (expected srnn8 or all-windows)");
}

Metric parse_metric(const std::string& name) {
  if (name == "euler") return Metric::euler;
  if (name == "mpjpe_mm") return Metric::mpjpe_mm;
  if (name == "ref_aa") return Metric::ref_aa;
  fail("unknown metric " + core::quote_untrusted(name) + " (expected euler, mpjpe_mm or ref_aa)");
}

std::string protocol_name(Protocol p) { return p == Protocol::srnn8 ? "srnn8" : "all-windows"; }

std::string metric_name(Metric m) {
  switch (m) {
    case Metric::euler: return "euler";
    case Metric::mpjpe_mm: return "mpjpe_mm";
    case Metric::ref_aa: return "ref_aa";
  }
  return "?";
}

void check_protocol_metric(Protocol p, Metric m) {
  const bool ok = (p == Protocol::srnn8 && (m == Metric::euler || m == Metric::mpjpe_mm)) ||
                  (p == Protocol::all_windows && m == Metric::ref_aa);
  if (!ok)
    fail("metric " + metric_name(m) + " is not defined for protocol " + protocol_name(p) +
         " (srnn8: euler or mpjpe_mm; all-windows: ref_aa)");
}

std::vector<int> horizon_frames(Metric m) {
  if (m == Metric::ref_aa) return {0, 1, 3, 7, 9, 13, 24};
  return {1, 3, 7, 9, 13, 24};
}

std::vector<int> horizon_ms(Metric m) {
  std::vector<int> ms;
  for (int k : horizon_frames(m)) ms.push_back((k + 1) * kFramePeriodMs);
  return ms;
}

std::vector<int64_t> srnn8_starts_h36m(int64_t frames_sub1, int64_t frames_sub2) {
  core::NumpyRandomState rng(kSrnnSeed);  // a fresh generator per action (docs/protocols.md §3.2)
  std::vector<int64_t> s;
  for (int i = 0; i < 8; ++i) s.push_back(rng.randint(16, (i % 2 == 0 ? frames_sub1 : frames_sub2) - 150));
  return s;
}

std::vector<int64_t> srnn8_starts_cmu(int64_t frames) {
  core::NumpyRandomState rng(kSrnnSeed);  // a fresh generator per file (docs/protocols.md §4.1)
  std::vector<int64_t> s;
  for (int i = 0; i < 8; ++i) s.push_back(rng.randint(0, frames - 75));
  return s;
}

ProtocolWindows build_protocol(motion::DatasetId dataset, Protocol protocol, const std::string& data_dir,
                               const std::vector<std::string>& actions) {
  const motion::DatasetInfo& info = motion::dataset_info(dataset);
  if (!std::filesystem::is_directory(data_dir))
    fail("eval: data folder " + core::quote_untrusted(data_dir, core::kShownPathBytes) + " does not exist or is not a folder");
  ProtocolWindows out;
  out.dataset = dataset;
  out.protocol = protocol;
  const bool h36m = dataset == motion::DatasetId::h36m;
  for (const auto& action : choose_actions(info, actions)) {
    std::vector<std::string> files;
    if (h36m) {
      files = {"S5/" + action + "_1.txt", "S5/" + action + "_2.txt"};
    } else {
      files = {"test/" + action + "/" + action + "_1.txt"};
    }
    ActionWindows aw;
    aw.action = action;
    std::string reason;
    // srnn8 reads 25 Hz frames; all-windows reads the 50 Hz file and steps by 2 itself.
    const int step = protocol == Protocol::srnn8 ? 2 : 1;
    const int64_t min_frames = protocol == Protocol::all_windows ? 150 : (h36m ? 167 : 76);
    if (!read_files(info, data_dir, files, step, min_frames, &aw.sequences, &reason)) {
      out.skipped.push_back(SkippedAction{action, reason});
      continue;
    }
    if (protocol == Protocol::all_windows) {
      for (size_t i = 0; i < aw.sequences.size(); ++i) add_all_windows(static_cast<int>(i), aw.sequences[i].frames, &aw.windows);
    } else if (h36m) {
      const auto starts = srnn8_starts_h36m(aw.sequences[0].frames, aw.sequences[1].frames);
      for (int i = 0; i < 8; ++i) {
        const int64_t s = starts[static_cast<size_t>(i)];
        EvalWindow w;
        w.sequence = i % 2;  // sequence i uses subaction (i mod 2) + 1
        w.start = s;
        w.observed = FrameRange{s, 1, 50};     // last observed frame s + 49
        w.future = FrameRange{s + 50, 1, kFutureFrames};
        w.euler_mask = FrameRange{s + 50, 1, 100};  // the 100 ground-truth future frames (3a.3)
        aw.windows.push_back(w);
      }
    } else {
      const auto starts = srnn8_starts_cmu(aw.sequences[0].frames);
      for (int64_t s : starts) {
        EvalWindow w;
        w.sequence = 0;
        w.start = s;
        w.observed = FrameRange{s, 1, 50};
        w.future = FrameRange{s + 50, 1, kFutureFrames};
        w.euler_mask = FrameRange{s, 1, 75};  // the whole 75-frame window (section 4)
        aw.windows.push_back(w);
      }
    }
    out.actions.push_back(std::move(aw));
  }
  // Nothing to evaluate is an error, not a table of zeros.
  if (out.actions.empty()) {
    const std::string expected = h36m ? "S5/ACTION_1.txt and S5/ACTION_2.txt" : "test/ACTION/ACTION_1.txt";
    std::string first;
    if (!out.skipped.empty()) first = " (" + out.skipped[0].action + ": " + out.skipped[0].reason + ")";
    fail("eval: no evaluable action in data folder " + core::quote_untrusted(data_dir, core::kShownPathBytes) + ": expected " + info.name + " files " + expected +
         " long enough for the protocol, found none" + first);
  }
  return out;
}

}  // namespace rc::eval
