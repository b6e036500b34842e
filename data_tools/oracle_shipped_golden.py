#!/usr/bin/env python3
"""Golden numbers of the shipped CMU model, computed by the PyTorch oracle (not by this project's code).

  /usr/bin/python3 data_tools/oracle_shipped_golden.py --tns STATE.tns --clip docs/examples/cmu_walking.txt \
      [--blob docs/models/cmu.rcb] --out tests/eval/shipped_cmu_golden.inc [--oracle DIR] [--provenance TEXT]

STATE.tns is the model's state dict as `reschunk export --checkpoint C.ckpt --out STATE.tns` writes it
(reference names, configuration in `# reschunk-config:` lines; docs/checkpoint_format.md "Exchange with
PyTorch"). The script loads it into the oracle's ResChunkOracle (the shared oracle folder,
reschunk_oracle.py; strict=True) and runs the eval-mode forward (BatchNorm running statistics, no
dropout; eval_skip_unused, which returns the same pred_1) on a few windows cut from the clip:

  the clip is expmap text at the field's 50 Hz (117 values per line, CMU); window w starts at clip
  line START[w] (0-based): observed = lines START, START+2, ..., START+48 (25 frames at 25 Hz),
  ground truth = lines START+50, ..., START+98. The last window (start 51 in a 150-line clip) is the
  one `reschunk predict --hold-out` observes (the clip's last 50 lines held out).

Computed in float32 (the golden values) and again in float64 from the same float32 input (to measure
how far float32 rounding alone moves each quantity: err, the oracle's rule in compare_bundle.py):

  pred_1 at the paper's horizons k = 1, 3, 7, 9, 13, 24 (80 ... 1000 ms) for every node;
  mpjpe_mm at those horizons: FK on the 38-joint CMU skeleton (protocols.md section 4: parents,
    offsets = 70 x the table, row vectors p_j = o_j G_par + p_par, G_j = R_j G_par, R by the Martinez
    expmap formula of 3a), root position and orientation zeroed, mean over all 38 joints; the
    predicted frame takes the 24 modelled joints from pred_1 and every other value from the last
    observed frame (as the evaluator fills them);
  err_pred = max |pred32 - pred64| over all of pred_1, max_pred = max |pred64|;
  err_mpjpe = max |mpjpe(pred32) - mpjpe(pred64)|, max_mpjpe.

A test then holds max |actual - golden| <= 20 * err + 1e-6 * max (docs/numerics.md, the oracle's rule).
Writes a C++ include file with the numbers and their provenance. Needs torch and numpy.

  /usr/bin/python3 data_tools/oracle_shipped_golden.py --tns STATE.tns --synthetic --out tests/eval/shipped_h36m_golden.inc

--synthetic (the shipped H3.6M model, whose data may not be redistributed): no clip and no mpjpe; the
input is SYNTHETIC_WINDOWS windows x[w, n, t] = ((7 w + 3 n + 5 t) mod 17 - 8) / 16, exact in float32
and rebuilt by the test from the same formula, and the include holds pred_1 (and its err / max) only.
"""
import argparse
import datetime
import hashlib
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

HORIZONS = [1, 3, 7, 9, 13, 24]
STARTS = [0, 17, 34, 51]
SYNTHETIC_WINDOWS = 2
CMU_USED = [0, 1, 2, 3, 4, 5, 8, 9, 10, 11, 13, 14, 15, 16, 17, 18, 21, 22, 23, 26, 29, 30, 31, 34]
CMU_PARENTS = [-1, 0, 1, 2, 3, 4, 5, 0, 7, 8, 9, 10, 11, 0, 13, 14, 15, 16, 17, 18, 15, 20, 21, 22, 23, 24, 25, 23, 27,
               15, 29, 30, 31, 32, 33, 34, 32, 36]
CMU_OFFSETS_70 = [
    (0, 0, 0), (0, 0, 0), (1.65674, -1.80282, 0.62477), (2.5972, -7.13576, 0), (2.49236, -6.8477, 0),
    (0.19704, -0.54136, 2.14581), (0, 0, 1.11249), (0, 0, 0), (-1.6107, -1.80282, 0.62476), (-2.59502, -7.12977, 0),
    (-2.4678, -6.78024, 0), (-0.23024, -0.63258, 2.13368), (0, 0, 1.11569), (0, 0, 0), (0.01961, 2.0545, -0.14112),
    (0.01021, 2.06436, -0.05921), (0, 0, 0), (0.00713, 1.56711, 0.14968), (0.03429, 1.56041, -0.10006),
    (0.01305, 1.6256, -0.05265), (0, 0, 0), (3.54205, 0.90436, -0.17364), (4.86513, 0, 0), (3.35554, 0, 0), (0, 0, 0),
    (0.66117, 0, 0), (0.53306, 0, 0), (0, 0, 0), (0.5412, 0, 0.5412), (0, 0, 0), (-3.49802, 0.75994, -0.32616),
    (-5.02649, 0, 0), (-3.36431, 0, 0), (0, 0, 0), (-0.73041, 0, 0), (-0.58887, 0, 0), (0, 0, 0),
    (-0.59786, 0, 0.59786)]


def read_config(path):
    """The `# reschunk-config: key = value` comment lines at the top of an export."""
    cfg = {}
    with open(path) as f:
        for n, line in enumerate(f):
            body = line.lstrip("#").strip()
            if line.startswith("#") and body.startswith("reschunk-config:"):
                key, _, value = body[len("reschunk-config:"):].partition("=")
                cfg[key.strip()] = value.strip()
            elif n > 0 and not line.startswith("#"):
                break  # the first tensor: the header is over
    return cfg


def expmap_to_rotmat(np, r):
    """protocols.md 3a (Martinez): k = r / (|r| + eps), R = I + sin(t) K + (1 - cos t) K K."""
    t = np.linalg.norm(r)
    k = r / (t + 1.1920929e-7)
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(t) * K + (1.0 - np.cos(t)) * (K @ K)


def positions_root_zeroed(np, frame):
    """38 joint positions of one 117-value frame, root position and orientation zeroed (protocols.md 3b/4)."""
    rot = frame[3:].reshape(38, 3).copy()
    rot[0] = 0.0
    p = [None] * 38
    g = [None] * 38
    for j in range(38):
        R = expmap_to_rotmat(np, rot[j])
        o = 70.0 * np.array(CMU_OFFSETS_70[j], dtype=np.float64)
        par = CMU_PARENTS[j]
        if par < 0:
            p[j], g[j] = o, R
        else:
            p[j] = o @ g[par] + p[par]
            g[j] = R @ g[par]
    return np.array(p)


def mpjpe(np, clip, start, pred):
    """mpjpe_mm at each horizon of one window; pred [72, 25] float64."""
    last = clip[start + 48]
    out = []
    for k in HORIZONS:
        gt = clip[start + 50 + 2 * k]
        fr = last.copy()
        for i, j in enumerate(CMU_USED):
            fr[3 + 3 * j: 6 + 3 * j] = pred[3 * i: 3 * i + 3, k]
        a, b = positions_root_zeroed(np, gt), positions_root_zeroed(np, fr)
        out.append(float(np.mean(np.linalg.norm(a - b, axis=1))))
    return out


def fail(message):
    """Bad input: one line on stderr naming what was wrong, exit status 2 (as the reschunk program)."""
    print(message, file=sys.stderr)
    sys.exit(2)


def sha256(path):
    return hashlib.sha256(open(path, "rb").read()).hexdigest()


def header_lines(np, torch, args, what, inputs):
    """The include's provenance comment: generator, versions, state dict, `inputs`, --provenance."""
    return [
        "// Generated by data_tools/oracle_shipped_golden.py (run by data_tools/record_shipped_model.sh); do not edit.",
        f"// Golden numbers of {what}, computed by the PyTorch oracle",
        "// (ResChunkOracle of the shared oracle folder, eval mode, float32; err = float32-vs-float64 deviation).",
        f"// torch {torch.__version__}, numpy {np.__version__}, {datetime.date.today().isoformat()}",
        f"// state dict: {os.path.basename(args.tns)} sha256 {sha256(args.tns)}",
        inputs,
    ] + ["// " + p for p in args.provenance.splitlines()]


def pred1_lines(p32):
    """kPred1 [window][horizon][node] of the oracle's float32 prediction p32 [W, K, T]."""
    lines = ["// pred_1 [window][horizon][node] of the oracle's float32 prediction",
             "inline constexpr float kPred1[kWindows][kHorizons][kNodes] = {"]
    for i in range(p32.shape[0]):
        lines.append("    {")
        for k in HORIZONS:
            vals = [f"{float(v):.9g}f" for v in p32[i, :, k]]
            chunks = [", ".join(vals[a:a + 6]) for a in range(0, len(vals), 6)]
            lines.append("        {" + (",\n         ".join(chunks)) + "},")
        lines.append("    },")
    lines.append("};")
    return lines


def write_atomically(path, lines):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, path)


def predict32_64(torch, model, x):
    """pred_1 [W, K, T] in float32 and in float64 from the same float32 input x [W, K, T]."""
    x32 = torch.from_numpy(x)
    with torch.no_grad():
        _, p32 = model(x32)
        _, p64 = model.double()(x32.double())
    model.float()
    return p32.permute(0, 2, 1).contiguous().numpy(), p64.permute(0, 2, 1).contiguous().numpy()


def synthetic_golden(np, torch, model, ocfg, args):
    """--synthetic: pred_1 of the formula windows (see the top of this file)."""
    W, K, T = SYNTHETIC_WINDOWS, ocfg.nodes, ocfg.t_in
    x = np.array([[[((7 * w + 3 * n + 5 * t) % 17 - 8) / 16.0 for t in range(T)] for n in range(K)] for w in range(W)],
                 dtype=np.float32)
    p32, p64 = predict32_64(torch, model, x)
    err_pred = float(np.abs(p32.astype(np.float64) - p64).max())
    max_pred = float(np.abs(p64).max())
    lines = header_lines(np, torch, args, f"the shipped {ocfg.num_joints}-joint model on formula windows",
                         "// Input: x[w][n][t] = ((7 w + 3 n + 5 t) mod 17 - 8) / 16 (exact in float32).")
    lines += [
        "",
        f"inline constexpr int kWindows = {W};",
        f"inline constexpr int kHorizons = {len(HORIZONS)};",
        "inline constexpr int kHorizonFrames[kHorizons] = {" + ", ".join(map(str, HORIZONS)) + "};",
        f"inline constexpr int kNodes = {K};",
        f"inline constexpr int kFrames = {T};",
        f"inline constexpr double kErrPred = {err_pred:.9g};   // max |pred32 - pred64| over all of pred_1",
        f"inline constexpr double kMaxPred = {max_pred:.9g};",
    ]
    lines += pred1_lines(p32)
    write_atomically(args.out, lines)
    print(f"wrote {args.out}: {W} formula windows, err_pred {err_pred:.3g} (max {max_pred:.3g})")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tns", required=True, help="state dict exported by `reschunk export --checkpoint C --out STATE.tns`")
    ap.add_argument("--clip", default=os.path.join(ROOT, "docs", "examples", "cmu_walking.txt"))
    ap.add_argument("--synthetic", action="store_true", help="formula input, pred_1 only (any dataset; see above)")
    ap.add_argument("--blob", default="docs/models/cmu.rcb", help="the shipped blob of this state dict (named in the include)")
    ap.add_argument("--out", required=True, help="C++ include file to write")
    ap.add_argument("--oracle", default=os.path.join(os.environ.get("RESCHUNK_SHARED", os.path.join(ROOT, "..", "shared")), "oracle"))
    ap.add_argument("--provenance", default="", help="extra provenance lines (the checkpoint, the command)")
    args = ap.parse_args()

    import numpy as np
    import torch
    sys.path.insert(0, args.oracle)
    import reschunk_oracle as orc
    import tns

    if not os.path.isfile(args.tns):
        fail(f"{args.tns}: no such file (expected a state dict written by `reschunk export --checkpoint C --out STATE.tns`)")
    out_dir = os.path.dirname(os.path.abspath(args.out))
    if not os.path.isdir(out_dir):
        fail(f"--out {args.out}: folder {out_dir} does not exist")
    cfg = read_config(args.tns)
    required = ["num_joints", "t_in", "t_out", "hidden", "encoder_hidden", "encoder_mlp_hidden",
                "encoder_mlp_num_layers", "n_chunks"]
    missing = [key for key in required if key not in cfg]
    if missing:
        fail(f"{args.tns}: no `# reschunk-config: {missing[0]} = ...` line (expected a state dict written by "
                 "`reschunk export --checkpoint C --out STATE.tns`)")
    need = {"residual_mode": "frame_cumulative", "use_pono": "true", "single_scale": "false",
            "one_chunk_global_residual": "false"}
    for key, value in need.items():
        if cfg.get(key, value) != value:
            fail(f"{args.tns}: {key} = {cfg.get(key)}; the oracle computes the paper model only ({key} = {value})")
    num = lambda key: int(cfg[key])
    ocfg = orc.ResChunkConfig(num_joints=num("num_joints"), t_in=num("t_in"), t_out=num("t_out"), gcn_hidden=num("hidden"),
                              encoder_hidden=num("encoder_hidden"), encoder_mlp_hidden=num("encoder_mlp_hidden"),
                              encoder_mlp_num_layers=num("encoder_mlp_num_layers"), n_chunks=num("n_chunks"),
                              pono_eps=float(cfg.get("pono_eps", "1e-5")), cluster_backend="numpy", eval_skip_unused=True)
    if (not args.synthetic and ocfg.num_joints != 24) or ocfg.t_in != 25 or ocfg.t_out != 25:
        fail(f"{args.tns}: expected a 24-joint CMU model (or --synthetic) with 25 -> 25 frames")
    if float(cfg.get("bn_eps", "1e-5")) != 1e-5:
        fail(f"{args.tns}: bn_eps = {cfg['bn_eps']}; the oracle's BatchNorm uses torch's 1e-5")
    sd = {k: torch.as_tensor(v) for k, v in tns.read(args.tns).items()}
    model = orc.ResChunkOracle(ocfg)
    model.load_state_dict(sd, strict=True)
    model.eval()

    if args.synthetic:
        synthetic_golden(np, torch, model, ocfg, args)
        return
    clip = np.loadtxt(args.clip, delimiter=",", dtype=np.float64, ndmin=2)
    if clip.shape[1] != 117 or clip.shape[0] < STARTS[-1] + 99:
        fail(f"{args.clip}: {clip.shape}, expected 117 values per line and at least {STARTS[-1] + 99} lines")
    cols = [3 + 3 * j + c for j in CMU_USED for c in range(3)]
    x = np.stack([clip[s: s + 49: 2][:, cols].T for s in STARTS]).astype(np.float32)  # [B, 72, 25]
    p32, p64 = predict32_64(torch, model, x)
    err_pred = float(np.abs(p32.astype(np.float64) - p64).max())
    max_pred = float(np.abs(p64).max())
    m32 = [mpjpe(np, clip, s, p32[i].astype(np.float64)) for i, s in enumerate(STARTS)]
    m64 = [mpjpe(np, clip, s, p64[i]) for i, s in enumerate(STARTS)]
    err_mpjpe = float(np.abs(np.array(m32) - np.array(m64)).max())
    max_mpjpe = float(np.abs(np.array(m64)).max())

    lines = header_lines(np, torch, args, f"the shipped CMU model {args.blob}",
                         f"// clip: docs/examples/{os.path.basename(args.clip)} sha256 {sha256(args.clip)}")
    lines += [
        "// Included by tests/eval/shipped_model_test.cpp, each model's numbers inside a namespace of their own.",
        "",
        f"inline constexpr int kWindows = {len(STARTS)};",
        "inline constexpr int kStarts[kWindows] = {" + ", ".join(map(str, STARTS)) + "};  // clip line of each window's first observed frame",
        f"inline constexpr int kHorizons = {len(HORIZONS)};",
        "inline constexpr int kHorizonFrames[kHorizons] = {" + ", ".join(map(str, HORIZONS)) + "};",
        f"inline constexpr int kNodes = {ocfg.nodes};",
        f"inline constexpr double kErrPred = {err_pred:.9g};   // max |pred32 - pred64| over all of pred_1",
        f"inline constexpr double kMaxPred = {max_pred:.9g};",
        f"inline constexpr double kErrMpjpe = {err_mpjpe:.9g};  // max |mpjpe(pred32) - mpjpe(pred64)|",
        f"inline constexpr double kMaxMpjpe = {max_mpjpe:.9g};",
        "// mpjpe_mm [window][horizon] of the oracle's float32 prediction",
        "inline constexpr double kMpjpeMm[kWindows][kHorizons] = {",
    ]
    for row in m32:
        lines.append("    {" + ", ".join(f"{v:.9g}" for v in row) + "},")
    lines.append("};")
    lines += pred1_lines(p32)
    write_atomically(args.out, lines)
    print(f"wrote {args.out}: {len(STARTS)} windows (starts {STARTS}), err_pred {err_pred:.3g} (max {max_pred:.3g}), "
          f"err_mpjpe {err_mpjpe:.3g} (max {max_mpjpe:.3g})")
    for s, row in zip(STARTS, m32):
        print(f"  window at clip line {s}: mpjpe_mm " + " ".join(f"{(k + 1) * 40}ms={v:.2f}" for k, v in zip(HORIZONS, row)))


if __name__ == "__main__":
    main()
