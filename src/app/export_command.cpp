// `reschunk export` / `reschunk import`: checkpoint <-> tns state dict with the reference
// (PyTorch) names (run/tns_exchange.hpp, docs/checkpoint_format.md "Exchange with PyTorch").
//   reschunk export --checkpoint run/best.ckpt --out best.tns
//   reschunk import --tns state_dict.tns --config model.cfg --out model.ckpt [--prefix after.]
#include <iostream>

#include "app/commands.hpp"
#include "app/flags.hpp"
#include "core/error.hpp"
#include "io/tns.hpp"
#include "run/checkpoint.hpp"
#include "run/tns_exchange.hpp"

namespace rc::app {

int cmd_export(const Args& args) {
  Flags flags("reschunk export");
  flags.add("checkpoint", "a checkpoint (training or model)");
  flags.add("out", "tns file to write (state dict under the reference names)");
  if (!flags.parse(args)) return 0;
  const core::Bundle ckpt = io::read_checkpoint_file(flags.str("checkpoint"));
  const core::Bundle b = run::export_to_bundle(ckpt);
  io::write_tns(flags.str("out"), b);
  std::cout << "wrote " << flags.str("out") << ": " << b.names().size() << " state-dict entries\n";
  return 0;
}

int cmd_import(const Args& args) {
  Flags flags("reschunk import");
  flags.add("tns", "tns file holding a ResChunk state dict (reference names)");
  flags.add("config", "key = value model configuration (needed unless the tns carries one)", "");
  flags.add("prefix", "name prefix of the state inside the tns (e.g. after. in an oracle bundle)", "");
  flags.add("out", "checkpoint to write (kind model: usable by predict / eval / export, not resumable)");
  if (!flags.parse(args)) return 0;
  const core::Bundle b = io::read_tns(flags.str("tns"));
  const core::Bundle f = run::import_from_bundle(b, flags.str("config"), flags.str("prefix"));
  io::write_checkpoint_file(flags.str("out"), f);
  std::cout << "wrote " << flags.str("out") << " (" << run::checkpoint_config(f).model.summary() << ")\n";
  return 0;
}

}  // namespace rc::app
