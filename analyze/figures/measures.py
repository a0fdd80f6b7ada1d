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
