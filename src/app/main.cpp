// reschunk: the command-line front end. Dispatches to a subcommand; turns rc::Error into a
// one-line message on stderr and exit status 2 (1 = the command ran and reported failure).
#include <exception>
#include <iostream>
#include <string>

#include "app/commands.hpp"
#include "core/error.hpp"

namespace {

void print_usage() {
  std::cout << "usage: reschunk COMMAND [flags]   (reschunk COMMAND --help for details)\n\ncommands:\n";
  for (const auto& c : rc::app::commands()) std::cout << "  " << c.name << std::string(12 - std::string(c.name).size(), ' ') << c.summary << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h" || std::string(argv[1]) == "help") {
    print_usage();
    return argc < 2 ? 2 : 0;
  }
  const std::string name = argv[1];
  rc::app::Args args(argv + 2, argv + argc);
  for (const auto& c : rc::app::commands()) {
    if (name != c.name) continue;
    try {
      return c.run(args);
    } catch (const rc::Error& e) {
      std::cerr << "reschunk " << name << ": error: " << e.what() << "\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "reschunk " << name << ": internal error: " << e.what() << "\n";
      return 3;
    }
  }
  std::cerr << "reschunk: unknown command '" << name << "' (reschunk --help lists them)\n";
  return 2;
}
