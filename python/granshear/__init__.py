"""granshear from Python: runs and analyses on numpy arrays, and the project's scripts.

    import granshear                      # with python/ on sys.path (PYTHONPATH=python)
    run = granshear.Run("run.h5")         # an archive or a stream, ours or imported
    frame = run.frame(0)                  # positions, radii, contacts ... as numpy arrays
    nu = granshear.RadicalTessellation().compute(frame).solid_fractions

The analyses are those gs-analyze runs (docs/python.md): RadicalTessellation,
TessellationStatistics, Correlation, ContactPersistence, Rheology and fit_laws, FlowProfile,
ContactClusters, VoidRegions, NetworkAnalysis, Motion, Fields, frame_observables, block_average (the error
bars), damping_ratio; Box holds the Lees-Edwards conventions. They live in the compiled module granshear._core, which ./setup.sh builds into
build/python/granshear/ (GRANSHEAR_BUILD names another build directory).

The scripts: the reader of reduced campaign archives (reduced.py), the pipeline steps of the
workflows (steps/) and the figure and table scripts (figures/); run a command as
/usr/bin/python3 python/granshear COMMAND [ARGS]; COMMAND --help tells its arguments.
"""
import importlib.machinery
import importlib.util
import os
import sys


def _load_core():
    """granshear._core from this package, else from the build directory."""
    try:
        from . import _core
        return _core
    except ImportError:
        pass
    here = os.path.dirname(os.path.abspath(__file__))
    build = os.environ.get("GRANSHEAR_BUILD", os.path.join(here, "..", "..", "build"))
    folder = os.path.join(build, "python", "granshear")
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        path = os.path.join(folder, "_core" + suffix)
        if os.path.exists(path):
            spec = importlib.util.spec_from_file_location(__name__ + "._core", path)
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)
            sys.modules[__name__ + "._core"] = module
            return module
    raise ImportError(f"granshear._core is not built: run ./setup.sh (looked in {os.path.normpath(folder)}; "
                      "GRANSHEAR_BUILD names another build directory)")


_core = _load_core()
from ._core import (Box, ContactClusters, ContactPersistence, Correlation, Fields, FlowProfile,  # noqa: E402
                    Frame, InputError, Motion, NetworkAnalysis, RadicalTessellation, Rheology, Run,
                    TessellationStatistics, VoidRegions, block_average, damping_ratio, fit_laws,
                    frame_observables)

__version__ = _core.__version__
__all__ = ["Box", "ContactClusters", "ContactPersistence", "Correlation", "Fields", "FlowProfile", "Frame",
           "InputError", "Motion", "NetworkAnalysis", "RadicalTessellation", "Rheology", "Run",
           "TessellationStatistics", "VoidRegions", "block_average", "damping_ratio", "fit_laws",
           "frame_observables"]
