"""granshear's Python side: the reader of reduced campaign archives (reduced.py), the pipeline
steps of the workflows (steps/) and the figure and table scripts (figures/).

Run a command as  /usr/bin/python3 python/granshear COMMAND [ARGS]  (or, with python/ on
PYTHONPATH,  python3 -m granshear COMMAND [ARGS]); COMMAND --help tells its arguments.
"""
