// `reschunk eval`: scores a predictor on a test protocol (docs/evaluation.md, docs/protocols.md) and
// prints the Markdown table (actions x horizons, average row, skipped actions with the reason)
// and the wall time; --json writes the section-7 object (a list when several metrics are given).
//   reschunk eval --dataset h36m --data DIR --protocol srnn8 --metric euler --model zero-velocity
// --metric takes a comma list (e.g. euler,mpjpe_mm); the files are then read once.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "app/commands.hpp"
#include "app/flags.hpp"
#include "core/error.hpp"
#include "core/quote.hpp"
#include "eval/evaluator.hpp"
#include "eval/predictor_factory.hpp"
#include "eval/report.hpp"

namespace rc::app {

namespace {

// The items of a comma list; one named twice is refused (an action would be averaged twice).
std::vector<std::string> split_commas(const Flags& flags, const std::string& flag) {
  std::vector<std::string> out;
  std::stringstream in(flags.str(flag));
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) continue;
    if (std::find(out.begin(), out.end(), item) != out.end())
      fail("--" + flag + " names " + core::quote_untrusted(item) + " twice");
    out.push_back(item);
  }
  return out;
}

}  // namespace

int cmd_eval(const Args& args) {
  Flags flags("reschunk eval");
  flags.add("dataset", "h36m or cmu", "h36m");
  flags.add("data", "data folder: the unpacked root (holding h36m/ and cmu/) or the dataset folder itself");
  flags.add("protocol", "srnn8 or all-windows", "srnn8");
  flags.add("metric", "euler, mpjpe_mm or ref_aa (comma list allowed)", "euler");
  flags.add("model", "zero-velocity, a checkpoint FILE[:deterministic|:seed=N], or a weights blob M.rcb run by the inference core (docs/training.md)", "zero-velocity");
  flags.add("actions", "comma list of actions (default: all of the dataset)", "");
  flags.add("batch", "windows per predictor call (0 = the model's preference)", "0");
  flags.add_output("json", "write the results as JSON to this file", "");
  add_thread_flag(flags);
  if (!flags.parse(args)) return 0;

  const auto t0 = std::chrono::steady_clock::now();
  const motion::DatasetId dataset = motion::parse_dataset(flags.str("dataset"), "--dataset");
  const eval::Protocol protocol = eval::parse_protocol(flags.str("protocol"));
  std::vector<eval::Metric> metrics;
  for (const auto& m : split_commas(flags, "metric")) {
    metrics.push_back(eval::parse_metric(m));
    eval::check_protocol_metric(protocol, metrics.back());
  }
  if (metrics.empty()) fail("--metric is empty");
  const std::vector<std::string> actions = split_commas(flags, "actions");
  const int64_t batch = flags.integer("batch");
  if (batch < 0 || batch > 4096) fail("--batch must be in [0, 4096], got " + std::to_string(batch));
  auto predictor = eval::make_predictor(flags.str("model"), dataset);

  const std::string dir = eval::resolve_data_dir(flags.str("data"), dataset);
  const eval::ProtocolWindows windows = eval::build_protocol(dataset, protocol, dir, actions);
  const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::vector<eval::EvalResult> results;
  for (eval::Metric m : metrics) {
    results.push_back(eval::evaluate_windows(windows, m, *predictor, batch));
    const eval::EvalResult& r = results.back();
    int64_t n = 0;
    for (int64_t w : r.windows) n += w;
    std::cout << eval::markdown_table(r) << "\n";
    std::printf("model %s, %lld windows, metric %s in %.2f s\n\n", r.model.c_str(), static_cast<long long>(n),
                r.metric.c_str(), r.seconds);
  }
  if (!flags.str("json").empty()) {
    eval::write_results_json(flags.str("json"), results);
    std::cout << "wrote " << flags.str("json") << "\n";
  }
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("evaluation took %.2f s (reading files %.2f s)\n", total_s, load_s);
  return 0;
}

}  // namespace rc::app
