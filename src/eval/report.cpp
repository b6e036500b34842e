// Markdown and JSON output of evaluation results (see report.hpp).
#include "eval/report.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/number_text.hpp"
#include "io/atomic_file.hpp"

namespace rc::eval {

namespace {

// " text |" (built by appending: GCC 12 warns falsely on "literal" + std::string temporaries).
std::string cell(const std::string& text) {
  std::string out = " ";
  out += text;
  out += " |";
  return out;
}

int decimals_for(const std::string& metric) {
  if (metric == "mpjpe_mm") return 1;
  if (metric == "ref_aa") return 4;
  return 3;
}

std::string json_number(double v) {
  if (!std::isfinite(v)) fail("json: non-finite value in an evaluation result");
  return core::shortest_text(v);
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

template <typename T, typename F>
std::string json_list(const std::vector<T>& v, F item) {
  std::string out = "[";
  for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + item(v[i]);
  return out + "]";
}

}  // namespace

std::string markdown_table(const EvalResult& r) {
  const int dec = decimals_for(r.metric);
  std::string out = "| ";
  out += r.dataset + " " + r.protocol + " " + r.metric + " |";
  for (int ms : r.horizons_ms) {
    out += ' ';
    out += std::to_string(ms) + " ms |";
  }
  out += "\n|---|";
  for (size_t h = 0; h < r.horizons_ms.size(); ++h) out += "---:|";
  out += "\n";
  for (size_t a = 0; a < r.actions.size(); ++a) {
    out += "| " + r.actions[a] + " |";
    for (double v : r.values[a]) out += cell(core::fixed_text(v, dec));
    out += "\n";
  }
  out += "| **average (";
  out += std::to_string(r.actions.size()) + " actions)** |";
  for (double v : r.average) out += cell(core::fixed_text(v, dec));
  out += "\n";
  if (!r.skipped.empty()) {
    out += "\nSkipped (not computable):\n";
    for (const auto& s : r.skipped) out += "- " + s.action + ": " + s.reason + "\n";
  }
  return out;
}

std::string result_json(const EvalResult& r) {
  auto num = [](double v) { return json_number(v); };
  std::string out = "{\"dataset\": " + json_string(r.dataset) + ", \"protocol\": " + json_string(r.protocol) +
                    ", \"metric\": " + json_string(r.metric) + ", \"model\": " + json_string(r.model) + ",\n";
  out += " \"horizons_ms\": " + json_list(r.horizons_ms, [](int v) { return std::to_string(v); }) + ",\n";
  out += " \"actions\": {";
  for (size_t a = 0; a < r.actions.size(); ++a)
    out += std::string(a ? ",\n  " : "\n  ") + json_string(r.actions[a]) + ": " + json_list(r.values[a], num);
  out += "},\n";
  out += " \"average\": " + json_list(r.average, num) + ",\n";
  out += " \"windows\": {";
  for (size_t a = 0; a < r.actions.size(); ++a)
    out += (a ? ", " : "") + json_string(r.actions[a]) + ": " + std::to_string(r.windows[a]);
  out += "},\n";
  out += " \"skipped\": " + json_list(r.skipped, [](const SkippedAction& s) { return json_string(s.action); }) + ",\n";
  out += " \"skip_reasons\": {";
  for (size_t i = 0; i < r.skipped.size(); ++i)
    out += (i ? ", " : "") + json_string(r.skipped[i].action) + ": " + json_string(r.skipped[i].reason);
  out += "}}";
  return out;
}

std::string results_json(const std::vector<EvalResult>& results) {
  if (results.size() == 1) return result_json(results[0]) + "\n";
  std::string out = "[";
  for (size_t i = 0; i < results.size(); ++i) out += (i ? ",\n" : "") + result_json(results[i]);
  return out + "]\n";
}

void write_results_json(const std::string& path, const std::vector<EvalResult>& results) {
  io::write_file_atomic(path, results_json(results));
}

}  // namespace rc::eval
