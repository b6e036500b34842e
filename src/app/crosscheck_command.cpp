// `reschunk crosscheck BUNDLE.tns [--out RESULT.tns|RESULT.npz] [--threads N] [--composite]`
//
// Loads an oracle crosscheck bundle, recomputes every expected quantity it holds with this
// implementation (src/crosscheck/crosscheck.hpp), prints one line per quantity (name, max abs error,
// tolerance, ok/FAIL, worst entry) and a summary line, optionally writes the results under the
// bundle's names (for the oracle's compare_bundle.py, docs/model.md "Crosscheck"; .npz: for
// numpy.load, docs/npz.md), and exits 1 if anything failed.
#include <cstdio>

#include "app/commands.hpp"
#include "app/flags.hpp"
#include "core/file_extension.hpp"
#include "io/npz.hpp"
#include "io/tns.hpp"
#include "crosscheck/crosscheck.hpp"
#include "nn/gc_block.hpp"

namespace rc::app {

int cmd_crosscheck(const Args& args) {
  Flags f("crosscheck");
  f.add_positional("bundle", "oracle crosscheck bundle (.tns)");
  f.add_output("out", "write the computed quantities here under the bundle's names: tns, or an .npz for numpy.load");
  add_thread_flag(f);
  f.add_bool("composite", "run the GC layers as separate ops instead of the fused kernel");
  if (!f.parse(args)) return 0;
  const nn::LayerPath path = f.flag("composite") ? nn::LayerPath::Composite : nn::LayerPath::Fused;
  const core::Bundle expected = io::read_tns(f.str("bundle"));
  core::Bundle results = crosscheck::compute_bundle_results(expected, path);
  if (f.has("out")) {
    results.comments.push_back("reschunk crosscheck results for " + f.str("bundle"));
    const std::string out = f.str("out");
    if (core::has_extension(out, ".npz")) io::write_npz(out, results);
    else io::write_tns(out, results);
  }
  const crosscheck::CrosscheckReport rep = crosscheck::compare_bundle_results(expected, results);
  for (const crosscheck::CrosscheckLine& l : rep.lines)
    std::printf("%-52s max_abs %.3e  tol %.3e  %-4s  %s\n", l.name.c_str(), l.max_abs, l.tol, l.ok ? "ok" : "FAIL",
                l.note.c_str());
  std::printf("crosscheck %s: %s\n", f.str("bundle").c_str(), rep.summary.c_str());
  return rep.pass() ? 0 : 1;
}

}  // namespace rc::app
