// Implementation of the shared flag parser (see flags.hpp).
#include "app/flags.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "core/error.hpp"
#include "core/quote.hpp"
#include "core/thread_pool.hpp"
#include "io/atomic_file.hpp"
#include "model/resources.hpp"

namespace rc::app {

Flags::Flags(std::string command, Model model) : command_(std::move(command)) {
  if (model == Model::builds)
    add("memory-limit",
        "refuse model configurations whose estimated memory (model + one batch) exceeds this many GiB; 0 = no limit "
        "(default: the machine's physical memory)");
}

namespace {

// Levenshtein distance (insert, delete, substitute: 1 each).
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

size_t common_start(const std::string& a, const std::string& b) {
  size_t n = 0;
  while (n < a.size() && n < b.size() && a[n] == b[n]) ++n;
  return n;
}

}  // namespace

std::string Flags::nearest_flag(const std::string& name) const {
  std::string best;
  size_t best_d = std::max<size_t>(2, name.size() / 2) + 1, best_start = 0;
  for (const std::string& known : order_) {  // ties: the longer common start, then the first declared
    const size_t d = edit_distance(name, known), start = common_start(name, known);
    if (d < best_d || (d == best_d && !best.empty() && start > best_start)) {
      best_d = d;
      best_start = start;
      best = known;
    }
  }
  return best;
}

void Flags::add(const std::string& name, const std::string& help, std::optional<std::string> def) {
  specs_[name] = Spec{help, std::move(def), false};
  order_.push_back(name);
}

void Flags::add_bool(const std::string& name, const std::string& help) {
  specs_[name] = Spec{help, std::nullopt, true};
  order_.push_back(name);
}

void Flags::add_output(const std::string& name, const std::string& help, std::optional<std::string> def) {
  add(name, help + " (- or /dev/stdout = standard output; a symbolic link is written through; a folder, FIFO or socket is refused)",
      std::move(def));
  outputs_.push_back(name);
}

void Flags::add_positional(const std::string& name, const std::string& help, bool required) {
  positional_.emplace_back(name, required);
  positional_help_[name] = help;
}

namespace {

// --threads (see add_thread_flag).
void apply_thread_flag(const Flags& flags) {
  if (flags.has("threads")) {
    const int64_t n = flags.integer("threads");
    if (n < 1 || n > core::kMaxThreads) {
      fail("--threads must be between 1 and " + std::to_string(core::kMaxThreads) + ", got " + std::to_string(n));
    }
    core::set_num_threads(static_cast<int>(n));
  } else {
    core::set_num_threads(default_thread_count());
  }
}

}  // namespace

bool Flags::parse(const std::vector<std::string>& args) {
  size_t next_positional = 0;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << help();
      return false;
    }
    if (arg.rfind("--", 0) == 0) {
      std::string name = arg.substr(2);
      std::optional<std::string> value;
      if (auto eq = name.find('='); eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      auto it = specs_.find(name);
      if (it == specs_.end()) {
        const std::string near = nearest_flag(name);
        fail("unknown flag " + core::quote_untrusted("--" + name) + (near.empty() ? std::string() : "; did you mean --" + near + "?") +
             " (see --help)");
      }
      if (it->second.is_bool) {
        if (value) fail("flag --" + name + " takes no value");
        values_.insert_or_assign(name, std::string(1, '1'));  // (not = "1": GCC 12 -Wrestrict false positive)
        continue;
      }
      if (!value) {
        if (i + 1 >= args.size()) fail("flag --" + name + " needs a value");
        value = args[++i];
      }
      values_[name] = *value;
      continue;
    }
    if (next_positional >= positional_.size()) fail("unexpected argument " + core::quote_untrusted(arg) + " (see --help)");
    values_[positional_[next_positional++].first] = arg;
  }
  for (size_t p = next_positional; p < positional_.size(); ++p) {
    if (positional_[p].second) fail("missing argument " + positional_[p].first + " (see --help)");
  }
  if (values_.count("memory-limit")) {
    const double gib = number("memory-limit");
    if (gib < 0 || gib > 1e9) fail("--memory-limit expects GiB in [0, 1e9], got " + core::quote_untrusted(values_["memory-limit"]));
    const double bytes = gib * 1073741824.0;
    if (gib > 0 && bytes < 1.0)  // would round to 0, which means no limit
      fail("--memory-limit " + core::quote_untrusted(values_["memory-limit"]) +
           " GiB is below one byte; expected 0 (no limit) or at least 1 byte (9.32e-10 GiB)");
    model::set_memory_limit(static_cast<uint64_t>(bytes));
  }
  for (const std::string& name : outputs_) {
    auto it = values_.find(name);
    if (it == values_.end() || it->second.empty()) continue;
    try {
      io::check_output_path(it->second);
    } catch (const Error& e) {
      fail("--" + name + " " + e.what());
    }
  }
  if (specs_.count("threads")) apply_thread_flag(*this);
  return true;
}

bool Flags::has(const std::string& name) const {
  if (values_.count(name)) return true;
  auto it = specs_.find(name);
  return it != specs_.end() && it->second.def.has_value();
}

std::string Flags::str(const std::string& name) const {
  if (auto it = values_.find(name); it != values_.end()) return it->second;
  auto spec = specs_.find(name);
  if (spec != specs_.end() && spec->second.def) return *spec->second.def;
  fail("missing required flag --" + name + " (see --help)");
}

int64_t Flags::integer(const std::string& name) const {
  const std::string text = str(name);
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE) {
    fail("--" + name + " expects an integer, got " + core::quote_untrusted(text));
  }
  return v;
}

int64_t Flags::integer(const std::string& name, int64_t min, int64_t max) const {
  const int64_t v = integer(name);
  if (v < min || v > max)
    fail("--" + name + " must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " + std::to_string(v));
  return v;
}

double Flags::number(const std::string& name) const {
  const std::string text = str(name);
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
    fail("--" + name + " expects a finite number, got " + core::quote_untrusted(text));
  }
  return v;
}

bool Flags::flag(const std::string& name) const { return values_.count(name) != 0; }

std::string Flags::help() const {
  std::ostringstream out;
  out << "usage: " << command_;
  for (const auto& [name, required] : positional_) out << (required ? " " : " [") << name << (required ? "" : "]");
  out << " [flags]\n";
  for (const auto& [name, required] : positional_) out << "  " << name << "\n      " << positional_help_.at(name) << "\n";
  for (const auto& name : order_) {
    const Spec& s = specs_.at(name);
    out << "  --" << name << (s.is_bool ? "" : " VALUE") << "\n      " << s.help;
    if (s.def && !s.def->empty()) out << " (default: " << *s.def << ")";  // an empty default: the help says what absence means
    out << "\n";
  }
  return out.str();
}

int default_thread_count() {
  // The one place the program reads RESCHUNK_THREADS: the library only takes explicit counts.
  const char* env = std::getenv("RESCHUNK_THREADS");
  if (env != nullptr && *env != '\0') return core::parse_thread_count(env, "RESCHUNK_THREADS");
  return core::hardware_threads();
}

void add_thread_flag(Flags& flags, const std::string& what) {
  flags.add("threads", what + " (default: RESCHUNK_THREADS or all cores); computed values do not depend on it");
}


}  // namespace rc::app
