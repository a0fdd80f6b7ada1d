"""Dispatches  granshear COMMAND [ARGS]  to the command's main(argv)."""
import importlib
import os
import signal
import sys

if __package__ in (None, ""):  # run as a directory: make the package importable
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

COMMANDS = {
    # figures and tables, from reduced archives and scans
    "paper": ("granshear.figures.paper", "Figs. 1-6 of the paper from a reduced campaign archive"),
    "transition": ("granshear.figures.transition", "where the cohesive transition lies; Fig. 7"),
    "network": ("granshear.figures.network", "where mu* comes from: the contact network; Figs. 8 and 9"),
    "validation-table": ("granshear.figures.validation_table", "the tables of docs/validation.md"),
    "accuracy": ("granshear.figures.accuracy", "the charts and tables of docs/accuracy.md"),
    # pipeline steps of the workflows
    "merge": ("granshear.steps.merge_analysis", "merge one run's analysis reports into one JSON"),
    "reduce": ("granshear.steps.reduce_campaign", "reduce a campaign's runs and reports to reduced.h5"),
    "reduce-motion": ("granshear.steps.reduce_motion", "reduce a campaign's motion reports to motion.h5"),
    "motion": ("granshear.figures.motion", "diffusion and D2min of the campaign; the figures of docs/motion.md"),
    "scan-point": ("granshear.steps.scan_point", "one point of the accuracy scans"),
    "correlation-scan": ("granshear.steps.correlation_scan", "the correlation-length accuracy scan"),
    "margin-scan": ("granshear.steps.margin_scan", "the tessellation margin scan"),
    "seed-check": ("granshear.steps.seed_check", "compare two seeds of a campaign run by run"),
    "engines": ("granshear.steps.engines", "the two-engine table of docs/validation.md"),
    "lammps-scene": ("granshear.steps.lammps_scene", "gs-sim's scene as LAMMPS input, from a gs-sim frame"),
}


def main(argv):
    if len(argv) < 1 or argv[0] in ("-h", "--help") or argv[0] not in COMMANDS:
        print("usage: granshear COMMAND [ARGS]   (COMMAND --help for its arguments)\n")
        for name, (_, text) in COMMANDS.items():
            print(f"  {name:18s} {text}")
        return 0 if argv[:1] in (["-h"], ["--help"]) else 2
    # A reader that went away (| head) ends the output quietly, as for any Unix filter.
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)
    module = importlib.import_module(COMMANDS[argv[0]][0])
    return module.main(argv[1:]) or 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
