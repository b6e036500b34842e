#!/usr/bin/env python3
"""Independent reader of ResChunk weights blobs (docs/blob_format.md), standard library only.

    python3 data_tools/rcblob.py model.rcb            # validate, print config and tensor table
    python3 data_tools/rcblob.py model.rcb --tns out.tns   # the tensors under their state-dict names

Reads versions 1 and 2. A version-2 blob with the "BatchNorm folded" flag (bit 2) holds per layer
scale and shift instead of the four BatchNorm tensors; they are listed (and written to --tns) as
MODULE.scale / MODULE.shift, which are not state-dict names.

Written from the format document alone, as a check that the document is enough to read a blob;
exit status 2 with a message on any problem.
"""
import argparse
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


def tensor_name(n, layer, role, folded=False):
    gc = ["weight", "att", "bias"]
    bn = ["scale", "shift"] if folded else ["weight", "bias", "running_mean", "running_var"]
    is_bn = role >= 3
    if layer == 0:
        mod = "start_gcn.bn1d." if is_bn else "start_gcn.gcn."
    elif layer == 6 * n + 7:
        mod = "end_gcn_1.3.gcn."
    elif layer >= 1 + 6 * n:
        i = layer - 1 - 6 * n
        mod = "end_gcn_1.%d.%s%d." % (i // 2, "bn" if is_bn else "gc", i % 2 + 1)
    else:
        i = (layer - 1) % 6
        mod = "gc_block_%d.%d.%s%d." % ((layer - 1) // 6 + 1, i // 2, "bn" if is_bn else "gc", i % 2 + 1)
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
    if nodes != 3 * joints or sum(lengths) != t_out or count != roles * (6 * n + 7) + 3:
        fail("inconsistent header (nodes, chunk lengths or tensor count %d; expected %d)"
             % (count, roles * (6 * n + 7) + 3))
    cfg = dict(version=version, joints=joints, nodes=nodes, t_in=t_in, t_out=t_out, hidden=hidden,
               n_chunks=n, pono=bool(flags & 1), chunk_level=bool(flags & 2),
               batchnorm_folded=folded, bn_eps=bn_eps, pono_eps=pono_eps, chunk_lengths=lengths)
    tensors = []
    for i in range(count):
        layer, role, d0, d1, off = struct.unpack_from("<IIIIQ", data, dir_off + 24 * i)
        if i != roles * layer + role or off % 16 or off + 4 * d0 * d1 > total - 8:
            fail("bad directory entry %d" % i)
        vals = struct.unpack_from("<%df" % (d0 * d1), data, off)
        shape = [d0, d1] if role in (0, 1) else [d0]
        tensors.append((tensor_name(n, layer, role, folded), shape, vals))
    return cfg, tensors


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("blob")
    ap.add_argument("--tns", help="write the tensors to this tns file")
    args = ap.parse_args()
    with open(args.blob, "rb") as f:
        data = f.read()
    cfg, tensors = read_blob(data)
    print("config:", cfg)
    print("tensors:", len(tensors), "values:", sum(len(v) for _, _, v in tensors))
    for name, shape, _ in tensors:
        print("  %-36s %s" % (name, shape))
    if args.tns:
        with open(args.tns, "w") as f:
            f.write("tns 1\n# from %s by data_tools/rcblob.py\n" % args.blob)
            for name, shape, vals in tensors:
                f.write("%s f32 %d %s\n" % (name, len(shape), " ".join(map(str, shape))))
                for i in range(0, len(vals), 8):
                    f.write(" ".join("%.9g" % v for v in vals[i:i + 8]) + "\n")


if __name__ == "__main__":
    main()
