"""Worked example (docs/python.md): read a run, tessellate one frame, draw its grains coloured by
their local solid fraction nu_i, and print the mean nu_i against the cell's solid fraction.

    PYTHONPATH=python /usr/bin/python3 python/examples/local_solid_fraction.py demo/run.h5 nu.png
"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

import granshear  # noqa: E402


def main(path, picture):
    run = granshear.Run(path)
    frame = run.frame(run.frame_count - 1)  # the last frame of an archive
    nu = granshear.RadicalTessellation().compute(frame).solid_fractions
    cell = np.sum(np.pi * frame.radius ** 2) / frame.box.area
    print(f"{run.source}: strain {frame.strain:.2f}, {len(frame)} grains, "
          f"mean nu_i {nu.mean():.4f}, cell nu {cell:.4f}, nu_i from {nu.min():.3f} to {nu.max():.3f}")

    # Grains in the parallelogram the Lees-Edwards cell spans, as LAMMPS and OVITO draw it.
    position = frame.box.in_parallelogram(frame.position)
    grains = PatchCollection([Circle(p, r) for p, r in zip(position, frame.radius)], cmap="viridis")
    grains.set_array(nu)
    grains.set_clim(0.5, 0.95)
    figure, axes = plt.subplots(figsize=(6, 6))
    axes.add_collection(grains)
    box = frame.box
    corners = np.array([[0, 0], [box.length, 0], [box.length + box.offset, box.height], [box.offset, box.height], [0, 0]])
    axes.plot(corners[:, 0], corners[:, 1], color="0.3", lw=0.8)
    axes.set_xlim(min(0, box.offset) - 1, box.length + max(0, box.offset) + 1)
    axes.set_ylim(-1, box.height + 1)
    axes.set_aspect("equal")
    axes.set_xlabel("x / d")
    axes.set_ylabel("y / d")
    eta = run.cohesion_number
    axes.set_title(f"local solid fraction, I = {run.inertial_number:g}, eta = {eta:g}, strain {frame.strain:.1f}")
    figure.colorbar(grains, ax=axes, shrink=0.8, label=r"$\nu_i$")
    figure.savefig(picture, dpi=120, bbox_inches="tight")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: local_solid_fraction.py RUN PICTURE.png")
    main(sys.argv[1], sys.argv[2])
