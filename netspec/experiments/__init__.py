"""Experiments as data: a grid of closed-loop trials, run on a process pool, resumable.

  spec.py     the experiment file (YAML, located errors, its JSON Schema)
  store.py    DIR/trials.jsonl (appended one finished trial at a time) and DIR/experiment.json
  runner.py   the trial list, the worker task, the pool, resume
  summary.py  per grid cell: n, success, mean/min/max of each metric; the expectations
"""
