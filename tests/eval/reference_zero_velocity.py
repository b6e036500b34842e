#!/usr/bin/env python3
"""Independent numpy transcription of the zero-velocity evaluation (docs/protocols.md §3a, 3b, 4, 6).

Prints the golden values used by tests/eval/evaluator_test.cpp:
    python3 tests/eval/reference_zero_velocity.py DATA_DIR   (DATA_DIR holds h36m/ and cmu/)
Written from the spec text only; it shares no code with the C++ evaluator.
"""
import sys
import numpy as np

EPS = np.finfo(np.float32).eps


def randint_draws(seed, bounds):
    rs = np.random.RandomState(seed)
    return [int(rs.randint(lo, hi)) for lo, hi in bounds]


def expmap2rotmat(r):
    theta = np.linalg.norm(r)
    k = r / (theta + EPS)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(theta) * K + (1 - np.cos(theta)) * K @ K


def rotmat2euler(R):
    if R[0, 2] == 1 or R[0, 2] == -1:
        e3 = 0.0
        dlta = np.arctan2(R[0, 1], R[0, 2])
        if R[0, 2] == -1:
            e2, e1 = np.pi / 2, e3 + dlta
        else:
            e2, e1 = -np.pi / 2, -e3 + dlta
    else:
        e2 = -np.arcsin(R[0, 2])
        e1 = np.arctan2(R[1, 2] / np.cos(e2), R[2, 2] / np.cos(e2))
        e3 = np.arctan2(R[0, 1] / np.cos(e2), R[0, 0] / np.cos(e2))
    return np.array([e1, e2, e3])


def to_euler(frames):
    out = np.zeros_like(frames)
    for f in range(frames.shape[0]):
        for d in range(3, frames.shape[1], 3):
            out[f, d:d + 3] = rotmat2euler(expmap2rotmat(frames[f, d:d + 3]))
    out[:, 0:6] = 0
    return out


H36M_PARENTS = [-1, 0, 1, 2, 3, 4, 0, 6, 7, 8, 9, 0, 11, 12, 13, 14, 12, 16, 17, 18, 19, 20, 19, 22, 12, 24, 25,
                26, 27, 28, 27, 30]
H36M_OFFSETS = np.array([[0, 0, 0], [-132.948591, 0, 0], [0, -442.894612, 0], [0, -454.206447, 0],
                         [0, 0, 162.767078], [0, 0, 74.999437], [132.948826, 0, 0], [0, -442.894413, 0],
                         [0, -454.206590, 0], [0, 0, 162.767426], [0, 0, 74.999948], [0, 0.1, 0],
                         [0, 233.383263, 0], [0, 257.077681, 0], [0, 121.134938, 0], [0, 115.002227, 0],
                         [0, 257.077681, 0], [0, 151.034226, 0], [0, 278.882773, 0], [0, 251.733451, 0],
                         [0, 0, 0], [0, 0, 99.999627], [0, 100.000188, 0], [0, 0, 0], [0, 257.077681, 0],
                         [0, 151.031437, 0], [0, 278.892924, 0], [0, 251.728680, 0], [0, 0, 0],
                         [0, 0, 99.999888], [0, 137.499922, 0], [0, 0, 0]])


def fk(frame, parents, offsets):
    rot = frame[3:].reshape(-1, 3).copy()
    rot[0] = 0
    pos = [None] * len(parents)
    glob = [None] * len(parents)
    for j, p in enumerate(parents):
        R = expmap2rotmat(rot[j])
        if p < 0:
            pos[j], glob[j] = offsets[j].copy(), R
        else:
            pos[j] = offsets[j] @ glob[p] + pos[p]
            glob[j] = R @ glob[p]
    return np.array(pos)


def load(path, step):
    return np.loadtxt(path, delimiter=',')[::step]


def h36m_srnn8(data, action):
    s1, s2 = load(f"{data}/h36m/S5/{action}_1.txt", 2), load(f"{data}/h36m/S5/{action}_2.txt", 2)
    seqs = [s1, s2]
    starts = randint_draws(1234567890, [(16, len(seqs[i % 2]) - 150) for i in range(8)])
    euler, mpjpe = np.zeros(25), np.zeros(25)
    for i, s in enumerate(starts):
        x = seqs[i % 2]
        last = x[s + 49]
        gt = x[s + 50:s + 150]
        ge = to_euler(gt)
        pe = to_euler(np.tile(last, (25, 1)))
        mask = np.std(ge, axis=0) > 1e-4
        euler += np.sqrt(np.sum((ge[:25, mask] - pe[:, mask]) ** 2, axis=1))
        pl = fk(last, H36M_PARENTS, H36M_OFFSETS)
        for k in range(25):
            mpjpe[k] += np.mean(np.linalg.norm(fk(gt[k], H36M_PARENTS, H36M_OFFSETS) - pl, axis=1))
    return starts, euler / 8, mpjpe / 8


def cmu_srnn8_euler(data, action):
    x = load(f"{data}/cmu/test/{action}/{action}_1.txt", 2)
    starts = randint_draws(1234567890, [(0, len(x) - 75)] * 8)
    err = np.zeros(25)
    for s in starts:
        we = to_euler(x[s:s + 75])
        mask = np.std(we, axis=0) > 1e-4
        pe = to_euler(np.tile(x[s + 49], (25, 1)))
        err += np.sqrt(np.sum((we[50:, mask] - pe[:, mask]) ** 2, axis=1))
    return len(x), starts, err / 8


H36M_MAJOR = [0, 1, 2, 3, 4, 6, 7, 8, 9, 11, 12, 13, 14, 16, 17, 18, 19, 24, 25, 26, 27]


def ref_aa(data, action):
    # Raw-expmap shortcut of docs/protocols.md §6.5 (valid here: no rotation vector has norm > pi).
    total, count = np.zeros(25), 0
    joints = [j for j in H36M_MAJOR if j != 0]
    for sub in (1, 2):
        x = load(f"{data}/h36m/S5/{action}_{sub}.txt", 1)[:, 3:].reshape(-1, 32, 3)[:, joints]
        n = len(x)
        records = [0] + list(range(0, n - 149))  # whole sequence (= window 0) + every window
        for w in records:
            gt = x[w + 50:w + 100:2]
            pred = x[w + 48]
            total += np.linalg.norm(gt - pred[None], axis=2).sum(axis=1) / 32.0
            count += 1
    return count, total / count


if __name__ == "__main__":
    data = sys.argv[1]
    np.set_printoptions(precision=17)
    for action in ("walking", "eating"):
        starts, e, m = h36m_srnn8(data, action)
        print(action, "starts", starts)
        print(action, "euler k=1,3,7,9,13,24", repr(e[[1, 3, 7, 9, 13, 24]]))
        print(action, "mpjpe k=1,3,7,9,13,24", repr(m[[1, 3, 7, 9, 13, 24]]))
    T, starts, e = cmu_srnn8_euler(data, "basketball")
    print("cmu basketball T", T, "starts", starts)
    print("cmu basketball euler k=1,3,7,9,13,24", repr(e[[1, 3, 7, 9, 13, 24]]))
    count, v = ref_aa(data, "walking")
    print("ref_aa walking records", count, "k=0,1,3,7,9,13,24", repr(v[[0, 1, 3, 7, 9, 13, 24]]))
