# The fork design of netspec 0.x (shared/reference/feasibility-slope.md): the ball rolled
# by walking backward on the front and middle legs and pushing it with the hind legs held
# straight back as a still two-tine fork. Not the paper's pattern; kept to compare against it:
#   netspec run dung_beetle --overlay networks/overlays/fork.yaml --behaviour ball_rolling_flat \
#     --scene ball_slope --slope-deg 10 --duration 180
# Values as shipped before the paper-pattern redesign (tuned on the old box-and-stick model).
netspec: 1
overlay_of: dung_beetle
parameters:
  w_FT_front: 0.0
  w_FT_middle: 0.0
  w_FT_hind: 0.0
  b_roll_BC_front: 0.038
  b_roll_BC_middle: 0.415
  b_roll_BC_hind: -0.294
  b_roll_CF_front: -0.429
  b_roll_CF_middle: -0.119
  b_roll_CF_hind: -0.044
  b_roll_FT_front: 0.173
  b_roll_FT_middle: 0.548
  b_roll_FT_hind: 0.352
  g_roll_BC_front: -0.72
  g_roll_BC_middle: -0.8
  g_roll_BC_hind: 0.0
  g_roll_CF_front: 0.45
  g_roll_CF_middle: 0.38
  g_roll_CF_hind: 0.0
  g_slope_BC_front: -0.72
  g_slope_BC_middle: -0.58
  g_slope_BC_hind: 0.0
  g_slope_CF_front: 0.45
  g_slope_CF_middle: 0.38
  g_slope_CF_hind: 0.0
  bs_threshold: -1.5
