#!/usr/bin/env python3
"""End-to-end check of the path "model trained in PyTorch -> weights blob -> inference core".

  /usr/bin/python3 data_tools/check_torch_to_blob.py [--joints 21] [--hidden 256] [--steps 2]

Builds the oracle model (ResChunkOracle from the shared oracle folder: the reference's
state_dict names and shapes), trains it a few Adam steps on seeded smooth trajectories (so the
weights and the BatchNorm running statistics are not the initial ones), saves its state_dict with
torch.save exactly as the authors' code would, and then runs the documented commands
(docs/inference.md, "A model trained elsewhere"):

  python3 data_tools/state_dict_to_tns.py --in model.pt --out state.tns
  build/reschunk import --tns state.tns --config model.cfg --out model.ckpt
  build/reschunk export --checkpoint model.ckpt --format blob --out model.rcb
  build/reschunk inspect model.rcb
  build/infer_example model.rcb x.f32 y.f32 BATCH        (the C API: rc_predict)

and compares the core's y with the torch model's eval-mode prediction (pred_1; the oracle returns
it as [B, T_out, K], the core writes [B, K, T_out]) under the oracle's rule: max|core - torch32|
<= 20 * err + 1e-6 * max|torch64|, where err = max|torch32 - torch64| is how far float32 rounding
alone moves the prediction (the same model and input run in float64). Exit status 0 on a pass.

Needs torch and numpy (the project itself does not); `make` first. The oracle folder defaults to
$RESCHUNK_SHARED/oracle. Everything is written to a temporary folder that is removed afterwards
(--keep DIR keeps it).
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def run(cmd, max_lines=12):
    print("+ " + " ".join(cmd), flush=True)
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    out = r.stdout.strip()
    lines = out.split("\n")
    if len(lines) > max_lines and r.returncode == 0:
        out = "\n".join(lines[:max_lines] + [f"... ({len(lines) - max_lines} more lines)"])
    if out:
        print("  " + out.replace("\n", "\n  "), flush=True)
    if r.returncode != 0:
        sys.exit(f"command failed with status {r.returncode}: {' '.join(cmd)}")


def smooth_inputs(torch, batch, nodes, frames, seed):
    """Seeded smooth trajectories (sums of slow sinusoids), like the oracle's synthetic bundles."""
    g = torch.Generator().manual_seed(seed)
    t = torch.arange(frames, dtype=torch.float64) / 25.0
    amp = 0.5 * torch.rand(batch, nodes, 3, 1, generator=g, dtype=torch.float64)
    freq = 0.2 + 2.0 * torch.rand(batch, nodes, 3, 1, generator=g, dtype=torch.float64)
    phase = 6.283 * torch.rand(batch, nodes, 3, 1, generator=g, dtype=torch.float64)
    x = (amp * torch.sin(6.283 * freq * t + phase)).sum(dim=2)
    return x.to(torch.float32)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--joints", type=int, default=21, help="21 (H3.6M) or 24 (CMU); default 21")
    ap.add_argument("--hidden", type=int, default=256, help="GCN width (paper: 256)")
    ap.add_argument("--frames", type=int, default=25, help="t_in = t_out (paper: 25)")
    ap.add_argument("--n-chunks", type=int, default=6)
    ap.add_argument("--steps", type=int, default=2, help="Adam steps before saving")
    ap.add_argument("--batch", type=int, default=4)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="folder with reschunk and infer_example")
    ap.add_argument("--oracle", default=os.path.join(os.environ.get("RESCHUNK_SHARED", os.path.join(ROOT, "..", "shared")), "oracle"))
    ap.add_argument("--wrap", action="store_true",
                    help="save {'model_state_dict': {'module.' + name: ...}} (DataParallel checkpoint) instead of the plain state_dict")
    ap.add_argument("--keep", default="", help="keep the intermediate files in this folder")
    args = ap.parse_args()

    import torch
    sys.path.insert(0, args.oracle)
    import reschunk_oracle as orc

    torch.manual_seed(args.seed)
    cfg = orc.ResChunkConfig(num_joints=args.joints, t_in=args.frames, t_out=args.frames, gcn_hidden=args.hidden,
                             encoder_hidden=args.hidden, encoder_mlp_hidden=args.hidden, n_chunks=args.n_chunks,
                             cluster_backend="numpy")
    model = orc.ResChunkOracle(cfg)
    k = cfg.nodes
    opt = orc.make_optimizer(model)
    for step in range(args.steps):
        seq = smooth_inputs(torch, 8, k, 2 * args.frames, args.seed + 100 + step)
        orc.train_step(model, opt, seq[:, :, :args.frames].contiguous(), seq[:, :, args.frames:].contiguous())
    model.eval()
    x = smooth_inputs(torch, args.batch, k, args.frames, args.seed)
    with torch.no_grad():
        _, p32 = model(x)
        _, p64 = model.double()(x.double())
        model.float()
    p32 = p32.permute(0, 2, 1).contiguous()  # [B, T_out, K] -> [B, K, T_out]
    p64 = p64.permute(0, 2, 1).contiguous()

    work = args.keep or tempfile.mkdtemp(prefix="torch_to_blob_")
    os.makedirs(work, exist_ok=True)
    try:
        f = lambda name: os.path.join(work, name)
        sd = model.state_dict()
        if args.wrap:
            torch.save({"epoch": args.steps, "model_state_dict": {"module." + n: v for n, v in sd.items()}}, f("model.pt"))
        else:
            torch.save(sd, f("model.pt"))
        with open(f("model.cfg"), "w") as c:
            c.write(f"num_joints = {args.joints}\nt_in = {args.frames}\nt_out = {args.frames}\n"
                    f"hidden = {args.hidden}\nencoder_hidden = {args.hidden}\nencoder_mlp_hidden = {args.hidden}\n"
                    f"n_chunks = {args.n_chunks}\n")
        x.numpy().astype("<f4" if sys.byteorder == "little" else ">f4").tofile(f("x.f32"))

        bin_ = os.path.join(args.build, "reschunk")
        run([sys.executable, os.path.join(HERE, "state_dict_to_tns.py"), "--in", f("model.pt"), "--out", f("state.tns")])
        run([bin_, "import", "--tns", f("state.tns"), "--config", f("model.cfg"), "--out", f("model.ckpt")])
        run([bin_, "export", "--checkpoint", f("model.ckpt"), "--format", "blob", "--out", f("model.rcb")])
        run([bin_, "inspect", f("model.rcb")])
        run([os.path.join(args.build, "infer_example"), f("model.rcb"), f("x.f32"), f("y.f32"), str(args.batch)])

        import numpy as np
        y = np.fromfile(f("y.f32"), dtype=np.float32)
        if y.size != p32.numel():
            sys.exit(f"y.f32: {y.size} values, expected {p32.numel()}")
        y = torch.from_numpy(y.reshape(p32.shape))
        diff = (y.double() - p32.double()).abs().max().item()
        err = (p32.double() - p64).abs().max().item()
        tol = 20 * err + 1e-6 * p64.abs().max().item()
        print(f"pred_1 [{args.batch}, {k}, {args.frames}]: max|core - torch| = {diff:.3g}, "
              f"float32 rounding err = {err:.3g}, tolerance 20*err + 1e-6*max = {tol:.3g}, max|pred| = {p64.abs().max().item():.3g}")
        if not diff <= tol:
            sys.exit("FAIL: the core's prediction differs from the torch model's")
        print("PASS")
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
