// The animated figure: one self-contained HTML page (inline SVG, script and style; no network, no
// external script or font) that plays skeletons side by side at the clip's frame rate. The first
// panel plays the observed frames (and then holds the last one); each further panel plays the
// observed frames in grey, then its own frames (ground truth, prediction) in its colour. Controls:
// play/pause, a frame slider, the time in ms (0 ms = the last observed frame) and the frame
// number; the labels and legend are the still figure's (skeleton_figure.hpp). PAGE#frame=N opens
// paused at frame N (0-based), otherwise the page plays in a loop.
//
// For tests, the page reports its state in the DOM: <body data-frame="N" data-panels="x,y,w,h;...">
// (the panels' pixel boxes) and data-error="..." if a script error happened; it logs one line
// "reschunk viewer: frame N of M" to the console when it has drawn its first frame.
#pragma once

#include <string>
#include <vector>

#include "viz/skeleton_figure.hpp"

namespace rc::viz {

struct AnimationTrack {
  std::string label;         // panel label, e.g. "ground truth (held out)", "prediction"
  std::string color;         // colour of its own frames
  std::vector<Pose> frames;  // the frames after the observed ones (held at the last if shorter)
};

struct Animation {
  std::string title;
  double fps = 25;                     // frames per second of the observed frames and every track
  std::vector<Pose> observed;          // at least one frame
  std::string observed_label = "observed";
  std::vector<AnimationTrack> tracks;  // may be empty: the observed frames alone (a clip)
  // The frame shown as 0 ms: by default the last observed one (forecasts); 0 for a clip alone.
  int64_t zero_frame = -1;
  FigureOptions style;                 // camera, colours, stroke (its labels are not used)
};

// rc::Error for an empty observed sequence, a track without frames, a bad frame rate or a pose
// that does not fit the skeleton (naming the panel and the frame).
std::string render_animation_html(const motion::Skeleton& skeleton, const Animation& animation);

}  // namespace rc::viz
