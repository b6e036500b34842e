#!/usr/bin/env python3
"""Check that numpy reads what `reschunk` writes as .npz, and that it equals the tns export.

  /usr/bin/python3 data_tools/check_npz.py [--bin build/reschunk] [--bundle BUNDLE.tns]

Runs, in a temporary folder (docs/npz.md):

  reschunk import --tns BUNDLE --prefix after. --out m.ckpt
  reschunk export --checkpoint m.ckpt --out m.tns
  reschunk export --checkpoint m.ckpt --format npz --out m.npz
  reschunk crosscheck BUNDLE --out r.tns      and      --out r.npz

then loads each .npz with numpy.load alone (allow_pickle=False) and compares it with its tns
twin parsed here: the same names in the same order, dtypes float32 / int64, shapes, and every
value bit for bit (tns prints float32 with nine significant digits, an exact round trip). Also
checks that the archive's entries are stored (uncompressed) .npy version 1.0 files whose data
start on a 64-byte boundary. Exit status 0 on a pass, 1 on a mismatch.

Needs numpy (Debian python3-numpy); the project itself does not. The bundle defaults to
$RESCHUNK_SHARED/oracle/bundles/tiny.tns.
"""
import argparse
import os
import subprocess
import sys
import tempfile
import zipfile

import numpy as np


def read_tns(path):
    """The tns v1 text format (docs/tns.md) as an ordered list of (name, array)."""
    with open(path, encoding="ascii") as f:
        lines = f.read().split("\n")
    if lines[0].strip() != "tns 1":
        raise SystemExit(f"{path}: not a tns 1 file")
    tokens = []
    for line in lines[1:]:
        if not line.lstrip().startswith("#"):
            tokens.extend(line.split())
    out, i = [], 0
    while i < len(tokens):
        name, dtype, ndim = tokens[i], tokens[i + 1], int(tokens[i + 2])
        shape = tuple(int(d) for d in tokens[i + 3:i + 3 + ndim])
        i += 3 + ndim
        n = int(np.prod(shape, dtype=np.int64))
        values = tokens[i:i + n]
        i += n
        if dtype == "f32":
            arr = np.array([float(v) for v in values], dtype=np.float32)
        else:
            arr = np.array([int(v) for v in values], dtype=np.int64)
        out.append((name, arr.reshape(shape)))
    return out


def check_pair(npz_path, tns_path):
    problems = []
    with zipfile.ZipFile(npz_path) as z:
        for info in z.infolist():
            if info.compress_type != zipfile.ZIP_STORED:
                problems.append(f"{info.filename}: compressed (type {info.compress_type})")
            head = z.read(info.filename)[:10]
            if head[:8] != b"\x93NUMPY\x01\x00":
                problems.append(f"{info.filename}: not a version 1.0 .npy")
            elif (10 + int.from_bytes(head[8:10], "little")) % 64:
                problems.append(f"{info.filename}: data not 64-byte aligned")
        if z.testzip() is not None:
            problems.append("CRC-32 mismatch in " + z.testzip())
    want = read_tns(tns_path)
    with np.load(npz_path, allow_pickle=False) as got:
        names = list(got.files)
        if names != [n for n, _ in want]:
            problems.append(f"names differ: npz {names[:5]}... tns {[n for n, _ in want][:5]}...")
        for name, ref in want:
            if name not in got.files:
                continue
            arr = got[name]
            if arr.dtype != ref.dtype or arr.shape != ref.shape:
                problems.append(f"{name}: npz {arr.dtype} {arr.shape}, tns {ref.dtype} {ref.shape}")
            elif arr.tobytes() != ref.tobytes():
                bad = int(np.sum(arr.view(np.uint8) != ref.view(np.uint8)))
                problems.append(f"{name}: {bad} bytes differ from the tns values")
    for p in problems:
        print(f"{npz_path}: {p}", file=sys.stderr)
    print(f"{os.path.basename(npz_path)} vs {os.path.basename(tns_path)}: {len(want)} arrays, "
          f"{sum(a.size for _, a in want)} values, {'equal' if not problems else 'MISMATCH'}")
    return not problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    here = os.path.dirname(os.path.abspath(__file__))
    shared = os.environ.get("RESCHUNK_SHARED", os.path.join(here, "..", "..", "shared"))
    ap.add_argument("--bin", default=os.path.join(here, "..", "build", "reschunk"))
    ap.add_argument("--bundle", default=os.path.join(shared, "oracle", "bundles", "tiny.tns"))
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        def run(*a):
            subprocess.run([args.bin, *a], check=True, stdout=subprocess.DEVNULL)
        f = lambda n: os.path.join(tmp, n)
        run("import", "--tns", args.bundle, "--prefix", "after.", "--out", f("m.ckpt"))
        run("export", "--checkpoint", f("m.ckpt"), "--out", f("m.tns"))
        run("export", "--checkpoint", f("m.ckpt"), "--format", "npz", "--out", f("m.npz"))
        run("crosscheck", args.bundle, "--out", f("r.tns"))
        run("crosscheck", args.bundle, "--out", f("r.npz"))
        ok = check_pair(f("m.npz"), f("m.tns")) & check_pair(f("r.npz"), f("r.tns"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
