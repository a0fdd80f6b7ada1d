"""The one reader of a reduced campaign archive, the file that steps/reduce_campaign.py writes
and every figure and table is drawn from (layout: data/workflow/README.md):

  /runs/<name>         one run: attrs inertial_number, cohesion_number, the steady averages as
                       [mean, error], stiffness, law; groups correlation (R, F), persistence
                       (D, P), profile, clusters, tensile, voids with their fits and verdicts,
                       network (gs-analyze network: attrs mu, a_c .. a_l as [mean, error,
                       direction], mu_sff, error, contact fractions; stress_parts/<part>
                       attrs share_of_p, share_of_mu; normal_force_distribution,
                       mobilisation_distribution, angular, pair_correlation)
  /laws/eta<eta>       the dilatancy and friction laws of one eta (attrs)
  /snapshots/<name>    a few frames with their local solid fractions
"""
import h5py


class Reduced:
    """A reduced archive, open for reading; use as a context manager."""

    def __init__(self, path):
        self.path = path
        self.file = h5py.File(path, "r")

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.file.close()

    def runs(self):
        """Every run as (I, eta, group), in the archive's order."""
        return [(g.attrs["inertial_number"], g.attrs["cohesion_number"], g) for g in self.file["runs"].values()]

    def etas(self):
        return sorted({e for _, e, _ in self.runs()})

    def inertials(self):
        return sorted({i for i, _, _ in self.runs()})

    def laws(self):
        """The law groups, by increasing eta."""
        return sorted(self.file["laws"].values(), key=lambda g: g.attrs["cohesion_number"])

    def law(self, eta):
        """The law group of one eta, or None."""
        return self.file["laws"].get(f"eta{eta:g}")

    def snapshots(self):
        """The snapshot frames, by increasing eta."""
        return sorted(self.file["snapshots"].values(), key=lambda s: s.attrs["cohesion_number"])


def series(runs, inertial=None, eta=None):
    """The runs of one I (as (eta, group), by eta) or of one eta (as (I, group), by I)."""
    if inertial is not None:
        return sorted([(e, g) for i, e, g in runs if i == inertial], key=lambda t: t[0])
    return sorted([(i, g) for i, e, g in runs if e == eta], key=lambda t: t[0])
