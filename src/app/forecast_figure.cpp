// forecast_figure (see forecast_figure.hpp).
#include "app/forecast_figure.hpp"

#include <filesystem>
#include <vector>

#include "core/error.hpp"
#include "core/file_extension.hpp"
#include "core/quote.hpp"
#include "motion/fk.hpp"
#include "viz/skeleton_animation.hpp"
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

FigureFormat figure_format(const std::string& path, const std::string& flag) {
  const std::string ext = core::lower_extension(path);
  if (ext == ".svg") return FigureFormat::Svg;
  if (ext == ".html") return FigureFormat::Html;
  std::string msg = flag + " " + core::shown_path(path) + ": a figure is written as .svg (still) or .html (animated page)";
  if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".pdf") {  // rsvg-convert writes PNG and PDF, not JPEG
    std::filesystem::path target(path), svg(path);
    svg.replace_extension(".svg");
    if (ext != ".pdf") target.replace_extension(".png");
    msg += "; for " + std::string(ext == ".pdf" ? "a PDF" : "a raster image") + " write the SVG and convert it, e.g. rsvg-convert -f " +
           (ext == ".pdf" ? "pdf" : "png") + " -o " + core::shown_path(target.string()) + " " + core::shown_path(svg.string()) +
           " (Debian package librsvg2-bin)";
  }
  fail(msg);
}

std::string svg_document(const std::string& svg) { return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + svg; }

namespace {

// The page: the observed second, then truth (if any) and prediction, every frame at 25 Hz.
std::string forecast_animation(const ClipForecast& fc, const motion::Clip* truth, const std::string& title) {
  viz::Animation a;
  a.title = title;
  a.fps = fc.observed.fps;
  for (int64_t f = 0; f < fc.observed.frames; ++f) a.observed.push_back(clip_pose(fc.observed, f));
  if (truth) {
    a.observed_label = "observed (its last frame held after 0 ms)";
    viz::AnimationTrack t{"ground truth (held out)", a.style.truth_color, {}};
    for (int64_t f = 0; f < fc.predicted.frames && f < truth->frames; ++f) t.frames.push_back(clip_pose(*truth, f));
    a.tracks.push_back(std::move(t));
  } else {
    a.observed_label = "observed, then its last frame (no ground truth after the clip)";
  }
  viz::AnimationTrack p{a.style.prediction_label, a.style.prediction_color, {}};
  for (int64_t f = 0; f < fc.predicted.frames; ++f) p.frames.push_back(clip_pose(fc.predicted, f));
  a.tracks.push_back(std::move(p));
  return viz::render_animation_html(fc.observed.skeleton, a);
}

}  // namespace

std::string forecast_figure(const ClipForecast& fc, const motion::Clip* truth, const std::string& title, FigureFormat format) {
  if (format == FigureFormat::Html) return forecast_animation(fc, truth, title);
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
  return svg_document(viz::render_sequences(fc.observed.skeleton, columns, options));
}

}  // namespace rc::app
