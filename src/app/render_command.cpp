// `reschunk render`: skeleton figures (being written; see docs/evaluation.md).
#include "app/commands.hpp"
#include "core/error.hpp"

namespace rc::app {

int cmd_render(const Args& args) {
  (void)args;
  fail("reschunk render: not available yet");
}

}  // namespace rc::app
