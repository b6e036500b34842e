// `reschunk convert --in FILE --out FILE [--to bvh|expmap|csv] [--fps HZ]`: reads a clip (expmap
// text .txt, BVH .bvh or CSV .csv; see docs/motion_formats.md) and writes it in the format the
// output's extension names (.bvh, .txt = expmap text, .csv), or --to's; an --out extension that
// names another format than --to, or no known extension and no --to, is an error.
// BVH -> BVH writes the file's own hierarchy and channels back (same numbers); every other input
// goes through a Clip (BVH Euler channels become row-vector expmaps, exp(r) = R_local^T) and a
// Clip becomes BVH in the writer's fixed layout (bvh_writer.hpp). Expmap text and CSV hold no
// offsets and no frame rate; a BVH written from them takes the H3.6M / CMU offsets and --fps.
#include <cctype>
#include <filesystem>
#include <iostream>

#include "app/commands.hpp"
#include "app/flags.hpp"
#include "core/error.hpp"
#include "core/quote.hpp"
#include "motion/bvh_writer.hpp"
#include "motion/clip.hpp"
#include "motion/skeleton.hpp"

namespace rc::app {

namespace {

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// The format an extension names, or "" for none.
std::string format_of_extension(const std::string& ext) {
  if (ext == ".bvh") return "bvh";
  if (ext == ".txt") return "expmap";
  if (ext == ".csv") return "csv";
  return "";
}

}  // namespace

int cmd_convert(const Args& args) {
  Flags flags("reschunk convert", Flags::Model::none);
  flags.add("in", "input clip: .txt (expmap text, 99 or 117 values), .bvh or .csv");
  flags.add("out", "output file: .bvh, .txt (expmap text) or .csv; the extension picks the format");
  flags.add("to", "output format bvh, expmap or csv, for an --out name without one of those extensions", std::string());
  flags.add("fps", "frame rate of a .txt / .csv input (BVH files carry their own; default: the rate a .txt states in its "
                   "'# frame rate' line, else 50); BVH and expmap text outputs store it", "");
  if (!flags.parse(args)) return 0;
  const std::string in = flags.str("in"), out = flags.str("out");
  std::string to = flags.str("to");
  if (!to.empty() && to != "bvh" && to != "expmap" && to != "csv")
    fail("--to expects bvh, expmap or csv, got " + core::quote_untrusted(to));
  const std::string ext = lower_extension(out), by_ext = format_of_extension(ext);
  if (to.empty()) {
    if (by_ext.empty())
      fail("--out " + core::quote_untrusted(out) +
           ": cannot tell the output format from the extension, expected .bvh, .txt (expmap text) or .csv, or --to");
    to = by_ext;
  } else if (!by_ext.empty() && by_ext != to) {
    fail("--to " + to + " but --out " + core::quote_untrusted(out) + " ends in " + ext + ", which means " + by_ext +
         "; name the output ." + (to == "expmap" ? std::string("txt") : to) + " or drop --to");
  }
  const bool in_bvh = lower_extension(in) == ".bvh";

  if (in_bvh && to == "bvh") {  // the file's own hierarchy, channels and numbers
    const motion::BvhFile b = motion::read_bvh(in);
    motion::write_bvh(out, b);
    std::cout << "wrote " << out << " (bvh): " << b.frames << " frames x " << b.joints.size() << " joints, " << b.channels_per_frame
              << " channels per frame, as in " << in << "\n";
    return 0;
  }
  std::string note;
  motion::Clip clip = motion::load_clip(in, motion::ClipFormat::Auto, &note);
  if (!note.empty()) std::cerr << "convert: " << note << "\n";
  if (!in_bvh && !flags.str("fps").empty()) motion::override_frame_rate(clip, flags.number("fps"), core::shown_path(in));
  if (to == "bvh") {
    const motion::BvhFile b = motion::bvh_from_clip(clip, out);
    motion::write_bvh(out, b);
    std::cout << "wrote " << out << " (bvh): " << b.frames << " frames x " << b.joints.size() << " joints at " << clip.fps
              << " Hz, " << b.channels_per_frame << " channels per frame\n";
    return 0;
  }
  if (to == "csv") {
    motion::write_csv_motion(out, motion::clip_to_csv(clip));
  } else {
    // Expmap text stores no skeleton: only the H3.6M and CMU layouts read back.
    if (motion::dataset_skeleton(clip.skeleton.names) == nullptr)
      fail(core::shown_path(in) + ": the clip's skeleton (" + std::to_string(clip.num_joints()) + " joints, first " +
           core::quote_untrusted(clip.skeleton.names.empty() ? std::string() : clip.skeleton.names[0]) +
           ") is neither H3.6M's (32 joints) nor CMU's (38, same names in order); expmap text holds only those two skeletons "
           "(99 or 117 values), so --out " + core::quote_untrusted(out) + " could not be read back; write .bvh or .csv instead");
    motion::write_expmap_text(out, motion::clip_to_expmap(clip));
  }
  std::cout << "wrote " << out << " (" << to << "): " << clip.frames << " frames x " << clip.num_joints()
            << " joints, " << 3 + 3 * clip.num_joints() << " values per frame\n";
  return 0;
}

}  // namespace rc::app
