"""Reads a granshear archive with h5py alone and checks it against expected values.

Usage: read_archive.py RUN.h5 EXPECTED.txt, where EXPECTED.txt holds the last frame's box
(L, delta, H), then N lines "x y r", then C lines "i j f_n" (written by test_archive).
Exits non-zero, naming the mismatch, if the documented layout does not hold.
"""
import sys

import h5py
import numpy as np

path, expected_path = sys.argv[1], sys.argv[2]
lines = [l.split() for l in open(expected_path)]
L, delta, H = map(float, lines[0])

with h5py.File(path, "r") as f:
    assert tuple(f["h5md"].attrs["version"]) == (1, 1), f["h5md"].attrs["version"]
    disks = f["particles/disks"]
    pos = disks["position/value"]
    frames, n, dim = pos.shape
    assert dim == 2, pos.shape
    edges = disks["box/edges/value"][-1]
    assert edges.shape == (2, 2), edges.shape
    assert np.array_equal(edges, [[L, 0.0], [delta, H]]), edges
    assert disks["box/edges/step"].shape == (frames,)
    radius = disks["radius"][:]
    assert radius.shape == (n,)
    xyr = np.array([[float(v) for v in l] for l in lines[1 : 1 + n]])
    assert np.array_equal(pos[-1], xyr[:, :2]), "positions differ"
    assert np.array_equal(radius, xyr[:, 2]), "radii differ"
    off = f["contacts/offset"][:]
    assert off.shape == (frames + 1,) and off[0] == 0, off
    pair = f["contacts/pair"][off[-2] : off[-1]]
    fn = f["contacts/normal_force"][off[-2] : off[-1]]
    ijf = np.array([[float(v) for v in l] for l in lines[1 + n :]]).reshape(-1, 3)
    assert pair.shape == (len(ijf), 2), pair.shape
    assert np.array_equal(pair, ijf[:, :2].astype(np.uint32)), "pairs differ"
    assert np.array_equal(fn, ijf[:, 2]), "normal forces differ"
    assert f["observables/stress/value"].shape[1:] == (2, 2)
    assert f["parameters"].attrs["seed"] in (b"42", "42")
print("h5py read", frames, "frames of", n, "grains")
