// BVH writer: a BvhFile back to text that bvh.hpp (and Blender's importer) read as the same
// figure, and the conversion of a Clip (expmap rotations, one root translation) into a BvhFile
// in one fixed layout (docs/motion_formats.md "BVH writer").
//
// format_bvh writes every joint with its own OFFSET, channel list and End Sites, in file
// (depth-first) order, numbers as the shortest text that reads back to the same double: a read
// file written back reads as the same BvhFile. bvh_from_clip uses the layout of the CMU/cgspeed
// files: ROOT `Xposition Yposition Zposition Zrotation Yrotation Xrotation`, every other joint
// `Zrotation Yrotation Xrotation` (R = Rz Ry Rx, degrees), so no joint's OFFSET is replaced by a
// position channel except the root's. It does not retarget, resample or integrate H3.6M's
// per-frame root deltas (they are written as stored).
#pragma once

#include <string>

#include "motion/bvh.hpp"
#include "motion/clip.hpp"

namespace rc::motion {

// rc::Error (naming `what`) for what BVH cannot hold: a joint name that is empty, has control
// bytes or leading/trailing blanks, or ends in '{'; joints not in depth-first order; non-finite
// values; a frame time that is not finite and > 0.
std::string format_bvh(const BvhFile& bvh, const std::string& what);
// format_bvh written atomically (temporary file renamed into place; nothing left on failure).
void write_bvh(const std::string& path, const BvhFile& bvh);

// The clip as a BvhFile in the fixed layout above: OFFSET_j = skeleton offset j; root position
// channels = offset 0 + root_position[f] (so reading it back gives the same clip); joint
// rotation channels = the ZYX Euler angles of R_local = exp(r_j)^T (exact Rodrigues); leaf joints
// get an End Site a quarter of their own bone long (importers draw the last bone with a length).
// Joints are written depth-first (children in index order). rc::Error if the skeleton has no
// hierarchy (a CSV of unknown joint names: more than one root) or the clip's fps is not > 0.
BvhFile bvh_from_clip(const Clip& clip, const std::string& what);

// (z, y, x) in degrees with R = Rz(z) Ry(y) Rx(x); y in [-90, 90]. At y = +-90 (gimbal lock)
// x = 0 and z carries the remaining turn.
Vec3 rotmat_to_euler_zyx_degrees(const Mat3& r);

}  // namespace rc::motion
