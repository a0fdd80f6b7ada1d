"""A generic H5MD 1.1 check of an archive, with h5py, against the specification's rules rather
than against our own reader (docs/trajectory-format.md). Usage: h5md_check.py ARCHIVE.h5
Exit 0 when every rule holds; otherwise one line per broken rule and exit 1.

Rules checked (H5MD 1.1, "H5MD format specification"):
  * /h5md: attribute version, integer, shape (2,), [1, 0] or [1, 1]; groups author (attribute
    name, a string) and creator (attributes name and version, strings);
  * /particles/<group>/box: attribute dimension, an integer scalar; attribute boundary, D strings
    each "periodic" or "none"; edges a time-dependent element of D x D matrices (a triclinic box)
    or a D vector;
  * every time-dependent element (a group with step and value): step integer, time (if present)
    floating point, both one-dimensional of the same length as value's first dimension, or
    step and time shared (a hard link) with another element;
  * particle elements (position, velocity, ...) have value shape (T, N, D) or (T, N), N the
    group's particle count; time-independent elements (datasets such as radius, mass, id) have N
    rows;
  * /observables: each entry a time-dependent element or a dataset;
  * the units module (/h5md/modules/units, attributes version and system): every `unit`
    attribute a string of unit factors separated by spaces, each a symbol with an optional
    non-zero integer power; and, with the module, each particle and observable value dataset of
    a dimensional quantity, and each time dataset, carrying one (EXPECTED_UNITS below: the
    quantities' dimensions, so that a wrong unit fails too).
"""
import re
import sys

import h5py
import numpy as np

problems = []

# The dimensions of what an archive stores, in the reduced units d, m, t (docs/trajectory-format.md).
EXPECTED_UNITS = {
    "particles/disks/position/value": "d", "particles/disks/position/time": "t",
    "particles/disks/velocity/value": "d t-1", "particles/disks/angular_velocity/value": "t-1",
    "particles/disks/radius": "d", "particles/disks/mass": "m", "particles/disks/box/edges/value": "d",
    "observables/pressure/value": "m t-2", "observables/stress/value": "m t-2",
    "observables/height/value": "d", "observables/kinetic_energy/value": "d2 m t-2",
    "contacts/normal_force": "d m t-2", "contacts/overlap": "d",
}
UNIT = re.compile(r"^[A-Za-z]+(-?[1-9][0-9]*)?( [A-Za-z]+(-?[1-9][0-9]*)?)*$")


def check_units(f):
    units = f.get("h5md/modules/units")
    if units is None:
        return
    require(is_string(units.attrs.get("system")) and "version" in units.attrs, "/h5md/modules/units: no system or version")

    def visit(name, item):
        unit = item.attrs.get("unit")
        if unit is not None:
            text = unit.decode() if isinstance(unit, bytes) else str(unit)
            require(UNIT.match(text) is not None, f"/{name}: unit {text!r} breaks the unit grammar")
    f.visititems(visit)
    for name, expected in EXPECTED_UNITS.items():
        if name in f:
            unit = f[name].attrs.get("unit")
            text = unit.decode() if isinstance(unit, bytes) else unit
            require(text == expected, f"/{name}: unit {text!r}, expected {expected!r}")


def require(condition, text):
    if not condition:
        problems.append(text)


def is_string(value):
    return isinstance(value, (str, bytes)) or (isinstance(value, np.ndarray) and value.dtype.kind in "SUO")


def check_element(name, g, rows=None, dimension=None):
    """A time-dependent element: step, (time), value."""
    require("step" in g and "value" in g, f"{name}: a time-dependent element needs step and value")
    if "step" not in g or "value" not in g:
        return
    step, value = g["step"], g["value"]
    require(step.dtype.kind in "iu" and step.ndim == 1, f"{name}/step: not a 1-D integer dataset ({step.dtype}, {step.shape})")
    require(value.shape[0] == step.shape[0], f"{name}: value has {value.shape[0]} entries, step {step.shape[0]}")
    if "time" in g:
        time = g["time"]
        require(time.dtype.kind == "f" and time.shape == step.shape, f"{name}/time: not a float dataset like step")
    if rows is not None and value.ndim >= 2:
        require(value.shape[1] == rows, f"{name}/value: {value.shape[1]} rows for {rows} particles")
    if dimension is not None and value.ndim == 3:
        require(value.shape[2] == dimension, f"{name}/value: {value.shape[2]} components in dimension {dimension}")


def main(path):
    with h5py.File(path, "r") as f:
        require("h5md" in f, "no /h5md group")
        if "h5md" in f:
            h = f["h5md"]
            version = h.attrs.get("version")
            require(version is not None and np.asarray(version).dtype.kind in "iu" and np.asarray(version).shape == (2,)
                    and list(np.asarray(version)) in ([1, 0], [1, 1]), f"/h5md version: {version!r}")
            require("author" in h and is_string(h["author"].attrs.get("name")), "/h5md/author: no string name")
            require("creator" in h and is_string(h["creator"].attrs.get("name")) and
                    is_string(h["creator"].attrs.get("version")), "/h5md/creator: no string name and version")
        require("particles" in f, "no /particles group")
        for group_name, group in f.get("particles", {}).items():
            where = f"/particles/{group_name}"
            box = group.get("box")
            require(box is not None, f"{where}: no box")
            dimension = None
            if box is not None:
                d = box.attrs.get("dimension")
                require(d is not None and np.ndim(d) == 0 and np.asarray(d).dtype.kind in "iu",
                        f"{where}/box dimension: not an integer scalar ({d!r}, shape {np.shape(d)})")
                dimension = int(d) if d is not None and np.ndim(d) == 0 else None
                boundary = box.attrs.get("boundary")
                require(boundary is not None and len(boundary) == dimension and
                        all((b.decode() if isinstance(b, bytes) else str(b)) in ("periodic", "none") for b in boundary),
                        f"{where}/box boundary: {boundary!r}")
                if "edges" in box and isinstance(box["edges"], h5py.Group):
                    check_element(f"{where}/box/edges", box["edges"])
                    shape = box["edges/value"].shape[1:]
                    require(shape in ((dimension, dimension), (dimension,)), f"{where}/box/edges: shape {shape}")
            rows = None
            if "position" in group:
                rows = group["position/value"].shape[1]
            for name, item in group.items():
                if name == "box":
                    continue
                if isinstance(item, h5py.Group):
                    check_element(f"{where}/{name}", item, rows, dimension)
                else:
                    require(rows is None or item.shape[0] == rows, f"{where}/{name}: {item.shape[0]} rows for {rows} particles")
        for name, item in f.get("observables", {}).items():
            if isinstance(item, h5py.Group):
                check_element(f"/observables/{name}", item)
        check_units(f)
        require("h5md/modules/units" in f, "/h5md/modules/units: the archive states no units")
    for p in problems:
        print("h5md:", p)
    print(f"h5md: {path}: {'follows' if not problems else 'breaks'} the H5MD 1.1 rules checked")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
