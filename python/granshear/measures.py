"""Measures derived from stored curves, shared by the figure and table scripts."""
import numpy as np


def strain_to_one_over_e(d, p):
    """The strain D at which P(D) first falls below 1/e (the collisional first drop included),
    interpolating ln P linearly between lags; NaN if it never does in the stored range."""
    d, p = np.asarray(d, dtype=float), np.asarray(p, dtype=float)
    below = np.nonzero(p < np.exp(-1.0))[0]
    if len(below) == 0 or below[0] == 0:
        return np.nan
    k = below[0]
    return d[k - 1] + (-1.0 - np.log(p[k - 1])) * (d[k] - d[k - 1]) / (
        np.log(p[k]) - np.log(p[k - 1]))


def mean_persistence(d, p):
    """The integral of P over the stored lags (trapezoids): the mean persistence strain up to
    the largest lag."""
    d, p = np.asarray(d, dtype=float), np.asarray(p, dtype=float)
    return float(np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(d)))


# State of a run in the (I, eta) diagram (docs/structure.md): the flow profile's verdict first,
# then, for homogeneous flows, whether they are clustered.
CLUSTERED_CORRELATION_LENGTH = 1.0   # L_c / d above which the nu field is organised in clusters
CLUSTERED_PERCOLATION = 0.5          # or: mass fraction in lasting clusters that span the cell
STATES = ("homogeneous", "clustered", "localised", "fractured")


def run_state(group):
    """'homogeneous', 'clustered', 'localised' or 'fractured' for a run of a reduced archive."""
    state = str(group["profile"].attrs["state"])
    if state in ("localised", "fractured"):
        return state
    correlation = group["correlation"].attrs
    length = correlation["scale"] if correlation["holds"] else np.nan
    spanning = group["clusters"].attrs["percolating_mass_fraction"][0]
    if (np.isfinite(length) and length > CLUSTERED_CORRELATION_LENGTH) or spanning > CLUSTERED_PERCOLATION:
        return "clustered"
    return "homogeneous"
