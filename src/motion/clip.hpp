// A motion clip: frames x joints local rotations (exponential maps, radians) plus a root
// translation per frame, a frame rate and the skeleton. Built from the expmap text files
// (H3.6M 99 / CMU 117 values, 50 Hz), BVH (Euler channels converted to expmap) or CSV, and
// written back as expmap text or CSV. For H3.6M the stored root channels are per-frame deltas
// (docs/protocols.md §1.7); a Clip keeps them as stored and does not integrate them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "motion/bvh.hpp"
#include "motion/csv_motion.hpp"
#include "motion/expmap_text.hpp"
#include "motion/rotation.hpp"
#include "motion/skeleton.hpp"

namespace rc::motion {

struct Clip {
  Skeleton skeleton;
  double fps = 50.0;
  int64_t frames = 0;
  std::vector<Vec3> root_position;  // frames
  std::vector<Vec3> rotations;      // frames x num_joints, expmap of joint j at [f*J + j]
  bool fps_stated = false;          // the file gave fps (BVH Frame Time, expmap text's or CSV's "# frame rate")

  int num_joints() const { return skeleton.num_joints(); }
  const Vec3& rotation(int64_t frame, int joint) const;
  // One frame as 3*num_joints doubles (joint j at 3j), the layout fk_expmap() takes.
  std::vector<double> frame_rotations(int64_t frame) const;
};

enum class ClipFormat { Auto, ExpmapText, Bvh, Csv };

// Expmap text: 99 values -> H3.6M skeleton, 117 -> CMU skeleton, anything else is an rc::Error.
Clip clip_from_expmap(const ExpmapSequence& seq, double fps = 50.0);
// BVH: skeleton = the BVH joints (End Sites dropped), fps = 1 / Frame Time, rotations in the
// field's row-vector convention: exp(r_j) = R_local^T, R_local = Euler channels composed in listed
// order. Translations follow docs/skeletons.md (a position channel replaces that axis of the OFFSET).
// One joint carries the clip's root translation: the ROOT if one of its position channels varies,
// else the first joint (file order) with a varying one ("the mover"; *note then says so, for
// stderr). The mover keeps its OFFSET (rest pose) as offset and root_position[f] is its
// displacement from it, in world axes; every other joint's translation must be constant (up to
// float32 noise: 1e-4 + 1e-5 x the file's largest |position channel|, file units) and becomes its offset. A varying one elsewhere is refused naming
// joint, channel and frame, as is a second ROOT. fk_expmap(clip) then gives bvh_fk's positions
// for the mover and its descendants (all joints when the mover is the ROOT); joints above a
// non-root mover move with it.
Clip clip_from_bvh(const BvhFile& bvh, std::string* note);
// The constant-channel rule above: the first frame (> 0) where motion column `col` differs from
// frame 0 by more than 1e-4 + 1e-5 * scale, or -1; scale = largest_position_channel(bvh), the
// largest |value| of any position channel in any frame (0 without any).
int64_t first_varying_frame(const BvhFile& bvh, int col, double scale);
double largest_position_channel(const BvhFile& bvh);
Clip clip_from_bvh(const BvhFile& bvh);
// CSV columns: root_x,root_y,root_z, then <joint>_rx,<joint>_ry,<joint>_rz per joint, in order.
// Joint names equal to the H3.6M or CMU skeleton's select that skeleton; other names give a
// names-only skeleton (every parent -1, zero offsets), which FK cannot use.
Clip clip_from_csv(const CsvTable& table, double fps = 50.0);
// Format by extension (.txt expmap, .bvh, .csv) unless given.
// `note` (optional) receives clip_from_bvh's note, empty if none.
Clip load_clip(const std::string& path, ClipFormat format = ClipFormat::Auto, std::string* note = nullptr);

// A --fps given for a clip: sets clip.fps; rc::Error naming `what` if the file stated another rate.
void override_frame_rate(Clip& clip, double fps, const std::string& what);

ExpmapSequence clip_to_expmap(const Clip& clip);  // root_position then rotations per frame
CsvTable clip_to_csv(const Clip& clip);
std::vector<std::string> clip_csv_columns(const Skeleton& s);

}  // namespace rc::motion
