// The subcommand table.
#include "app/commands.hpp"

namespace rc::app {

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"bench", "measure GEMM, training-step and inference speed", cmd_bench},
      {"convert", "convert a motion clip (expmap text, BVH, CSV) to BVH, expmap text or CSV", cmd_convert},
      {"fk", "joint positions of every BVH frame as CSV", cmd_fk},
      {"inspect", "summarise a motion file: joints, frames, rates, value ranges, NaNs", cmd_inspect},
      {"eval", "score a model on a test protocol (tables + JSON)", cmd_eval},
      {"render", "draw ground-truth and predicted skeletons as SVG", cmd_render},
      {"crosscheck", "recompute an oracle crosscheck bundle and compare (one line per quantity)", cmd_crosscheck},
      {"demo", "built-in demo: train on synthetic motion for a minute, evaluate against zero velocity", cmd_demo},
      {"predict", "predict the second after a clip (expmap text, BVH, CSV) with a checkpoint", cmd_predict},
      {"export", "write a checkpoint's weights as a tns or npz state dict (reference names)", cmd_export},
      {"import", "make a checkpoint from a tns or npz state dict (e.g. written from PyTorch)", cmd_import},
      {"train", "train ResChunk (H3.6M, CMU or built-in synthetic motion); resumable", cmd_train},
  };
  return table;
}

}  // namespace rc::app
