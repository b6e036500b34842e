#!/usr/bin/env python3
"""PyTorch state_dict (saved by the authors' ResChunk code) -> tns v1 file for `reschunk import`.

A model trained elsewhere (e.g. on a GPU with the authors' train.py) enters this project as
    python3 data_tools/state_dict_to_tns.py --in model.pt --out state.tns
    build/reschunk import --tns state.tns --config model.cfg --out model.ckpt
    build/reschunk export --checkpoint model.ckpt --format blob --out model.rcb
(docs/inference.md, "A model trained elsewhere"). The names are the reference's state-dict
names (docs/parameters.md); `reschunk import` checks every name and shape against the
configuration, so a mismatch is reported there, naming the entry.

Accepted inputs: a file written by torch.save(model.state_dict(), path); a dict holding the
state dict under 'state_dict', 'model_state_dict' or 'model'; names prefixed 'module.'
(nn.DataParallel) are un-prefixed. A whole pickled nn.Module needs the authors' class to unpickle
and is not accepted: save its state_dict() instead. Tensors go to the CPU as float32 (floating
types) or int64 (integer types, e.g. num_batches_tracked). Needs torch; the project itself does
not depend on Python.
"""
import argparse
import math
import os
import sys
import tempfile


def load_state_dict(path):
    import torch
    obj = torch.load(path, map_location="cpu")
    if isinstance(obj, torch.nn.Module):
        sys.exit(f"{path}: holds a whole nn.Module; save model.state_dict() instead")
    if isinstance(obj, dict):
        for key in ("state_dict", "model_state_dict", "model"):
            if key in obj and isinstance(obj[key], dict):
                obj = obj[key]
                break
    if not isinstance(obj, dict) or not obj:
        sys.exit(f"{path}: expected a state_dict (a dict of tensors), found {type(obj).__name__}")
    out = {}
    for name, value in obj.items():
        if not isinstance(value, torch.Tensor):
            sys.exit(f"{path}: entry '{name}' is a {type(value).__name__}, not a tensor")
        if name.startswith("module."):
            name = name[len("module."):]
        if name in out:
            sys.exit(f"{path}: entry '{name}' appears twice (with and without 'module.')")
        out[name] = value.detach().cpu()
    return out


def fmt_f32(v):
    if math.isnan(v):
        return "nan"
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return "%.9g" % v  # nine significant digits: every float32 round-trips (docs/tns.md)


def format_tns(tensors, comments):
    import torch
    lines = ["tns 1"] + ["# " + c for c in comments]
    for name, t in tensors.items():
        if t.is_floating_point():
            dtype, vals = "f32", [fmt_f32(v) for v in t.to(torch.float32).reshape(-1).tolist()]
        elif t.dtype in (torch.int8, torch.int16, torch.int32, torch.int64, torch.uint8, torch.bool):
            dtype, vals = "i64", [str(int(v)) for v in t.to(torch.int64).reshape(-1).tolist()]
        else:
            sys.exit(f"entry '{name}': unsupported dtype {t.dtype}")
        lines.append(" ".join([name, dtype, str(t.dim())] + [str(d) for d in t.shape]))
        for i in range(0, len(vals), 8):
            lines.append(" ".join(vals[i:i + 8]))
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--in", dest="src", required=True, help="state_dict file written by torch.save")
    ap.add_argument("--out", required=True, help="tns file to write")
    args = ap.parse_args()
    tensors = load_state_dict(args.src)
    text = format_tns(tensors, [f"converted from {os.path.basename(args.src)} by data_tools/state_dict_to_tns.py"])
    # Atomic: a temporary file in the target folder, renamed into place.
    folder = os.path.dirname(os.path.abspath(args.out))
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=os.path.basename(args.out) + ".tmp")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, args.out)
    except BaseException:
        os.unlink(tmp)
        raise
    print(f"wrote {args.out}: {len(tensors)} state-dict entries")


if __name__ == "__main__":
    main()
