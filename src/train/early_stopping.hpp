// Early stopping on the validation prediction loss (docs/training.md "Early stopping").
// After every epoch the caller reports the eval-mode fine-scale loss nll_1 per validation
// sample; training stops once `patience` consecutive epochs have not improved on the best value
// seen (a strict decrease counts as an improvement). The authors' train.py stops on the value its
// eval-mode forward returns, which is the encoder's KL term only (docs/paper_vs_code.md
// #17) and does not measure prediction; we stop on nll_1 instead.
#pragma once

#include <cstdint>
#include <limits>

namespace rc::train {

class EarlyStopping {
 public:
  explicit EarlyStopping(int patience = 5) : patience_(patience) {}

  // Returns true if `value` is a new best (the caller then saves the best checkpoint).
  // A NaN never improves.
  bool update(double value, int64_t epoch) {
    if (value < best_) {
      best_ = value;
      best_epoch_ = epoch;
      bad_epochs_ = 0;
      return true;
    }
    ++bad_epochs_;
    return false;
  }
  bool should_stop() const { return patience_ > 0 && bad_epochs_ >= patience_; }

  int patience() const { return patience_; }
  double best() const { return best_; }
  int64_t best_epoch() const { return best_epoch_; }
  int bad_epochs() const { return bad_epochs_; }
  // For checkpoints.
  void restore(double best, int64_t best_epoch, int bad_epochs) {
    best_ = best;
    best_epoch_ = best_epoch;
    bad_epochs_ = bad_epochs;
  }

 private:
  int patience_;
  double best_ = std::numeric_limits<double>::infinity();
  int64_t best_epoch_ = -1;
  int bad_epochs_ = 0;
};

}  // namespace rc::train
