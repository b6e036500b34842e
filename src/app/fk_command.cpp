// `reschunk fk --bvh FILE [--out positions.csv]` (stdout without --out): world joint positions of every frame of a BVH
// file (docs/skeletons.md "BVH skeletons" FK: position channels replace the OFFSET axis, every joint's
// translation used, root translation included, BVH length units), one CSV
// row per frame and joint (End Sites excluded). The work is rc::motion::write_bvh_positions_csv.
#include <iostream>

#include "app/commands.hpp"
#include "app/flags.hpp"
#include "core/error.hpp"
#include "motion/bvh.hpp"

namespace rc::app {

int cmd_fk(const Args& args) {
  Flags flags("reschunk fk", Flags::Model::none);
  flags.add("bvh", "BVH file to read");
  flags.add_output("out", "CSV file to write: header frame,joint,x,y,z; one row per frame and joint (default: the CSV on stdout)", "");
  if (!flags.parse(args)) return 0;
  const std::string in = flags.str("bvh"), out = flags.str("out");
  const motion::BvhFile bvh = motion::read_bvh(in);
  if (out.empty()) {  // stdout holds the CSV alone
    std::cout << motion::format_bvh_positions_csv(bvh, "stdout");
    return 0;
  }
  motion::write_bvh_positions_csv(bvh, out);
  std::cout << "wrote " << out << ": " << bvh.frames << " frames x " << bvh.joints.size() << " joints\n";
  return 0;
}

}  // namespace rc::app
