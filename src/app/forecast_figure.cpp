// forecast_figure (see forecast_figure.hpp).
#include "app/forecast_figure.hpp"

#include <vector>

#include "motion/fk.hpp"
#include "viz/skeleton_figure.hpp"

namespace rc::app {

viz::Pose clip_pose(const motion::Clip& clip, int64_t f) {
  const std::vector<double> r = clip.frame_rotations(f);
  return motion::fk_expmap(clip.skeleton, r.data());
}

std::string ms_label(int ms) {
  std::string s = std::to_string(ms);  // appended: GCC 12 warns falsely on "literal" + std::string
  s += " ms";
  return s;
}

std::string forecast_figure(const ClipForecast& fc, const motion::Clip* truth, const std::string& title, bool html) {
  std::vector<viz::FigureColumn> columns;
  for (int back : {8, 4, 0}) {  // -320, -160, 0 ms: the observed frames
    const int64_t f = fc.observed.frames - 1 - back;
    if (f < 0) continue;
    viz::FigureColumn c;
    c.observed = true;
    c.ground_truth = clip_pose(fc.observed, f);
    c.label = ms_label(-back * 40);
    columns.push_back(std::move(c));
  }
  const viz::Pose held = clip_pose(fc.observed, fc.observed.frames - 1);
  for (int k : {1, 3, 7, 9, 13, 24}) {  // the paper's horizons, frame k lying (k + 1) 40 ms ahead
    if (k >= fc.predicted.frames) continue;
    viz::FigureColumn c;
    c.ground_truth = truth ? clip_pose(*truth, k) : held;
    c.prediction = clip_pose(fc.predicted, k);
    c.label = ms_label((k + 1) * 40);
    columns.push_back(std::move(c));
  }
  viz::FigureOptions options;
  options.title = title;
  if (!truth) options.truth_label = "last observed frame (no ground truth after the clip)";
  else options.truth_label = "ground truth (held out)";
  return html ? viz::render_sequences_html(fc.observed.skeleton, columns, options)
              : "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + viz::render_sequences(fc.observed.skeleton, columns, options);
}

}  // namespace rc::app
