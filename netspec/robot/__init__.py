"""The MuJoCo side: everything that imports mujoco, on top of the engine.

  scenes.py     a model folder's scene.xml, plus ramps and the ball (MjSpec)
  binding.py    the robot binding checked against the compiled model, as index arrays
  trial.py      one closed-loop trial: place, settle, warm up, loop
  switching.py  signal filters and behaviour switching rules (pure Python)
  record.py     the time series, columns by name
  metrics.py    what a trial measured
  video.py      offscreen video and the passive viewer
It sees compiled networks and `ir` records (never the language stage) and draws nothing.
"""
