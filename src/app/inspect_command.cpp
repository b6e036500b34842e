// `reschunk inspect FILE`: a summary of a motion file (expmap text .txt, BVH .bvh, CSV .csv):
// joints, frames, frame rate, value ranges per channel group and the count of NaN/Inf values.
// A weights blob (.rcb, docs/blob_format.md, versions 1 and 2) is validated and summarised the
// same way: configuration, how BatchNorm is stored (kept, or folded into scale/shift), sizes,
// checksum, arena bytes and the tensor table; a refused blob names the field that is wrong.
// Non-finite values are read (not refused) here so a damaged file can be diagnosed; any other
// malformation is still an error naming file:line. Checkpoints (.ckpt, or any file with the
// checkpoint magic) and tns bundles (.tns) get a summary of their entries, the model and a line
// `step N`: the optimiser steps done (progress/step; for weights only, the train-mode batches
// counted by start_gcn.bn1d.num_batches_tracked, which a training step increments once).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <new>
#include <iostream>
#include <limits>
#include <sstream>

#include "app/clip_forecast.hpp"
#include "app/commands.hpp"
#include "app/flags.hpp"
#include "core/error.hpp"
#include "core/file_extension.hpp"
#include "core/input_file.hpp"
#include "core/number_text.hpp"
#include "core/quote.hpp"
#include "deploy/blob_writer.hpp"
#include "infer/reschunk_infer.h"
#include "io/tns.hpp"
#include "motion/bvh.hpp"
#include "motion/clip.hpp"
#include "motion/csv_motion.hpp"
#include "motion/expmap_text.hpp"
#include "motion/skeleton.hpp"
#include "motion/text_io.hpp"
#include "run/checkpoint.hpp"
#include "io/checkpoint_file.hpp"
#include "eval/checkpoint_predictor.hpp"

namespace rc::app {

namespace {

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  int64_t nonfinite = 0;
  void add(double v) {
    if (!std::isfinite(v)) {
      ++nonfinite;
      return;
    }
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  std::string str() const {
    if (lo > hi) return "(no finite values)";
    char b[96];
    std::snprintf(b, sizeof b, "[%.6g, %.6g]", lo + 0.0, hi + 0.0);  // + 0.0: -0 prints as 0
    return b;
  }
};

// Rows printed as columns as wide as their widest cell plus two blanks (the last column unpadded).
void print_table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<size_t> width;
  for (const auto& r : rows)
    for (size_t c = 0; c < r.size(); ++c) {
      if (width.size() <= c) width.push_back(0);
      width[c] = std::max(width[c], r[c].size());
    }
  for (const auto& r : rows) {
    std::string line;
    for (size_t c = 0; c < r.size(); ++c) line += c + 1 < r.size() ? r[c] + std::string(width[c] + 2 - r[c].size(), ' ') : r[c];
    std::cout << line << "\n";
  }
}

// "skeleton: ..." for a weights blob describe_blob accepted: the dataset skeleton the model's
// joint count belongs to, and what clip it needs.
std::string blob_skeleton_line(const std::string& bytes, const std::string& path) {
  std::unique_ptr<unsigned char[]> aligned(new (std::align_val_t(RC_BLOB_ALIGN)) unsigned char[bytes.size()]);
  std::memcpy(aligned.get(), bytes.data(), bytes.size());
  rc_info info{};
  const int err = rc_blob_info(aligned.get(), bytes.size(), &info);
  ::operator delete[](aligned.release(), std::align_val_t(RC_BLOB_ALIGN));
  if (err != RC_OK) return "";
  if (info.joints != 21 && info.joints != 24 && info.joints != 11)
    return "skeleton: unknown (" + std::to_string(info.joints) + " joints; the known ones: 21 H3.6M, 24 CMU, 11 synthetic)\n";
  const ModelSkeleton m = model_skeleton(info.joints, core::shown_path(path));
  const int all = m.skeleton->num_joints();
  std::string line = "skeleton: " + m.name + " (" + std::to_string(info.joints) + " of its " + std::to_string(all) + " joints modelled";
  if (m.skeleton == &motion::h36m_skeleton() || m.skeleton == &motion::cmu_skeleton())
    line += "; input: " + std::to_string(3 + 3 * all) + "-value expmap text, or a BVH / CSV with its joint names";
  return line + ")\n";
}

// "frame rate: ..., duration ..." of a text file that may state its rate (fps > 0) or not (50 Hz, the datasets' rate).
std::string frame_rate_text(double fps, int64_t frames) {
  std::ostringstream o;
  o << "frame rate: " << (fps > 0.0 ? core::shortest_text(fps) + " Hz (stated in the file)" : std::string("50 Hz assumed (the file does not say)"))
    << ", duration " << static_cast<double>(frames) / (fps > 0.0 ? fps : 50.0) << " s";
  return o.str();
}

int inspect_bvh(const std::string& path) {
  const motion::BvhFile b = motion::parse_bvh(motion::read_text_file(path), core::shown_path(path), true);
  int64_t nonfinite = 0;
  for (double v : b.motion) nonfinite += std::isfinite(v) ? 0 : 1;
  std::cout << "file: " << core::shown_path(path) << "\nformat: BVH\njoints: " << b.joints.size() << " (+" << b.end_sites.size()
            << " End Sites)\nchannels per frame: " << b.channels_per_frame << "\nframes: " << b.frames
            << "\nframe time: " << b.frame_time << " s (" << 1.0 / b.frame_time << " Hz), duration "
            << static_cast<double>(b.frames) * b.frame_time << " s\nnon-finite values: " << nonfinite << "\n\n";
  std::vector<std::vector<std::string>> table = {{"joint", "parent", "channels", "position range", "rotation range (deg)"}};
  std::string moving;  // joints whose position channels vary (beyond float32 noise)
  const double scale = motion::largest_position_channel(b);
  for (const motion::BvhJoint& j : b.joints) {
    Range pos, rot;
    std::string order;
    for (size_t k = 0; k < j.channels.size(); ++k) {
      const int c = static_cast<int>(j.channels[k]);
      order += motion::channel_name(j.channels[k])[0];
      order += c < 3 ? "p" : "r";
      for (int64_t f = 0; f < b.frames; ++f) (c < 3 ? pos : rot).add(b.frame(f)[j.first_channel + static_cast<int>(k)]);
    }
    const bool has_pos = pos.lo <= pos.hi || pos.nonfinite, has_rot = rot.lo <= rot.hi || rot.nonfinite;
    bool varies = false;  // a position channel that changes beyond float32 noise (clip_from_bvh's rule)
    for (size_t k = 0; k < j.channels.size(); ++k)
      if (static_cast<int>(j.channels[k]) <= 2 && motion::first_varying_frame(b, j.first_channel + static_cast<int>(k), scale) >= 0)
        varies = true;
    if (varies) {
      if (!moving.empty()) moving += ", ";
      moving += j.name;
    }
    table.push_back({j.name, j.parent < 0 ? "-" : b.joints[static_cast<size_t>(j.parent)].name, order.empty() ? "-" : order,
                     has_pos ? pos.str() : "-", has_rot ? rot.str() : "-"});
  }
  print_table(table);
  std::cout << "\nposition channels replace the OFFSET (the rest pose; an axis without one is 0, as Blender reads it); joints whose "
               "position channels vary: "
            << (moving.empty() ? "none" : moving) << "\n";
  return 0;
}

int inspect_expmap(const std::string& path) {
  const motion::ExpmapSequence s = motion::read_expmap_text(path, 0, true);
  const int64_t v = s.values_per_frame;
  const motion::Skeleton* sk = v == 99 ? &motion::h36m_skeleton() : v == 117 ? &motion::cmu_skeleton() : nullptr;
  int64_t nonfinite = 0;
  for (double x : s.data) nonfinite += std::isfinite(x) ? 0 : 1;
  std::cout << "file: " << core::shown_path(path) << "\nformat: expmap text (" << (v == 99 ? "H3.6M, 32 joints" : v == 117 ? "CMU, 38 joints" : "unknown skeleton")
            << ")\nvalues per frame: " << v << "\nframes: " << s.frames << "\n" << frame_rate_text(s.fps, s.frames)
            << "\nnon-finite values: " << nonfinite << "\n\n";
  std::vector<std::vector<std::string>> table = {{"group", "columns", "component range", "max |r| (rad)"}};
  int64_t constant = 0;
  for (int64_t g = 0; 3 * g + 2 < v; ++g) {
    Range comp, norm;
    for (int64_t f = 0; f < s.frames; ++f) {
      const double* p = s.frame(f) + 3 * g;
      for (int k = 0; k < 3; ++k) comp.add(p[k]);
      norm.add(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]));
    }
    if (comp.lo <= comp.hi && comp.hi - comp.lo < 1e-4) ++constant;
    std::string name = g == 0 ? "root position" : (sk ? sk->names[static_cast<size_t>(g - 1)] : "triplet " + std::to_string(g));
    const std::string cols = std::to_string(3 * g) + "-" + std::to_string(3 * g + 2);
    char nb[32] = "-";
    if (g > 0 && norm.lo <= norm.hi) std::snprintf(nb, sizeof nb, "%.6g", norm.hi);
    table.push_back({name, cols, comp.str(), nb});
  }
  print_table(table);
  if (v % 3 != 0) std::cout << "(" << v % 3 << " trailing values do not form a triplet)\n";
  std::cout << "\ntriplets with range < 1e-4 in every component: " << constant << "\n";
  return 0;
}

int inspect_csv(const std::string& path) {
  const motion::CsvTable t = motion::parse_csv_motion(motion::read_text_file(path), core::shown_path(path), true);
  int64_t nonfinite = 0;
  for (double x : t.data) nonfinite += std::isfinite(x) ? 0 : 1;
  std::cout << "file: " << core::shown_path(path) << "\nformat: CSV motion table\ncolumns: " << t.columns.size() << "\nrows (frames): " << t.rows
            << "\n" << frame_rate_text(t.fps, t.rows) << "\nnon-finite values: " << nonfinite << "\n\n";
  std::vector<std::vector<std::string>> table = {{"column", "range"}};
  for (size_t c = 0; c < t.columns.size(); ++c) {
    Range r;
    for (int64_t i = 0; i < t.rows; ++i) r.add(t.data[static_cast<size_t>(i) * t.columns.size() + c]);
    table.push_back({t.columns[c], r.str() + (r.nonfinite ? " (" + std::to_string(r.nonfinite) + " non-finite)" : "")});
  }
  print_table(table);
  return 0;
}

constexpr const char* kStepCounter = "start_gcn.bn1d.num_batches_tracked";

int inspect_checkpoint(const std::string& path) {
  const core::Bundle f = io::read_checkpoint_file(path);
  std::cout << "file: " << core::shown_path(path) << "\nformat: reschunk checkpoint, version " << io::kCheckpointVersion << ", " << f.names().size()
            << " entries\n";
  const run::RunConfig cfg = run::checkpoint_config(f);
  int64_t params = 0, floats = 0;
  for (const auto& n : f.names())
    if (f.type(n) == core::EntryType::F32) {
      floats += f.f32(n).numel();
      if (n.rfind("model/", 0) == 0) params += f.f32(n).numel();
    }
  std::cout << "kind: " << f.text("kind") << "\nmodel: " << cfg.model.summary() << "\ndataset: " << cfg.train.dataset
            << ", batch " << cfg.train.batch << ", seed " << cfg.train.seed << "\nmodel floats: " << params << " (all f32 entries: "
            << floats << ")\n";
  if (f.has("progress/step")) {
    const int64_t step = f.i64_scalar("progress/step");
    std::cout << "step " << step << "\n";
    if (f.has("progress/steps_per_epoch")) {
      const int64_t spe = f.i64_scalar("progress/steps_per_epoch");
      if (spe > 0) std::cout << "epochs done: " << step / spe << " (" << spe << " steps per epoch)\n";
    }
    if (f.has("sampler/samples_drawn")) std::cout << "samples drawn: " << f.i64_scalar("sampler/samples_drawn") << "\n";
  } else if (f.has(std::string("model/") + kStepCounter)) {
    std::cout << "step " << f.i64_scalar(std::string("model/") + kStepCounter) << " (weights only: from " << kStepCounter << ")\n";
  } else {
    std::cout << "step 0 (no step counter in this checkpoint)\n";
  }
  return 0;
}

int inspect_tns(const std::string& path) {
  const core::Bundle b = io::read_tns(path);
  int64_t values = 0;
  for (const auto& n : b.names()) {
    const core::Bundle::Entry& e = b.entry(n);
    values += std::holds_alternative<core::Tensor>(e) ? std::get<core::Tensor>(e).numel() : std::get<core::IntTensor>(e).numel();
  }
  std::cout << "file: " << core::shown_path(path) << "\nformat: tns 1, " << b.names().size() << " tensors, " << values << " values, "
            << b.comments.size() << " comment lines\n";
  for (size_t i = 0; i < b.comments.size() && i < 4; ++i) std::cout << "# " << core::quote_untrusted(b.comments[i], 120) << "\n";
  if (b.has_i64("progress/step") && b.i64("progress/step").numel() == 1) {
    std::cout << "step " << b.i64_scalar("progress/step") << "\n";
  } else if (b.has_i64(kStepCounter) && b.i64(kStepCounter).numel() == 1) {
    std::cout << "step " << b.i64_scalar(kStepCounter) << " (from " << kStepCounter << ")\n";
  } else {
    std::cout << "step 0 (no step counter in this bundle)\n";
  }
  return 0;
}

}  // namespace

int cmd_inspect(const Args& args) {
  Flags flags("reschunk inspect", Flags::Model::none);
  flags.add_positional("FILE", "motion file: .txt (expmap text), .bvh or .csv; checkpoint (.ckpt), tns bundle (.tns) "
                               "or weights blob (.rcb, version 1 or 2: config, BatchNorm kept or folded, sizes, checksum, arena, tensors)");
  if (!flags.parse(args)) return 0;
  const std::string path = flags.str("FILE");
  core::check_input_file(path, "a file to inspect");
  if (core::has_extension(path, ".rcb")) {
    const std::string bytes = motion::read_text_file(path);
    std::string d = deploy::describe_blob(std::vector<unsigned char>(bytes.begin(), bytes.end()), core::shown_path(path));
    const size_t config = d.find("\nconfig:");  // the skeleton line follows the configuration
    const size_t at = config == std::string::npos ? d.size() : d.find('\n', config + 1) + 1;
    d.insert(std::min(at, d.size()), blob_skeleton_line(bytes, path));
    std::cout << d;
    return 0;
  }
  if (core::has_extension(path, ".ckpt") || eval::looks_like_checkpoint(path)) return inspect_checkpoint(path);
  if (core::has_extension(path, ".tns")) return inspect_tns(path);
  if (core::has_extension(path, ".bvh")) return inspect_bvh(path);
  if (core::has_extension(path, ".csv")) return inspect_csv(path);
  if (core::has_extension(path, ".txt")) return inspect_expmap(path);
  fail("" + core::shown_path(path) + ": cannot tell the format from the extension, expected .txt, .bvh, .csv, .ckpt, .tns or .rcb");
}

}  // namespace rc::app
