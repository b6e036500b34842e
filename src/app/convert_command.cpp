// `reschunk convert --in FILE --out FILE [--to bvh|expmap|csv] [--fps HZ]`: reads a clip (expmap
// text .txt, BVH .bvh or CSV .csv; see docs/motion_formats.md) and writes it in the format the
// output's extension names (.bvh, .txt = expmap text, .csv), or --to's; an --out extension that
// names another format than --to, or no known extension and no --to, is an error (the rule of
// app/motion_output.hpp); a clip of 0 frames is refused.
// BVH -> BVH writes the file's own hierarchy and channels back (same numbers); every other input
// goes through a Clip (BVH Euler channels become row-vector expmaps, exp(r) = R_local^T) and a
// Clip becomes BVH in the writer's fixed layout (bvh_writer.hpp). Expmap text and CSV hold no
// offsets, and a frame rate only in a '# frame rate' line (the datasets' files have none): a BVH
// written from them takes the H3.6M / CMU offsets and the stated rate, else --fps (default 50).
#include <iostream>

#include "app/commands.hpp"
#include "app/flags.hpp"
#include "app/motion_output.hpp"
#include "core/error.hpp"
#include "core/file_extension.hpp"
#include "core/quote.hpp"
#include "io/atomic_file.hpp"
#include "motion/bvh_writer.hpp"
#include "motion/clip.hpp"
#include "motion/skeleton.hpp"

namespace rc::app {

int cmd_convert(const Args& args) {
  Flags flags("reschunk convert", Flags::Model::none);
  flags.add("in", "input clip: .txt (expmap text, 99 or 117 values), .bvh or .csv");
  flags.add_output("out", "output file: .bvh, .txt (expmap text) or .csv; the extension picks the format");
  flags.add("to", "output format bvh, expmap or csv, for an --out name without one of those extensions", std::string());
  flags.add("fps", "frame rate of a .txt / .csv input (BVH files carry their own; default: the rate a .txt or .csv states "
                   "in its '# frame rate' line, else 50); every output states it", "");
  if (!flags.parse(args)) return 0;
  const std::string in = flags.str("in"), out = flags.str("out");
  const std::string to = motion_format_name(motion_output_format(out, flags.str("to"), true));
  const bool in_bvh = core::has_extension(in, ".bvh");

  std::ostream& report = io::is_standard_output(out) ? std::cerr : std::cout;  // never into the output
  auto refuse_empty = [&](int64_t frames) {
    if (frames == 0) fail(core::shown_path(in) + ": 0 frames; nothing to convert (the readers refuse a motion file without frames)");
  };
  if (in_bvh && to == "bvh") {  // the file's own hierarchy, channels and numbers
    const motion::BvhFile b = motion::read_bvh(in);
    refuse_empty(b.frames);
    motion::write_bvh(out, b);
    report << "wrote " << out << " (bvh): " << b.frames << " frames x " << b.joints.size() << " joints, " << b.channels_per_frame
              << " channels per frame, as in " << in << "\n";
    return 0;
  }
  std::string note;
  motion::Clip clip = motion::load_clip(in, motion::ClipFormat::Auto, &note);
  if (!note.empty()) std::cerr << "convert: " << note << "\n";
  if (!in_bvh && !flags.str("fps").empty()) motion::override_frame_rate(clip, flags.number("fps"), core::shown_path(in));
  refuse_empty(clip.frames);
  if (to == "bvh") {
    const motion::BvhFile b = motion::bvh_from_clip(clip, out);
    motion::write_bvh(out, b);
    report << "wrote " << out << " (bvh): " << b.frames << " frames x " << b.joints.size() << " joints at " << clip.fps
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
  report << "wrote " << out << " (" << to << "): " << clip.frames << " frames x " << clip.num_joints()
            << " joints, " << 3 + 3 * clip.num_joints() << " values per frame\n";
  return 0;
}

}  // namespace rc::app
