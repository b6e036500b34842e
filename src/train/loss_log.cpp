// log.csv writer / reader (see loss_log.hpp).
#include "train/loss_log.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "core/error.hpp"
#include "core/quote.hpp"
#include "core/input_file.hpp"
#include "core/number_text.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint_file.hpp"

namespace rc::train {

namespace {

bool parse_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return errno == 0 && end == s.c_str() + s.size();
}

}  // namespace

std::string log_header() { return "kind,epoch,step,samples,elapsed_s,kl,nll_1,nll_2,loss,nll_1_per_sample"; }

std::string format_log_row(const LogRow& r) {
  return r.kind + "," + std::to_string(r.epoch) + "," + std::to_string(r.step) + "," + std::to_string(r.samples) + "," +
         core::shortest_text(r.elapsed_s) + "," + core::shortest_text(r.kl) + "," + core::shortest_text(r.nll_1) + "," + core::shortest_text(r.nll_2) + "," + core::shortest_text(r.loss) + "," +
         core::shortest_text(r.nll_1_per_sample);
}

std::vector<LogRow> read_log(const std::string& path) {
  std::vector<std::string> lines;
  std::string line;
  bool last_complete = true;
  {
    const std::string text = core::read_input_file(path, "a training log (log.csv)");
    last_complete = text.empty() || text.back() == '\n';
    std::istringstream is(text);
    while (std::getline(is, line)) lines.push_back(line);
  }
  if (lines.empty() || lines[0] != log_header()) rc::fail(core::shown_path(path) + ":1: not a training log (expected header '" + log_header() + "')");
  std::vector<LogRow> rows;
  for (size_t i = 1; i < lines.size(); ++i) {
    std::vector<std::string> f;
    std::string item;
    std::istringstream ls(lines[i]);
    while (std::getline(ls, item, ',')) f.push_back(item);
    LogRow r;
    double v[9];
    bool ok = f.size() == 10 && (f[0] == "train" || f[0] == "val");
    for (int k = 0; ok && k < 9; ++k) ok = parse_double(f[static_cast<size_t>(k + 1)], v[k]);
    if (!ok) {
      if (i + 1 == lines.size() && !last_complete) break;  // killed mid-line
      rc::fail(core::shown_path(path) + ":" + std::to_string(i + 1) + ": malformed log row " + core::quote_untrusted(lines[i], 80));
    }
    r.kind = f[0];
    r.epoch = static_cast<int64_t>(v[0]);
    r.step = static_cast<int64_t>(v[1]);
    r.samples = static_cast<int64_t>(v[2]);
    r.elapsed_s = v[3];
    r.kl = v[4];
    r.nll_1 = v[5];
    r.nll_2 = v[6];
    r.loss = v[7];
    r.nll_1_per_sample = v[8];
    rows.push_back(r);
  }
  return rows;
}

LossLog::LossLog(const std::string& path, int64_t keep_up_to_step) : path_(path) {
  std::string text = log_header() + "\n";
  if (keep_up_to_step >= 0 && std::filesystem::exists(path)) {
    for (const auto& r : read_log(path))
      if (r.step <= keep_up_to_step) {
        rows_.push_back(r);
        text += format_log_row(r) + "\n";
      }
  }
  io::write_file_atomic(path, text);
  out_.open(path, std::ios::binary | std::ios::app);
  if (!out_) rc::fail(core::shown_path(path) + ": cannot open training log for appending");
}

void LossLog::append(const LogRow& row) {
  rows_.push_back(row);
  out_ << format_log_row(row) << "\n";
  out_.flush();
  if (!out_) rc::fail(path_ + ": write to training log failed");
}

}  // namespace rc::train
