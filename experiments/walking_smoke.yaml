# A short walking battery: forward and backward, three seeds each, 15 s.
netspec-experiment: 1
name: walking_smoke
network: ../networks/dung_beetle.yaml
duration_s: 15
grid:
  behaviour: [forward_walking, backward_walking]
  scene: [flat]
  seed: [0, 1, 2]
expect:
  - {metric: success, fraction_at_least: 1.0, paper: "10/10 trials walk"}
  - {metric: distance_x_m, min_at_least: 0.1, where: {behaviour: forward_walking}}
  - {metric: distance_x_m, max_at_most: -0.1, where: {behaviour: backward_walking}}
  - {metric: lateral_deviation_max_m, max_at_most: 0.05, paper: "<= 0.005 m"}
