// The test windows of the evaluation protocols (spec: docs/protocols.md):
//   srnn8        H3.6M: 8 windows per action from S5 subactions 1 and 2 at 25 Hz, starts drawn with
//                numpy's RandomState(1234567890) (section 3); CMU: 8 windows from test/{a}/{a}_1.txt
//                (section 4).
//   all-windows  the ResChunk code's test set (section 6): every 150-frame window of S5 (CMU: the test
//                file) at 50 Hz, stride 1, plus the whole sequence (a duplicate of window 0), each read
//                at every second frame: 25 observed + 25 target frames at 25 Hz.
// A window names frames of a loaded sequence by first index and step; metrics are in metrics.hpp.
// Actions whose files are missing or too short are returned as skipped, with the reason.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "motion/dataset.hpp"
#include "motion/expmap_text.hpp"

namespace rc::eval {

enum class Protocol { srnn8, all_windows };
enum class Metric { euler, mpjpe_mm, ref_aa };

Protocol parse_protocol(const std::string& name);  // "srnn8" | "all-windows"; rc::Error otherwise
Metric parse_metric(const std::string& name);      // "euler" | "mpjpe_mm" | "ref_aa"
std::string protocol_name(Protocol p);
std::string metric_name(Metric m);
// rc::Error unless the pair is defined by the spec: srnn8 x {euler, mpjpe_mm}, all-windows x ref_aa.
void check_protocol_metric(Protocol p, Metric m);

// Future-frame indices k reported (frame k lies (k + 1) * 40 ms after the last observed frame):
// euler / mpjpe_mm 1 3 7 9 13 24 (80 ... 1000 ms); ref_aa adds k = 0 (40 ms).
std::vector<int> horizon_frames(Metric m);
std::vector<int> horizon_ms(Metric m);
constexpr int kFramePeriodMs = 40;   // 25 Hz
constexpr int64_t kFutureFrames = 25;  // every protocol scores future frames k = 0 .. 24

// Start frames (25 Hz indices), in draw order (docs/protocols.md §2-4).
std::vector<int64_t> srnn8_starts_h36m(int64_t frames_sub1, int64_t frames_sub2);  // s0 (sub 1), s1 (sub 2), ...
std::vector<int64_t> srnn8_starts_cmu(int64_t frames);

// Frames first, first + step, ..., first + (count - 1) step of sequence `sequence`.
struct FrameRange {
  int64_t first = 0;
  int64_t step = 1;
  int64_t count = 0;
  int64_t at(int64_t i) const { return first + i * step; }
};

struct EvalWindow {
  int sequence = 0;       // index into ActionWindows::sequences
  int64_t start = 0;      // the protocol's start index s (or w), for labels
  FrameRange observed;    // observed frames, the last one is the "last observed frame"
  FrameRange future;      // ground-truth future frames k = 0 .. 24
  FrameRange euler_mask;  // frames whose Euler-channel std selects the scored dims (metric euler)
};

struct ActionWindows {
  std::string action;
  std::vector<motion::ExpmapSequence> sequences;  // full frames (99 / 117 values) at the protocol's rate
  std::vector<EvalWindow> windows;
};

struct SkippedAction {
  std::string action;
  std::string reason;  // e.g. "missing S5/waiting_1.txt"
};

struct ProtocolWindows {
  motion::DatasetId dataset = motion::DatasetId::h36m;
  Protocol protocol = Protocol::srnn8;
  std::vector<ActionWindows> actions;  // in the dataset's action order
  std::vector<SkippedAction> skipped;
};

// data_dir holds S5/ (H3.6M) or test/ (CMU). actions: empty = all of the dataset's actions.
// rc::Error if data_dir is not a folder or an action name is unknown; missing files -> skipped.
ProtocolWindows build_protocol(motion::DatasetId dataset, Protocol protocol, const std::string& data_dir,
                               const std::vector<std::string>& actions = {});

}  // namespace rc::eval
