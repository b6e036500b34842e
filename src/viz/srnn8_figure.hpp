// A paper-style figure of one srnn8 test window (docs/protocols.md §3, 4): the last observed frames and
// the future frames every N ms up to 1000 ms, ground truth and a predictor's output, as joint
// positions from the field's FK with the root zeroed (the view the mpjpe_mm metric scores).
// Glue between eval (windows, predictor) and viz (drawing); it does not score anything.
#pragma once

#include <string>
#include <vector>

#include "eval/predictor.hpp"
#include "motion/dataset.hpp"
#include "viz/skeleton_figure.hpp"

namespace rc::viz {

struct Srnn8FigureSpec {
  motion::DatasetId dataset = motion::DatasetId::h36m;
  std::string data_dir;     // the dataset folder (S5/ or test/ inside)
  std::string action = "walking";
  int sequence = 0;         // 0..7, in draw order
  int every_ms = 160;       // column spacing, a multiple of 40 ms in [40, 1000]
  int observed_columns = 3; // observed frames shown: 0, -every, -2 every, ... ms
};

// The columns of the figure (observed first, oldest to newest, then the future ones) and a title.
// rc::Error for an action that is skipped (reason given), a sequence outside 0..7, or bad spacing.
std::vector<FigureColumn> srnn8_figure_columns(const Srnn8FigureSpec& spec, eval::Predictor& predictor,
                                               std::string* title = nullptr);
// render_sequences() of those columns with the title and the dataset's skeleton; with `html` the
// animated page (skeleton_animation.hpp) of every observed and future frame of the window.
std::string render_srnn8_figure(const Srnn8FigureSpec& spec, eval::Predictor& predictor, bool html = false);

}  // namespace rc::viz
