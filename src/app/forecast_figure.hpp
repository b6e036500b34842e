// The figure of `reschunk predict --figure`: the last observed frames of a clip, then the second
// after it at the paper's horizons (80, 160, 320, 400, 560, 1000 ms), prediction (red) against the
// held-out ground truth (green) when there is one (`--hold-out`), else against the last observed
// pose (zero velocity: there is no ground truth after the end of a clip). Stick figures by FK on
// the clip's skeleton, root translation dropped, root orientation kept (as `reschunk render`).
#pragma once

#include <string>

#include "app/clip_forecast.hpp"
#include "motion/clip.hpp"
#include "viz/skeleton_figure.hpp"

namespace rc::app {

// A figure file's format, from its name: .svg (the still figure) or .html (the animated page,
// viz/skeleton_animation.hpp), any letter case. rc::Error naming `flag` (e.g. "--figure"; the
// program prefixes the command) for any other name; a .png (or other raster) name says how to
// make one from the SVG.
enum class FigureFormat { Svg, Html };
FigureFormat figure_format(const std::string& path, const std::string& flag);
// The document text of a figure: the XML declaration and the SVG, or the HTML page.
std::string svg_document(const std::string& svg);

// truth: 25 Hz frames after the observed second (at least 25), or null. SVG: the last observed
// frames and the paper's horizons; HTML: every observed and predicted frame, played.
std::string forecast_figure(const ClipForecast& fc, const motion::Clip* truth, const std::string& title, FigureFormat format);

// Shared by the figures of `predict` and `render`: the pose of clip frame f (FK on the clip's
// skeleton: root translation dropped, each column is drawn in place; root orientation kept),
// and a column label such as "-40 ms".
viz::Pose clip_pose(const motion::Clip& clip, int64_t f);
std::string ms_label(int ms);

}  // namespace rc::app
