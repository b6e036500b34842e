// Skeleton figures like the paper's Figures 3 and 4: one column per shown frame (observed frames,
// then predicted frames every N ms), two rows side by side, ground truth on top and prediction
// below, bones drawn as lines after a fixed orthographic camera. Output is one self-contained SVG
// document (or an HTML page with the SVG inline); no raster output, no animation, no fonts embedded.
// Poses are joint positions (e.g. from fk_expmap); the same projection and scale serve every
// column, so sizes and motion are comparable across the figure.
#pragma once

#include <string>
#include <vector>

#include "motion/rotation.hpp"
#include "motion/skeleton.hpp"

namespace rc::viz {

using Pose = std::vector<motion::Vec3>;  // one position per skeleton joint

struct FigureColumn {
  Pose ground_truth;
  Pose prediction;     // empty for observed columns (the ground truth is drawn in both rows)
  std::string label;   // e.g. "-160 ms", "80 ms"
  bool observed = false;
};

struct FigureOptions {
  std::string title;             // e.g. "h36m walking, srnn8 sequence 0"
  std::string truth_label = "ground truth";
  std::string prediction_label = "prediction";
  double cell_width = 110.0;     // pixels per column
  double cell_height = 190.0;    // pixels per row
  double azimuth_deg = 35.0;     // camera turn about the vertical (y) axis
  double elevation_deg = 10.0;   // camera tilt about the horizontal axis
  std::string observed_color = "#5a5a5a";
  std::string truth_color = "#1a9641";       // green, as in the paper
  std::string prediction_color = "#d7191c";  // red
  double stroke_width = 2.2;
};

// rc::Error if a pose has a joint count other than the skeleton's, a prediction is missing in a
// future column, or a coordinate is not finite.
std::string render_sequences(const motion::Skeleton& skeleton, const std::vector<FigureColumn>& columns,
                             const FigureOptions& options);
// The same SVG inside a minimal HTML page (title, inline SVG).
std::string render_sequences_html(const motion::Skeleton& skeleton, const std::vector<FigureColumn>& columns,
                                  const FigureOptions& options);

}  // namespace rc::viz
