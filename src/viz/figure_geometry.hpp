// What the still figure (skeleton_figure.hpp) and the animated page (skeleton_animation.hpp) share:
// the fixed orthographic camera, one scale for every pose of a figure, which bones are drawn and
// which are on the left side (drawn lighter), text escaping, and an estimate of a text's width
// (the layout keeps labels off the drawings with it; no font is embedded, so the viewer's
// sans-serif decides the exact width).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "motion/rotation.hpp"
#include "motion/skeleton.hpp"

namespace rc::viz {

using Pose = std::vector<motion::Vec3>;  // one position per skeleton joint

// Camera: turn by the azimuth about y (the skeletons' up axis), tilt by the elevation about x,
// drop depth. Poses are fitted into a cell by one scale for the whole figure, so sizes and motion
// compare across cells and frames.
class PoseProjection {
 public:
  PoseProjection(double azimuth_deg, double elevation_deg);
  void include(const Pose& pose);  // grows the bounding box the scale is fitted to
  // Fixes the scale: the box of every included pose fills `fill` of a cell_w x cell_h cell.
  void fit(double cell_w, double cell_h, double fill = 0.85);
  // Pixel position of p in a cell centred at (cx, cy) (SVG y points down).
  std::pair<double, double> to_cell(const motion::Vec3& p, double cx, double cy) const;

 private:
  std::pair<double, double> project(const motion::Vec3& p) const;
  double ca_, sa_, ce_, se_;
  double umin_, umax_, vmin_, vmax_, scale_ = 1, uc_ = 0, vc_ = 0;
};

struct Bone {
  int parent = 0, child = 0;
  bool left = false;  // a left-side joint (name "Left..." or "L" + capital, e.g. LHipJoint): drawn lighter
};
// The bones drawn: every parent -> child link whose offset is not zero (twin joints sit on their
// parent in every pose).
std::vector<Bone> drawn_bones(const motion::Skeleton& skeleton);
inline constexpr char kLeftOpacity[] = "0.55";  // stroke-opacity of the left side

// rc::Error naming the column / frame (`where`) if the pose has another joint count than the
// skeleton or a non-finite coordinate.
void check_pose(const motion::Skeleton& skeleton, const Pose& pose, const std::string& where);

std::string xml_escape(const std::string& s);
std::string px(double v);  // "%.1f"
std::string rate_text(double fps);  // a frame rate for people: 4 significant digits, "30" for 30.00003

// Estimated width in pixels of `text` at `font_size` in a sans-serif font: per-character widths
// close to DejaVu Sans and Liberation Sans (narrow i l . , wide m W, digits 0.64 em), rounded up.
double text_width(const std::string& text, double font_size, bool bold = false);

}  // namespace rc::viz
