"""Read-only views of a loaded network or a run: render (graphviz), lint, diff, info, plots.

Nothing in the package imports them except `run.py` and `cli.py`.
"""
