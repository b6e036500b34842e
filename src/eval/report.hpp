// Printing evaluation results: a Markdown table (actions x horizons, then the average row, then
// the skipped actions with their reasons) and the JSON object of docs/protocols.md §7, written
// atomically. Plain text formatting only; the numbers come from evaluator.hpp.
#pragma once

#include <string>
#include <vector>

#include "eval/evaluator.hpp"

namespace rc::eval {

// Decimals: euler 3, mpjpe_mm 1, ref_aa 4 (values are unrounded in the JSON).
std::string markdown_table(const EvalResult& result);
// {"dataset", "protocol", "metric", "horizons_ms", "actions", "average", "skipped"} as in section 7,
// plus "model", "windows" (per action) and "skip_reasons" (action -> reason). Numbers are the
// shortest text that reads back as the same double.
std::string result_json(const EvalResult& result);
// One object for one result, a JSON list for several.
std::string results_json(const std::vector<EvalResult>& results);
void write_results_json(const std::string& path, const std::vector<EvalResult>& results);

}  // namespace rc::eval
