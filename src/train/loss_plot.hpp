// The loss-curve figure RUN_DIR/loss.svg, drawn from the log.csv rows: the fine-scale loss nll_1
// per sample (Eq. 8's first likelihood term, the prediction loss) against the optimiser step, on
// a log axis, for training (each step, plus a moving average) and validation (each epoch, eval
// mode). A plain SVG 1.1 file with axes, ticks and a legend; no scripting, no external fonts.
#pragma once

#include <string>
#include <vector>

#include "train/loss_log.hpp"

namespace rc::train {

std::string loss_curve_svg(const std::vector<LogRow>& rows, const std::string& title);
void write_loss_curve_svg(const std::string& path, const std::vector<LogRow>& rows, const std::string& title);  // temp + rename

}  // namespace rc::train
