// Skeleton figures like the paper's Figures 3 and 4: one column per shown frame (observed frames,
// then predicted frames every N ms), ground truth on top and prediction below (one row when every
// column is observed), bones drawn as lines after a fixed orthographic camera
// (figure_geometry.hpp). Output is one self-contained SVG document; no raster output, no fonts
// embedded. Poses are joint positions (e.g. from fk_expmap); the same projection and scale serve
// every column, so sizes and motion are comparable across the figure. Each row's label sits on
// its own line above the row and the legend below the drawings, wrapped to the figure's width:
// layout_figure() places every text and cell, and no two of its boxes overlap.
#pragma once

#include <string>
#include <vector>

#include "viz/figure_geometry.hpp"

namespace rc::viz {

struct FigureColumn {
  Pose ground_truth;
  Pose prediction;     // empty for observed columns (the ground truth is drawn in both rows)
  std::string label;   // e.g. "-160 ms", "80 ms"
  bool observed = false;
};

struct FigureOptions {
  std::string title;             // e.g. "h36m walking, srnn8 sequence 0"
  std::string observed_label = "observed";     // legend entry of the grey skeletons
  std::string truth_label = "ground truth";    // label of the top row (the only row when all columns are observed)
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

// An axis-aligned box in SVG pixels (y down) and what it holds.
struct Box {
  double x = 0, y = 0, w = 0, h = 0;
  std::string what;  // "title", "column label 2", "row label 0", "cell 1 3", "legend 0"
};
bool overlap(const Box& a, const Box& b);  // interiors intersect (touching edges do not)

struct LegendEntry {
  std::string color, text;
  bool shading = false;  // the left/right entry: a dark and a light segment of `color`
};

struct FigureLayout {
  double width = 0, height = 0;
  Box title;
  std::vector<Box> column_labels;      // one per column, above the first row
  std::vector<Box> row_labels;         // one per row, on its own line above the row
  std::vector<std::vector<Box>> cells; // [row][column]: the square a skeleton is drawn in
  std::vector<Box> legend;             // one per entry: swatch and text, wrapped to the width
  std::vector<LegendEntry> legend_entries;  // what legend[i] shows (figure_legend)
  double text_baseline(const Box& b) const;  // where a text box's baseline lies
};

// The legend of these columns: observed (if any), ground truth and prediction (if any future
// column), and the left / right shading.
std::vector<LegendEntry> figure_legend(const std::vector<FigureColumn>& columns, const FigureOptions& options);
size_t figure_rows(const std::vector<FigureColumn>& columns);  // 2, or 1 when every column is observed
FigureLayout layout_figure(const std::vector<FigureColumn>& columns, const FigureOptions& options);

// rc::Error if a pose has a joint count other than the skeleton's, a prediction is missing in a
// future column, or a coordinate is not finite.
std::string render_sequences(const motion::Skeleton& skeleton, const std::vector<FigureColumn>& columns,
                             const FigureOptions& options);

}  // namespace rc::viz
