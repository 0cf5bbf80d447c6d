# The paper's Fig. 7 with the earlier fork design (networks/overlays/fork.yaml): the ball pushed
# by the hind legs held still as a fork while front and middle legs walk backward. Not the
# paper's pattern; run on today's model to compare its curve with the paper pattern's
# (fig7_rolling). No expectations: it is the comparison, not a target.
netspec-experiment: 1
name: fig7_fork
description: The fork design (overlay) from level ground onto ramps of 0-30 deg, seeds 0-9, 180 s.
network: ../networks/dung_beetle.yaml
overlays: [../networks/overlays/fork.yaml]
duration_s: 180
grid:
  behaviour: [ball_rolling_flat]
  scene: [ball_slope]
  slope_deg: [0, 5, 10, 15, 20, 25, 30]
  seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
report: [ball_displacement_m, ball_uphill_m, leg_on_ball_fraction.HL, leg_on_ball_fraction.ML, leg_on_ball_fraction.FL, first_switch_s]
