// `reschunk export` / `reschunk import`: checkpoint <-> tns state dict with the reference
// (PyTorch) names (run/tns_exchange.hpp, docs/checkpoint_format.md "Exchange with PyTorch").
//   reschunk export --checkpoint run/best.ckpt --out best.tns
//   reschunk export --checkpoint run/best.ckpt --format npz --out best.npz       (numpy.load; docs/npz.md)
//   reschunk export --checkpoint run/best.ckpt --format blob --out best.rcb      (docs/blob_format.md)
//   reschunk export --checkpoint run/best.ckpt --format c-array --out model.c    (same bytes, for flash)
//   ... --batchnorm keep: BatchNorm as the model holds it (version-1 blob, bit-identical to the
//   model's prediction) instead of the default fold (version 2: scale/shift, 25% fewer bytes)
//   reschunk import --tns state_dict.tns --config model.cfg --out model.ckpt [--prefix after.]
//   reschunk import --npz state_dict.npz --config model.cfg --out model.ckpt   (an .npz has no comments:
//     the configuration comes from --config or the archive's config.* arrays)
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "app/flags.hpp"
#include "core/error.hpp"
#include "core/file_extension.hpp"
#include "core/quote.hpp"
#include "deploy/blob_writer.hpp"
#include "deploy/model_header.hpp"
#include "io/atomic_file.hpp"
#include "io/npz.hpp"
#include "io/tns.hpp"
#include "run/checkpoint.hpp"
#include "run/tns_exchange.hpp"

namespace rc::app {

int cmd_export(const Args& args) {
  Flags flags("reschunk export");
  flags.add("checkpoint", "a checkpoint (training or model)");
  flags.add_output("out", "file to write");
  flags.add("format", "tns (state dict under the reference names), npz (the same state dict as float32 / int64 arrays "
                      "for numpy.load; no configuration), blob (weights blob for the inference core) or c-array (the blob's "
                      "bytes as C source, and beside it a header with its length and arena size: model.c -> model.h)",
            "tns");
  flags.add("symbol", "c-array: name of the array", "reschunk_model");
  flags.add("batchnorm", "blob, c-array: fold (BatchNorm as scale and shift, version-2 blob: smaller and faster, "
                         "equal to the model up to float32 rounding) or keep (weight, bias and running statistics, "
                         "version-1 blob: the model's prediction bit for bit); docs/blob_format.md", "fold");
  if (!flags.parse(args)) return 0;
  const std::string format = flags.str("format");
  if (format != "tns" && format != "npz" && format != "blob" && format != "c-array")
    fail("--format must be tns, npz, blob or c-array, got " + core::quote_untrusted(format));
  const std::string bn = flags.str("batchnorm");
  if (bn != "fold" && bn != "keep") fail("--batchnorm must be fold or keep, got " + core::quote_untrusted(bn));
  if (format == "c-array") deploy::check_c_identifier(flags.str("symbol"));
  const core::Bundle ckpt = io::read_checkpoint_file(flags.str("checkpoint"));
  if (format == "blob" || format == "c-array") {
    const std::unique_ptr<model::ResChunk> m = run::load_model(ckpt);
    core::Bundle state;
    state.source = flags.str("checkpoint");
    m->save_state(state);
    const std::vector<unsigned char> blob = deploy::make_blob(
        m->config(), state, bn == "fold" ? deploy::BatchNormStorage::fold : deploy::BatchNormStorage::keep);
    if (format == "blob") {
      io::write_file_atomic(flags.str("out"), std::string(blob.begin(), blob.end()));
    } else {
      // model.c and beside it model.h (the same name ending in .h instead of .c, or with .h added)
      const std::string out = flags.str("out");
      const bool dot_c = core::has_extension(out, ".c");
      const std::string header = (dot_c ? out.substr(0, out.size() - 2) : out) + ".h";
      const std::string source = deploy::blob_c_array(blob, flags.str("symbol"));
      io::write_file_atomic(header, deploy::blob_c_header(blob, flags.str("symbol")));
      io::write_file_atomic(out, source);
      std::cout << "wrote " << header << ": declarations and arena size (" << deploy::arena_bytes_any_target(blob, 1, false)
                << " bytes at batch 1)\n";
    }
    std::cout << "wrote " << flags.str("out") << ": " << (format == "blob" ? "weights blob" : "C array of the weights blob")
              << " (version " << (bn == "fold" ? 2 : 1) << ", BatchNorm " << (bn == "fold" ? "folded" : "kept") << "), "
              << blob.size() << " bytes\n";
    return 0;
  }
  const core::Bundle b = run::export_to_bundle(ckpt);
  if (format == "npz") io::write_npz(flags.str("out"), b);
  else io::write_tns(flags.str("out"), b);
  std::cout << "wrote " << flags.str("out") << ": " << b.names().size() << " state-dict entries"
            << (format == "npz" ? " (the configuration is not stored: import --npz needs --config)" : "") << "\n";
  return 0;
}

int cmd_import(const Args& args) {
  Flags flags("reschunk import");
  flags.add("tns", "tns file holding a ResChunk state dict (reference names)", "");
  flags.add("npz", "or an .npz (numpy.savez) holding it, float32 / int64 arrays under the reference names", "");
  flags.add("config", "key = value model configuration (needed unless the tns carries one)", "");
  flags.add("prefix", "name prefix of the state inside the tns (e.g. after. in an oracle bundle)", "");
  flags.add_output("out", "checkpoint to write (kind model: usable by predict / eval / export, not resumable)");
  if (!flags.parse(args)) return 0;
  const std::string tns = flags.str("tns"), npz = flags.str("npz");
  if (tns.empty() == npz.empty()) fail("pass one of --tns FILE or --npz FILE");
  const core::Bundle b = tns.empty() ? io::read_npz(npz) : io::read_tns(tns);
  const core::Bundle f = run::import_from_bundle(b, flags.str("config"), flags.str("prefix"));
  io::write_checkpoint_file(flags.str("out"), f);
  std::cout << "wrote " << flags.str("out") << " (" << run::checkpoint_config(f).model.summary() << ")\n";
  return 0;
}

}  // namespace rc::app
