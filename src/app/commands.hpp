// The reschunk subcommands. Each takes the words after its name and returns the exit status;
// bad input is reported by throwing rc::Error (main prints it and exits with status 2).
#pragma once

#include <string>
#include <vector>

namespace rc::app {

using Args = std::vector<std::string>;

struct Command {
  const char* name;
  const char* summary;
  int (*run)(const Args& args);
};

// The table main() dispatches on (commands.cpp). Add a command: declare it here, list it there.
const std::vector<Command>& commands();

int cmd_bench(const Args& args);        // bench_command.cpp
int cmd_convert(const Args& args);      // convert_command.cpp
int cmd_fk(const Args& args);           // fk_command.cpp
int cmd_inspect(const Args& args);      // inspect_command.cpp
int cmd_eval(const Args& args);         // eval_command.cpp
int cmd_render(const Args& args);       // render_command.cpp
int cmd_crosscheck(const Args& args);   // crosscheck_command.cpp
int cmd_train(const Args& args);        // train_command.cpp
int cmd_demo(const Args& args);         // demo_command.cpp
int cmd_predict(const Args& args);      // predict_command.cpp
int cmd_export(const Args& args);       // export_command.cpp
int cmd_import(const Args& args);       // export_command.cpp

}  // namespace rc::app
