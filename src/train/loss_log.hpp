// The training log RUN_DIR/log.csv: one row per training step (kind "train": the step's loss
// terms as the model computes them, nll summed over the batch) and one per validation pass
// (kind "val": eval-mode means per sample), plus the per-sample fine-scale nll both share so
// they can be plotted together. Columns (docs/training.md):
//   kind,epoch,step,samples,elapsed_s,kl,nll_1,nll_2,loss,nll_1_per_sample
// Rows are appended and flushed as training runs (a live log); on resume the rows after the
// checkpoint's step are dropped first. A truncated last line (killed process) is ignored.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace rc::train {

struct LogRow {
  std::string kind;      // "train" or "val"
  int64_t epoch = 0;
  int64_t step = 0;      // optimiser steps done when the row was written
  int64_t samples = 0;   // batch size (train) or validation samples (val)
  double elapsed_s = 0;  // training wall time so far (excluding validation before this row)
  double kl = 0, nll_1 = 0, nll_2 = 0, loss = 0;
  double nll_1_per_sample = 0;
};

std::string log_header();
std::string format_log_row(const LogRow& r);
// Parses a log file; a malformed line other than a truncated last one is an rc::Error (file:line).
std::vector<LogRow> read_log(const std::string& path);

class LossLog {
 public:
  // Creates path (header only) or, with keep_up_to_step >= 0, keeps the existing rows with
  // step <= keep_up_to_step (rewritten atomically) and appends after them.
  LossLog(const std::string& path, int64_t keep_up_to_step = -1);
  void append(const LogRow& row);
  const std::vector<LogRow>& rows() const { return rows_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ofstream out_;
  std::vector<LogRow> rows_;
};

}  // namespace rc::train
