# The paper's Fig. 7: ball rolling success by slope, 10 trials of 180 s each, with the paper's
# contact pattern (hind and middle legs on the ball, front legs walking backward). Every trial
# starts on level ground in ball_rolling_flat; on a ramp the robot switches itself to
# ball_rolling_slope. The paper: 100 % success up to 15 deg, falling above, 10 % at 25 deg.
# Seeds perturb the start, the frictions, the ball's mass, the servos and the BS sensor.
netspec-experiment: 1
name: fig7_rolling
description: Ball rolling with the paper's contact pattern from level ground onto ramps of 0-30 deg, seeds 0-9, 180 s.
network: ../networks/dung_beetle.yaml
duration_s: 180
grid:
  behaviour: [ball_rolling_flat]
  scene: [ball_slope]
  slope_deg: [0, 5, 10, 15, 20, 25, 30]
  seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
report: [ball_displacement_m, ball_uphill_m, leg_on_ball_fraction.HL, leg_on_ball_fraction.HR, leg_on_ball_fraction.ML, leg_on_ball_fraction.MR, leg_on_ball_fraction.FL, leg_on_ball_fraction.FR, first_switch_s]
expect:
  - {metric: success, fraction_at_least: 1.0, where: {slope_deg: 0}, paper: "100 %"}
  - {metric: ball_displacement_m, min_at_least: 1.0, where: {slope_deg: 0}, paper: "rolled"}
  - {metric: leg_on_ball_fraction.HL, mean_at_least: 0.3, where: {slope_deg: 0}, paper: "hind legs roll the ball"}
  - {metric: leg_on_ball_fraction.HR, mean_at_least: 0.3, where: {slope_deg: 0}, paper: "hind legs roll the ball"}
  - {metric: leg_on_ball_fraction.ML, mean_at_least: 0.3, where: {slope_deg: 0}, paper: "middle legs roll the ball"}
  - {metric: leg_on_ball_fraction.MR, mean_at_least: 0.3, where: {slope_deg: 0}, paper: "middle legs roll the ball"}
  - {metric: leg_on_ball_fraction.FL, max_at_most: 0.05, paper: "front legs walk"}
  - {metric: leg_on_ball_fraction.FR, max_at_most: 0.05, paper: "front legs walk"}
  - {metric: success, fraction_at_least: 1.0, where: {slope_deg: 5}, paper: "100 %"}
  - {metric: success, fraction_at_least: 1.0, where: {slope_deg: 10}, paper: "100 %"}
  - {metric: success, fraction_at_least: 1.0, where: {slope_deg: 15}, paper: "100 %"}
