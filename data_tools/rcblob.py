#!/usr/bin/env python3
"""Independent reader of ResChunk weights blobs (docs/blob_format.md), standard library only.

    python3 data_tools/rcblob.py model.rcb            # validate, print config and tensor table
    python3 data_tools/rcblob.py model.rcb --tns out.tns   # the tensors under their state-dict names

    python3 data_tools/rcblob.py model.rcb --fold folded.rcb   # version 1 -> version 2 (BatchNorm folded)

Reads versions 1 and 2. A version-2 blob with the "BatchNorm folded" flag (bit 2) holds per layer
scale and shift instead of the four BatchNorm tensors; they are listed (and written to --tns) as
MODULE.scale / MODULE.shift, which are not state-dict names.

Written from the format document alone, as a check that the document is enough to read a blob;
exit status 2 with a message on any problem.
"""
import argparse
import math
import os
import struct
import sys

MAGIC = b"RCBLOB\r\n"
M64 = (1 << 64) - 1


def checksum(data):
    n = len(data) // 4
    words = struct.unpack("<%dI" % n, data[:4 * n])
    a, b = [0] * 8, [0] * 8
    for i, w in enumerate(words):
        j = i & 7
        a[j] = (a[j] + w) & M64
        b[j] = (b[j] + a[j]) & M64
    h = 0xcbf29ce484222325
    for j in range(8):
        h = ((h ^ a[j]) * 0x100000001b3) & M64
        h = ((h ^ b[j]) * 0x100000001b3) & M64
    return h


def fail(msg):
    sys.exit("rcblob: " + msg)


def stack_blocks(count, n, roles):
    """GC blocks per stack S from the tensor count R (2S (n + 1) + 1) + 3, or None."""
    if count < 3 or (count - 3) % roles:
        return None
    hidden_layers = (count - 3) // roles
    if hidden_layers < 1 or (hidden_layers - 1) % (2 * (n + 1)):
        return None
    s = (hidden_layers - 1) // (2 * (n + 1))
    return s if 1 <= s <= 256 else None


def tensor_name(n, s, layer, role, folded=False):
    gc = ["weight", "att", "bias"]
    bn = ["scale", "shift"] if folded else ["weight", "bias", "running_mean", "running_var"]
    is_bn = role >= 3
    per_stack = 2 * s
    if layer == 0:
        mod = "start_gcn.bn1d." if is_bn else "start_gcn.gcn."
    elif layer == per_stack * (n + 1) + 1:
        mod = "end_gcn_1.%d.gcn." % s
    elif layer >= 1 + per_stack * n:
        i = layer - 1 - per_stack * n
        mod = "end_gcn_1.%d.%s%d." % (i // 2, "bn" if is_bn else "gc", i % 2 + 1)
    else:
        i = (layer - 1) % per_stack
        mod = "gc_block_%d.%d.%s%d." % ((layer - 1) // per_stack + 1, i // 2, "bn" if is_bn else "gc", i % 2 + 1)
    return mod + (bn[role - 3] if is_bn else gc[role])


def read_blob(data):
    if len(data) < 16 or data[:8] != MAGIC:
        fail("not a ResChunk weights blob")
    version, bom, total = struct.unpack_from("<IIQ", data, 8)
    if version not in (1, 2):
        fail("unsupported version %d (this reader knows 1 and 2)" % version)
    if bom != 0x0A0B0C0D:
        fail("bad byte-order mark")
    if total > len(data) or total < 88 or total % 8:
        fail("truncated or bad size (header says %d, file has %d)" % (total, len(data)))
    (stored,) = struct.unpack_from("<Q", data, total - 8)
    if checksum(data[:total - 8]) != stored:
        fail("checksum mismatch")
    joints, nodes, t_in, t_out, hidden, n, flags, count = struct.unpack_from("<8I", data, 24)
    bn_eps, pono_eps = struct.unpack_from("<dd", data, 56)
    dir_off, data_off = struct.unpack_from("<II", data, 72)
    if flags & ~(7 if version == 2 else 3):
        fail("flags 0x%x not allowed in a version-%d blob (bit 2, BatchNorm folded, needs version 2)"
             % (flags, version))
    folded = bool(flags & 4)
    roles = 5 if folded else 7
    if n < 1 or n > t_out:
        fail("inconsistent header: %d chunks for t_out %d" % (n, t_out))
    lengths = list(struct.unpack_from("<%dI" % n, data, 80))
    s = stack_blocks(count, n, roles)
    if nodes != 3 * joints or sum(lengths) != t_out or s is None:
        fail("inconsistent header (nodes, chunk lengths or tensor count %d: not %d (2S (n + 1) + 1) + 3"
             " for n = %d and S GC blocks per stack in 1..256)" % (count, roles, n))
    cfg = dict(version=version, joints=joints, nodes=nodes, t_in=t_in, t_out=t_out, hidden=hidden,
               n_chunks=n, stack_blocks=s, pono=bool(flags & 1), chunk_level=bool(flags & 2),
               batchnorm_folded=folded, bn_eps=bn_eps, pono_eps=pono_eps, chunk_lengths=lengths)
    tensors = []
    for i in range(count):
        layer, role, d0, d1, off = struct.unpack_from("<IIIIQ", data, dir_off + 24 * i)
        if i != roles * layer + role or off % 16 or off + 4 * d0 * d1 > total - 8:
            fail("bad directory entry %d" % i)
        vals = struct.unpack_from("<%df" % (d0 * d1), data, off)
        shape = [d0, d1] if role in (0, 1) else [d0]
        tensors.append((tensor_name(n, s, layer, role, folded), shape, vals))
    return cfg, tensors


def fold_blob(data, cfg, tensors):
    """The version-2 blob of a version-1 blob: per normalised layer, scale = weight /
    sqrt(running_var + eps) and shift = bias - running_mean * scale in double, each rounded once
    to float32 (docs/blob_format.md); layout, offsets and checksum as the format fixes them."""
    if cfg["batchnorm_folded"]:
        fail("the blob is already folded")
    n = cfg["n_chunks"]
    layers = 2 * cfg["stack_blocks"] * (n + 1) + 2
    eps = cfg["bn_eps"]
    f32 = lambda v: struct.unpack("<f", struct.pack("<f", v))[0]
    out_tensors = []   # (layer, role, d0, d1, values)
    i = 0
    for layer in range(layers):
        roles = 3 if layer == layers - 1 else 7
        group = tensors[i:i + roles]
        i += roles
        for role in range(3):
            name, shape, vals = group[role]
            out_tensors.append((layer, role, shape[0], shape[1] if len(shape) > 1 else 1, vals))
        if roles == 7:
            w, b, m, v = (group[r][2] for r in range(3, 7))
            scale, shift = [], []
            for c in range(len(w)):
                denom = v[c] + eps
                if not denom > 0:
                    fail("running_var + eps <= 0 in layer %d channel %d: cannot fold" % (layer, c))
                sc = w[c] / math.sqrt(denom)
                scale.append(f32(sc))
                shift.append(f32(b[c] - m[c] * sc))
            out_tensors.append((layer, 3, len(w), 1, scale))
            out_tensors.append((layer, 4, len(w), 1, shift))
    a16 = lambda x: (x + 15) // 16 * 16
    dir_off = a16(80 + 4 * n)
    data_off = a16(dir_off + 24 * len(out_tensors))
    offsets, at = [], data_off
    for _, _, d0, d1, _ in out_tensors:
        offsets.append(at)
        at = a16(at + 4 * d0 * d1)
    total = at + 8
    blob = bytearray(total)
    blob[:80 + 4 * n] = data[:80 + 4 * n]
    struct.pack_into("<I", blob, 8, 2)                                  # version
    struct.pack_into("<Q", blob, 16, total)
    struct.pack_into("<I", blob, 48, struct.unpack_from("<I", data, 48)[0] | 4)   # BatchNorm folded
    struct.pack_into("<I", blob, 52, len(out_tensors))
    struct.pack_into("<II", blob, 72, dir_off, data_off)
    for k, ((layer, role, d0, d1, vals), off) in enumerate(zip(out_tensors, offsets)):
        struct.pack_into("<IIIIQ", blob, dir_off + 24 * k, layer, role, d0, d1, off)
        struct.pack_into("<%df" % len(vals), blob, off, *vals)
    struct.pack_into("<Q", blob, total - 8, checksum(bytes(blob[:total - 8])))
    return bytes(blob)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("blob")
    ap.add_argument("--tns", help="write the tensors to this tns file")
    ap.add_argument("--fold", help="write the version-2 blob (BatchNorm folded) of a version-1 blob to this file")
    args = ap.parse_args()
    with open(args.blob, "rb") as f:
        data = f.read()
    cfg, tensors = read_blob(data)
    print("config:", cfg)
    print("tensors:", len(tensors), "values:", sum(len(v) for _, _, v in tensors))
    for name, shape, _ in tensors:
        print("  %-36s %s" % (name, shape))
    if args.fold:
        folded = fold_blob(data, cfg, tensors)
        read_blob(folded)   # the result must read back
        with open(args.fold + ".tmp", "wb") as f:
            f.write(folded)
        os.replace(args.fold + ".tmp", args.fold)
        print("wrote", args.fold, len(folded), "bytes (version 2, BatchNorm folded)")
    if args.tns:
        with open(args.tns, "w") as f:
            f.write("tns 1\n# from %s by data_tools/rcblob.py\n" % args.blob)
            for name, shape, vals in tensors:
                f.write("%s f32 %d %s\n" % (name, len(shape), " ".join(map(str, shape))))
                for i in range(0, len(vals), 8):
                    f.write(" ".join("%.9g" % v for v in vals[i:i + 8]) + "\n")


if __name__ == "__main__":
    main()
