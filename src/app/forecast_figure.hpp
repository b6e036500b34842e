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

// truth: 25 Hz frames after the observed second (at least 25), or null. SVG document text, or an
// HTML page with the SVG inline when `html`.
std::string forecast_figure(const ClipForecast& fc, const motion::Clip* truth, const std::string& title, bool html);

// Shared by the figures of `predict` and `render`: the pose of clip frame f (FK on the clip's
// skeleton: root translation dropped, each column is drawn in place; root orientation kept),
// and a column label such as "-40 ms".
viz::Pose clip_pose(const motion::Clip& clip, int64_t f);
std::string ms_label(int ms);

}  // namespace rc::app
