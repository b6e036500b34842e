// `reschunk render`: a paper-style skeleton figure (Figures 3/4) of one srnn8 test window:
// observed frames, then ground truth (green) and prediction (red) every N ms up to 1000 ms.
//   reschunk render --dataset h36m --data DIR --action walking --sequence 0 --model zero-velocity
//                   --out fig.svg [--every-ms 160] [--observed 3]
// A .html output name gives an HTML page with the SVG inline. Written atomically.
#include <iostream>

#include "app/commands.hpp"
#include "app/flags.hpp"
#include "core/error.hpp"
#include "eval/evaluator.hpp"
#include "eval/predictor_factory.hpp"
#include "io/atomic_file.hpp"
#include "viz/srnn8_figure.hpp"

namespace rc::app {

int cmd_render(const Args& args) {
  Flags flags("reschunk render");
  flags.add("dataset", "h36m or cmu", "h36m");
  flags.add("data", "data folder: the unpacked root (holding h36m/ and cmu/) or the dataset folder itself");
  flags.add("action", "action name", "walking");
  flags.add("sequence", "srnn8 test sequence 0..7 (draw order)", "0");
  flags.add("model", "zero-velocity, or a checkpoint FILE[:deterministic|:seed=N] (docs/training.md)", "zero-velocity");
  flags.add("every-ms", "spacing of the shown frames (multiple of 40)", "160");
  flags.add("observed", "observed frames shown before the prediction", "3");
  flags.add("out", "output file (.svg, or .html for a page with the SVG inline)");
  flags.add("threads", "worker threads (default RESCHUNK_THREADS or all cores); results do not depend on it");
  if (!flags.parse(args)) return 0;
  apply_thread_flag(flags);

  viz::Srnn8FigureSpec spec;
  spec.dataset = motion::parse_dataset(flags.str("dataset"), "--dataset");
  spec.data_dir = eval::resolve_data_dir(flags.str("data"), spec.dataset);
  spec.action = flags.str("action");
  spec.sequence = static_cast<int>(flags.integer("sequence", 0, 1 << 20));
  spec.every_ms = static_cast<int>(flags.integer("every-ms", 1, 1 << 20));
  spec.observed_columns = static_cast<int>(flags.integer("observed", 0, 1 << 20));
  const std::string out = flags.str("out");
  const bool html = out.size() >= 5 && out.substr(out.size() - 5) == ".html";
  auto predictor = eval::make_predictor(flags.str("model"), spec.dataset);
  const std::string doc = viz::render_srnn8_figure(spec, *predictor, html);
  io::write_file_atomic(out, html ? doc : "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + doc);
  std::cout << "wrote " << out << "\n";
  return 0;
}

}  // namespace rc::app
