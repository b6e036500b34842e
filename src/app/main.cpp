// reschunk: the command-line front end. Dispatches to a subcommand; turns rc::Error into a
// one-line message on stderr and exit status 2 (1 = the command ran and reported failure).
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "core/quote.hpp"
#include "model/resources.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif
#if defined(__unix__) || defined(__APPLE__)
#include <unistd.h>
#endif

namespace {

// A training step allocates and frees the same large activation buffers every time. glibc
// serves big blocks with fresh mmap pages, which the kernel must zero on first touch; keeping
// them on the heap made a batch-128 training step ~10% faster here. Speed only, never numbers.
// Platform-specific, hence here in the program and not in the library.
void keep_large_blocks_on_the_heap() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's maximum on 64-bit targets
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

// The default memory limit of model configurations (model/resources.hpp): the machine's
// physical memory where the platform says, else the library's default. --memory-limit overrides.
void limit_memory_to_the_machine() {
#if defined(_SC_PHYS_PAGES) && defined(_SC_PAGE_SIZE)
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) rc::model::set_memory_limit(static_cast<uint64_t>(pages) * static_cast<uint64_t>(page));
#endif
}

void print_usage() {
  std::cout << "usage: reschunk COMMAND [flags]   (reschunk COMMAND --help for details)\n\ncommands:\n";
  for (const auto& c : rc::app::commands()) std::cout << "  " << c.name << std::string(12 - std::string(c.name).size(), ' ') << c.summary << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  keep_large_blocks_on_the_heap();
  limit_memory_to_the_machine();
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
      // Readers quote what they embed; one_line is the guard for whatever a message still holds.
      std::cerr << "reschunk " << name << ": error: " << rc::core::one_line(e.what()) << "\n";
      return 2;
    } catch (const std::filesystem::filesystem_error& e) {
      // A path the user gave that the system refuses (too long, no permission, ...): bad input.
      std::cerr << "reschunk " << name << ": error: " << rc::core::quote_untrusted(e.path1().string(), 200) << ": " << e.code().message() << "\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "reschunk " << name << ": internal error: " << rc::core::one_line(e.what()) << "\n";
      return 3;
    }
  }
  std::cerr << "reschunk: unknown command " << rc::core::quote_untrusted(name) << " (reschunk --help lists them)\n";
  return 2;
}
