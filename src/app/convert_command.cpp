// `reschunk convert --in FILE --out FILE [--to expmap|csv]`: reads a clip (expmap text .txt,
// BVH .bvh or CSV .csv; see docs/motion_formats.md) and writes it as expmap text or CSV.
// BVH Euler channels become row-vector expmaps (exp(r) = R_local^T). Skeleton offsets and the
// frame rate are not stored in either output format.
#include <iostream>

#include "app/commands.hpp"
#include "app/flags.hpp"
#include "core/error.hpp"
#include "motion/clip.hpp"

namespace rc::app {

namespace {

bool has_suffix(const std::string& s, const std::string& suf) {
  return s.size() >= suf.size() && s.compare(s.size() - suf.size(), suf.size(), suf) == 0;
}

}  // namespace

int cmd_convert(const Args& args) {
  Flags flags("reschunk convert");
  flags.add("in", "input clip: .txt (expmap text, 99 or 117 values), .bvh or .csv");
  flags.add("out", "output file");
  flags.add("to", "output format: expmap or csv (default: csv if --out ends in .csv, else expmap)", std::string());
  if (!flags.parse(args)) return 0;
  const std::string in = flags.str("in"), out = flags.str("out");
  std::string to = flags.str("to");
  if (to.empty()) to = has_suffix(out, ".csv") ? "csv" : "expmap";
  if (to != "expmap" && to != "csv") fail("reschunk convert: --to expects expmap or csv, got '" + to + "'");
  const motion::Clip clip = motion::load_clip(in);
  if (to == "csv") {
    motion::write_csv_motion(out, motion::clip_to_csv(clip));
  } else {
    motion::write_expmap_text(out, motion::clip_to_expmap(clip));
  }
  std::cout << "wrote " << out << " (" << to << "): " << clip.frames << " frames x " << clip.num_joints()
            << " joints, " << 3 + 3 * clip.num_joints() << " values per frame\n";
  return 0;
}

}  // namespace rc::app
