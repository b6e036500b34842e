// A tiny command-line flag parser shared by every subcommand.
//
// Flags are "--name value" or "--name=value"; boolean flags are "--name". Every flag a
// subcommand accepts is declared first, so an unknown flag, a missing value or a malformed
// number is an rc::Error naming the flag and what was expected. Flag text is quoted escaped and
// truncated in messages (it may be anything).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace rc::app {

class Flags {
 public:
  // Whether the command builds a model: such commands also accept --memory-limit GIB
  // (declared here; parse() applies it to model::set_memory_limit).
  enum class Model { builds, none };
  // `command` is the usage line's name ("reschunk eval"); error messages do not repeat it (the
  // program prefixes "reschunk eval: error: ").
  explicit Flags(std::string command, Model model = Model::builds);

  // Declarations: name without dashes, help text, default (empty = required/absent).
  void add(const std::string& name, const std::string& help, std::optional<std::string> def = std::nullopt);
  void add_bool(const std::string& name, const std::string& help);
  // An output file flag: parse() checks a given (non-empty) value with io::check_output_path, so
  // a folder, a FIFO or a missing folder is refused before the command computes anything.
  void add_output(const std::string& name, const std::string& help, std::optional<std::string> def = std::nullopt);
  // Positional arguments (in order), for commands like `crosscheck BUNDLE`.
  void add_positional(const std::string& name, const std::string& help, bool required = true);

  // Parses args (the words after the subcommand). Returns false if --help was given (the help
  // text has then been printed to stdout).
  bool parse(const std::vector<std::string>& args);

  bool has(const std::string& name) const;             // given or defaulted
  std::string str(const std::string& name) const;      // throws if absent
  int64_t integer(const std::string& name) const;      // throws naming the flag if not an int
  // The same, and rc::Error naming the flag and the range unless min <= value <= max.
  int64_t integer(const std::string& name, int64_t min, int64_t max) const;
  double number(const std::string& name) const;        // finite double
  bool flag(const std::string& name) const;            // boolean flags
  std::string help() const;
  // The declared flag nearest to `name` by edit distance, if it is close enough to be a typo
  // (at most max(2, half of `name`'s length) edits), else "".
  std::string nearest_flag(const std::string& name) const;

 private:
  struct Spec {
    std::string help;
    std::optional<std::string> def;
    bool is_bool = false;
  };
  std::string command_;
  std::map<std::string, Spec> specs_;
  std::vector<std::string> order_;
  std::vector<std::string> outputs_;
  std::vector<std::pair<std::string, bool>> positional_;   // name, required
  std::map<std::string, std::string> positional_help_;
  std::map<std::string, std::string> values_;
};

// RESCHUNK_THREADS if set (rc::Error on a bad value), else the hardware thread count.
int default_thread_count();
// Declares --threads, the same text in every command; `what` names the threads ("worker threads").
// Flags::parse() of a command that declared it then sets the library's thread count
// (core::set_num_threads) from --threads if given, else default_thread_count(), after every other
// flag check and before the command works.
void add_thread_flag(Flags& flags, const std::string& what = "worker threads");

}  // namespace rc::app
