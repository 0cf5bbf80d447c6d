# Ablation of the paper's slope mode: the trials of fig7_rolling on ramps of 15 deg and steeper,
# same seeds, with the switches disabled (netspec run --no-switches): the level mode
# (ball_rolling_flat, input I3) throughout. docs/experiments.md sets its curve beside
# fig7_rolling's: the slope mode must beat it by success rate or by 1.2x the mean ball_uphill_m.
netspec-experiment: 1
name: fig7_level_mode
description: Ablation, the level mode throughout (no switch) on ramps of 15-30 deg, seeds 0-9, 180 s.
network: ../networks/dung_beetle.yaml
duration_s: 180
switches: false
grid:
  behaviour: [ball_rolling_flat]
  scene: [ball_slope]
  slope_deg: [15, 20, 25, 30]
  seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
report: [ball_uphill_m, ball_displacement_m, time_to_uphill_0_5_m_s, switch_count]
expect:
  - {metric: switch_count, max_at_most: 0, paper: "switches disabled"}
