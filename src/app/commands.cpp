// The subcommand table.
#include "app/commands.hpp"

namespace rc::app {

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"bench", "measure GEMM, training-step and inference speed", cmd_bench},
  };
  return table;
}

}  // namespace rc::app
