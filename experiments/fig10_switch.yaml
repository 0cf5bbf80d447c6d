# The paper's Fig. 10: rolling the ball from level ground onto a 15 deg slope, the body
# inclination BS switching level rolling (I3) to slope rolling (I4). The paper gives no
# numbers for the switch; it switches on the slope, and not on level ground (slope 0).
netspec-experiment: 1
name: fig10_switch
description: The level -> slope switch, 15 deg ramp and level ground, seeds 0-9, 60 s.
network: ../networks/dung_beetle.yaml
duration_s: 60
grid:
  behaviour: [ball_rolling_flat]
  scene: [ball_slope]
  slope_deg: [0, 15]
  seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
report: [first_switch_s, switch_count, ball_uphill_m, ball_displacement_m]
expect:
  - {metric: switch_count, min_at_least: 1, where: {slope_deg: 15}, paper: "switches on the slope"}
  - {metric: switch_count, max_at_most: 0, where: {slope_deg: 0}, paper: "no switch on level ground"}
