# A generic trot for the test quadruped: one SO(2) oscillator, diagonal pairs in antiphase.
netspec: 1
name: quadruped_trot
rate_hz: 20
modules:
  cpg: {file: ../../../networks/modules/so2_cpg.yaml}
parameters:
  amp: 0.5
instances:
  - {id: CPG, module: cpg, parameters: {MI: 0.1}}
neurons:
  - {id: go, type: linear, role: input}
  - {id: LF_swing, type: linear, clip: [-1, 1], role: motor}
  - {id: LF_lift, type: linear, clip: [-1, 1], role: motor}
  - {id: RF_swing, type: linear, clip: [-1, 1], role: motor}
  - {id: RF_lift, type: linear, clip: [-1, 1], role: motor}
  - {id: LH_swing, type: linear, clip: [-1, 1], role: motor}
  - {id: LH_lift, type: linear, clip: [-1, 1], role: motor}
  - {id: RH_swing, type: linear, clip: [-1, 1], role: motor}
  - {id: RH_lift, type: linear, clip: [-1, 1], role: motor}
synapses:
  - {from: CPG.C1, to: LF_swing, weight: 1 * amp}
  - {from: CPG.C2, to: LF_lift, weight: 1 * amp}
  - {from: CPG.C1, to: RF_swing, weight: -1 * amp}
  - {from: CPG.C2, to: RF_lift, weight: -1 * amp}
  - {from: CPG.C1, to: LH_swing, weight: -1 * amp}
  - {from: CPG.C2, to: LH_lift, weight: -1 * amp}
  - {from: CPG.C1, to: RH_swing, weight: 1 * amp}
  - {from: CPG.C2, to: RH_lift, weight: 1 * amp}
behaviours:
  trot: {inputs: {go: 1}}
default_behaviour: trot
robot:
  model: .
  signals:
    pitch: {sensor: torso_xaxis, transform: pitch_deg}
  motors:
    LF_swing: {actuator: LF_swing, range_deg: [-30, 30]}
    LF_lift: {actuator: LF_lift, range_deg: [-40, 40]}
    RF_swing: {actuator: RF_swing, range_deg: [-30, 30]}
    RF_lift: {actuator: RF_lift, range_deg: [-40, 40]}
    LH_swing: {actuator: LH_swing, range_deg: [-30, 30]}
    LH_lift: {actuator: LH_lift, range_deg: [-40, 40]}
    RH_swing: {actuator: RH_swing, range_deg: [-30, 30]}
    RH_lift: {actuator: RH_lift, range_deg: [-40, 40]}
