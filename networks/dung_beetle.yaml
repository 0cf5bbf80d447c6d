# yaml-language-server: $schema=netspec.schema.json
# The complete modular neural controller of the dung beetle-like robot
# (Leung, Billeschou & Manoonpong, ALIFE 2018, Fig. 2(a)): 1 CPG, 4 PCPG, 12 VRN, 4 input
# neurons I1-I4 (one per behaviour, Table 1), 6 hidden neurons H1-H6 and 18 motor neurons
# (legs 0-5 x BC, CF, FT).
#
# Tags on numbers: [PAPER] stated in the paper; [SRC] from the lab's public code (the modules);
# [INFERRED] a reading of Fig. 2 that no source confirms; [STAND-IN] not public (the paper's
# Fig. 2 numbers are not), a proposal from shared/reference/controller.md section 4, to be tuned
# with the robot. Legs: 0 FL, 1 ML, 2 HL, 3 FR, 4 MR, 5 HR [PAPER].
#
# Wiring [INFERRED, controller.md 4.2]: tripod A = {FL, MR, HL} takes PCPG1 (+C1) for BC and
# PCPG3 (+C2) for CF; tripod B = {FR, ML, HR} takes PCPG2 (-C1) and PCPG4 (-C2). One VRN per
# leg and joint group (BC or CF); each hidden neuron is the gain of one leg pair and joint group:
# H1-H3 = BC front/middle/hind, H4-H6 = CF (and FT) front/middle/hind.
# Motor neuron = w * VRN output + joint bias of the active behaviour (through I1-I4), clipped to
# [-1, 1]; the robot binding maps [-1, 1] onto each joint's [min, max].
netspec: 1
name: dung_beetle
description: Modular neural controller for walking and ball rolling (ALIFE 2018, Fig. 2).
rate_hz: 15          # [PAPER] all neurons update at 15 Hz

modules:
  so2_cpg: {file: modules/so2_cpg.yaml}
  pcpg: {file: modules/pcpg.yaml}
  vrn: {file: modules/vrn.yaml}

parameters:
  MI: 0.03            # [PAPER] CPG modulatory input
  pcpg_threshold: 0.85  # [SRC] lab default
  w_pcpg_vrn: 1.75    # [SRC] PCPG -> VRN input x
  w_h_vrn: 1.0        # [LINEAGE] H -> VRN input y
  # motor weights (VRN -> motor) [STAND-IN]. FT takes the CF VRN (Fig. 2's wiring), so the FT
  # stroke that rolls the ball (hind CF and FT in phase) also moves FT in walking: the paper's
  # "all FT joints remain non-active" in walking does not hold here (feasibility-paper-pattern.md)
  w_BC: 1.0
  w_CF: 1.0
  w_FT_front: 0.970895
  w_FT_middle: 0.357383
  w_FT_hind: 1.13036
  # deg [STAND-IN], tuned with the level-mode gains below (docs/experiments.md, "Tuning"): above
  # the level-ground BS of that mode (up to ~6 deg with noise), crossed ~35 s into a 15 deg
  # trial, as the ball starts up the ramp foot and lifts the legs that lie on it
  bs_threshold: 7.66497
  # joint biases per behaviour, as normalised motor values in [-1, 1] [STAND-IN]:
  # beta = 2 (angle - min) / (max - min) - 1 for the joint's binding range.
  # walking (I1, I2): tuned with netspec tune for this morphology (docs/experiments.md)
  b_walk_BC_front: -0.540137
  b_walk_BC_middle: 0.441295
  b_walk_BC_hind: 0.49669
  b_walk_CF_front: -0.390831
  b_walk_CF_middle: 0.31547
  b_walk_CF_hind: -0.28694
  b_walk_FT_front: 0.771036
  b_walk_FT_middle: 0.604222
  b_walk_FT_hind: 0.650895
  # ball rolling (I3, I4): the paper's contact pattern, feasibility-paper-pattern.md's posture
  # (design C): the front legs walk backward (front BC/CF/FT -0.4/4.9/30.5 deg), the middle
  # legs point back round the ball's sides (-81.3/94.7/110.9), the hind legs straight back
  # with the femur raised onto its top (-88.4/86.5/86.3). The earlier fork design is
  # networks/overlays/fork.yaml.
  b_roll_BC_front: -0.564607
  b_roll_BC_middle: -0.443481
  b_roll_BC_hind: -0.275103
  b_roll_CF_front: -0.617478
  b_roll_CF_middle: 0.638974
  b_roll_CF_hind: 0.520666
  b_roll_FT_front: -0.592931
  b_roll_FT_middle: 0.478457
  b_roll_FT_hind: 0.150857
  # hidden-neuron gains per behaviour [STAND-IN], one per leg pair and joint group; the VRN
  # turns a gain H into a swing of v(H) * half the joint range (v(1) = 0.60, v(0.5) = 0.41).
  # walking: forward; backward walking negates the BC gains only [PAPER: BC reverses]
  g_walk_BC_front: 0.843829
  g_walk_BC_middle: 0.225843
  g_walk_BC_hind: -0.69078
  g_walk_CF_front: 0.70102
  g_walk_CF_middle: 0.656606
  g_walk_CF_hind: 0.109859
  # ball rolling, level ground (I3): netspec tune --objective paper_rolling from design C's
  # level mode, with the threshold above, on level ground and 15 deg (docs/experiments.md)
  g_roll_BC_front: -0.966237
  g_roll_BC_middle: 0.234752
  g_roll_BC_hind: -0.440943
  g_roll_CF_front: 0.577808
  g_roll_CF_middle: 0.31585
  g_roll_CF_hind: -0.836723
  # ball rolling, slope (I4): netspec tune --objective paper_rolling on 15 deg, with the level
  # mode and threshold above (docs/experiments.md, "Tuning")
  g_slope_BC_front: -0.752829
  g_slope_BC_middle: 0.444341
  g_slope_BC_hind: -0.0272961
  g_slope_CF_front: 0.697692
  g_slope_CF_middle: 0.511042
  g_slope_CF_hind: -0.24131

neurons:
  # input neurons: linear buffers [PAPER], set by the behaviours below
  - {id: I1, type: linear, role: input, doc: "forward walking"}
  - {id: I2, type: linear, role: input, doc: "backward walking"}
  - {id: I3, type: linear, role: input, doc: "ball rolling, level ground"}
  - {id: I4, type: linear, role: input, doc: "ball rolling, slope"}
  # hidden neurons: linear [PAPER]; one gain per leg pair and joint group [INFERRED]
  - {id: H1, type: linear, role: hidden, doc: "BC gain, front legs"}
  - {id: H2, type: linear, role: hidden, doc: "BC gain, middle legs"}
  - {id: H3, type: linear, role: hidden, doc: "BC gain, hind legs"}
  - {id: H4, type: linear, role: hidden, doc: "CF/FT gain, front legs"}
  - {id: H5, type: linear, role: hidden, doc: "CF/FT gain, middle legs"}
  - {id: H6, type: linear, role: hidden, doc: "CF/FT gain, hind legs"}
  # motor neurons: linear, clipped to [-1, 1] [STAND-IN: the paper does not say]
  - {id: FL_BC, type: linear, clip: [-1, 1], role: motor, doc: "leg 0 front left, body-coxa"}
  - {id: FL_CF, type: linear, clip: [-1, 1], role: motor, doc: "leg 0 front left, coxa-femur"}
  - {id: FL_FT, type: linear, clip: [-1, 1], role: motor, doc: "leg 0 front left, femur-tibia"}
  - {id: ML_BC, type: linear, clip: [-1, 1], role: motor, doc: "leg 1 middle left, body-coxa"}
  - {id: ML_CF, type: linear, clip: [-1, 1], role: motor, doc: "leg 1 middle left, coxa-femur"}
  - {id: ML_FT, type: linear, clip: [-1, 1], role: motor, doc: "leg 1 middle left, femur-tibia"}
  - {id: HL_BC, type: linear, clip: [-1, 1], role: motor, doc: "leg 2 hind left, body-coxa"}
  - {id: HL_CF, type: linear, clip: [-1, 1], role: motor, doc: "leg 2 hind left, coxa-femur"}
  - {id: HL_FT, type: linear, clip: [-1, 1], role: motor, doc: "leg 2 hind left, femur-tibia"}
  - {id: FR_BC, type: linear, clip: [-1, 1], role: motor, doc: "leg 3 front right, body-coxa"}
  - {id: FR_CF, type: linear, clip: [-1, 1], role: motor, doc: "leg 3 front right, coxa-femur"}
  - {id: FR_FT, type: linear, clip: [-1, 1], role: motor, doc: "leg 3 front right, femur-tibia"}
  - {id: MR_BC, type: linear, clip: [-1, 1], role: motor, doc: "leg 4 middle right, body-coxa"}
  - {id: MR_CF, type: linear, clip: [-1, 1], role: motor, doc: "leg 4 middle right, coxa-femur"}
  - {id: MR_FT, type: linear, clip: [-1, 1], role: motor, doc: "leg 4 middle right, femur-tibia"}
  - {id: HR_BC, type: linear, clip: [-1, 1], role: motor, doc: "leg 5 hind right, body-coxa"}
  - {id: HR_CF, type: linear, clip: [-1, 1], role: motor, doc: "leg 5 hind right, coxa-femur"}
  - {id: HR_FT, type: linear, clip: [-1, 1], role: motor, doc: "leg 5 hind right, femur-tibia"}

instances:
  - {id: CPG, module: so2_cpg, parameters: {MI: MI}}
  - {id: PCPG1, module: pcpg, parameters: {threshold: pcpg_threshold}}
  - {id: PCPG2, module: pcpg, parameters: {threshold: pcpg_threshold}}
  - {id: PCPG3, module: pcpg, parameters: {threshold: pcpg_threshold}}
  - {id: PCPG4, module: pcpg, parameters: {threshold: pcpg_threshold}}
  - {id: VRN1, module: vrn}
  - {id: VRN2, module: vrn}
  - {id: VRN3, module: vrn}
  - {id: VRN4, module: vrn}
  - {id: VRN5, module: vrn}
  - {id: VRN6, module: vrn}
  - {id: VRN7, module: vrn}
  - {id: VRN8, module: vrn}
  - {id: VRN9, module: vrn}
  - {id: VRN10, module: vrn}
  - {id: VRN11, module: vrn}
  - {id: VRN12, module: vrn}

synapses:
  # CPG -> PCPG: +1 / -1 give the two tripods, 180 deg apart [PAPER]
  - {from: CPG.C1, to: PCPG1.in, weight: 1}
  - {from: CPG.C1, to: PCPG2.in, weight: -1}
  - {from: CPG.C2, to: PCPG3.in, weight: 1}
  - {from: CPG.C2, to: PCPG4.in, weight: -1}
  # inputs -> hidden: H_i = sum_j w_ij I_j; with one-hot inputs each input carries the gain
  # set of one behaviour (I1 fwd, I2 bwd, I3 roll flat, I4 roll slope)
  - {from: I1, to: H1, weight: g_walk_BC_front}
  - {from: I2, to: H1, weight: -g_walk_BC_front}
  - {from: I3, to: H1, weight: g_roll_BC_front}
  - {from: I4, to: H1, weight: g_slope_BC_front}
  - {from: I1, to: H2, weight: g_walk_BC_middle}
  - {from: I2, to: H2, weight: -g_walk_BC_middle}
  - {from: I3, to: H2, weight: g_roll_BC_middle}
  - {from: I4, to: H2, weight: g_slope_BC_middle}
  - {from: I1, to: H3, weight: g_walk_BC_hind}
  - {from: I2, to: H3, weight: -g_walk_BC_hind}
  - {from: I3, to: H3, weight: g_roll_BC_hind}
  - {from: I4, to: H3, weight: g_slope_BC_hind}
  - {from: I1, to: H4, weight: g_walk_CF_front}
  - {from: I2, to: H4, weight: g_walk_CF_front}
  - {from: I3, to: H4, weight: g_roll_CF_front}
  - {from: I4, to: H4, weight: g_slope_CF_front}
  - {from: I1, to: H5, weight: g_walk_CF_middle}
  - {from: I2, to: H5, weight: g_walk_CF_middle}
  - {from: I3, to: H5, weight: g_roll_CF_middle}
  - {from: I4, to: H5, weight: g_slope_CF_middle}
  - {from: I1, to: H6, weight: g_walk_CF_hind}
  - {from: I2, to: H6, weight: g_walk_CF_hind}
  - {from: I3, to: H6, weight: g_roll_CF_hind}
  - {from: I4, to: H6, weight: g_slope_CF_hind}
  # PCPG x H -> VRN [INFERRED wiring, controller.md 4.2 table]
  - {from: PCPG1.out, to: VRN1.x, weight: w_pcpg_vrn}
  - {from: H1, to: VRN1.y, weight: w_h_vrn}
  - {from: PCPG2.out, to: VRN2.x, weight: w_pcpg_vrn}
  - {from: H1, to: VRN2.y, weight: w_h_vrn}
  - {from: PCPG2.out, to: VRN3.x, weight: w_pcpg_vrn}
  - {from: H2, to: VRN3.y, weight: w_h_vrn}
  - {from: PCPG1.out, to: VRN4.x, weight: w_pcpg_vrn}
  - {from: H2, to: VRN4.y, weight: w_h_vrn}
  - {from: PCPG1.out, to: VRN5.x, weight: w_pcpg_vrn}
  - {from: H3, to: VRN5.y, weight: w_h_vrn}
  - {from: PCPG2.out, to: VRN6.x, weight: w_pcpg_vrn}
  - {from: H3, to: VRN6.y, weight: w_h_vrn}
  - {from: PCPG3.out, to: VRN7.x, weight: w_pcpg_vrn}
  - {from: H4, to: VRN7.y, weight: w_h_vrn}
  - {from: PCPG4.out, to: VRN8.x, weight: w_pcpg_vrn}
  - {from: H4, to: VRN8.y, weight: w_h_vrn}
  - {from: PCPG4.out, to: VRN9.x, weight: w_pcpg_vrn}
  - {from: H5, to: VRN9.y, weight: w_h_vrn}
  - {from: PCPG3.out, to: VRN10.x, weight: w_pcpg_vrn}
  - {from: H5, to: VRN10.y, weight: w_h_vrn}
  - {from: PCPG3.out, to: VRN11.x, weight: w_pcpg_vrn}
  - {from: H6, to: VRN11.y, weight: w_h_vrn}
  - {from: PCPG4.out, to: VRN12.x, weight: w_pcpg_vrn}
  - {from: H6, to: VRN12.y, weight: w_h_vrn}
  # VRN -> motor neurons (the CF VRN also feeds FT, with its own weight)
  - {from: VRN1.out, to: FL_BC, weight: w_BC}
  - {from: VRN7.out, to: FL_CF, weight: w_CF}
  - {from: VRN7.out, to: FL_FT, weight: w_FT_front}
  - {from: VRN3.out, to: ML_BC, weight: w_BC}
  - {from: VRN9.out, to: ML_CF, weight: w_CF}
  - {from: VRN9.out, to: ML_FT, weight: w_FT_middle}
  - {from: VRN5.out, to: HL_BC, weight: w_BC}
  - {from: VRN11.out, to: HL_CF, weight: w_CF}
  - {from: VRN11.out, to: HL_FT, weight: w_FT_hind}
  - {from: VRN2.out, to: FR_BC, weight: w_BC}
  - {from: VRN8.out, to: FR_CF, weight: w_CF}
  - {from: VRN8.out, to: FR_FT, weight: w_FT_front}
  - {from: VRN4.out, to: MR_BC, weight: w_BC}
  - {from: VRN10.out, to: MR_CF, weight: w_CF}
  - {from: VRN10.out, to: MR_FT, weight: w_FT_middle}
  - {from: VRN6.out, to: HR_BC, weight: w_BC}
  - {from: VRN12.out, to: HR_CF, weight: w_CF}
  - {from: VRN12.out, to: HR_FT, weight: w_FT_hind}
  # joint biases through the input neurons: I1, I2 carry the walking posture, I3, I4 rolling
  - {from: I1, to: FL_BC, weight: b_walk_BC_front}
  - {from: I2, to: FL_BC, weight: b_walk_BC_front}
  - {from: I3, to: FL_BC, weight: b_roll_BC_front}
  - {from: I4, to: FL_BC, weight: b_roll_BC_front}
  - {from: I1, to: FL_CF, weight: b_walk_CF_front}
  - {from: I2, to: FL_CF, weight: b_walk_CF_front}
  - {from: I3, to: FL_CF, weight: b_roll_CF_front}
  - {from: I4, to: FL_CF, weight: b_roll_CF_front}
  - {from: I1, to: FL_FT, weight: b_walk_FT_front}
  - {from: I2, to: FL_FT, weight: b_walk_FT_front}
  - {from: I3, to: FL_FT, weight: b_roll_FT_front}
  - {from: I4, to: FL_FT, weight: b_roll_FT_front}
  - {from: I1, to: ML_BC, weight: b_walk_BC_middle}
  - {from: I2, to: ML_BC, weight: b_walk_BC_middle}
  - {from: I3, to: ML_BC, weight: b_roll_BC_middle}
  - {from: I4, to: ML_BC, weight: b_roll_BC_middle}
  - {from: I1, to: ML_CF, weight: b_walk_CF_middle}
  - {from: I2, to: ML_CF, weight: b_walk_CF_middle}
  - {from: I3, to: ML_CF, weight: b_roll_CF_middle}
  - {from: I4, to: ML_CF, weight: b_roll_CF_middle}
  - {from: I1, to: ML_FT, weight: b_walk_FT_middle}
  - {from: I2, to: ML_FT, weight: b_walk_FT_middle}
  - {from: I3, to: ML_FT, weight: b_roll_FT_middle}
  - {from: I4, to: ML_FT, weight: b_roll_FT_middle}
  - {from: I1, to: HL_BC, weight: b_walk_BC_hind}
  - {from: I2, to: HL_BC, weight: b_walk_BC_hind}
  - {from: I3, to: HL_BC, weight: b_roll_BC_hind}
  - {from: I4, to: HL_BC, weight: b_roll_BC_hind}
  - {from: I1, to: HL_CF, weight: b_walk_CF_hind}
  - {from: I2, to: HL_CF, weight: b_walk_CF_hind}
  - {from: I3, to: HL_CF, weight: b_roll_CF_hind}
  - {from: I4, to: HL_CF, weight: b_roll_CF_hind}
  - {from: I1, to: HL_FT, weight: b_walk_FT_hind}
  - {from: I2, to: HL_FT, weight: b_walk_FT_hind}
  - {from: I3, to: HL_FT, weight: b_roll_FT_hind}
  - {from: I4, to: HL_FT, weight: b_roll_FT_hind}
  - {from: I1, to: FR_BC, weight: b_walk_BC_front}
  - {from: I2, to: FR_BC, weight: b_walk_BC_front}
  - {from: I3, to: FR_BC, weight: b_roll_BC_front}
  - {from: I4, to: FR_BC, weight: b_roll_BC_front}
  - {from: I1, to: FR_CF, weight: b_walk_CF_front}
  - {from: I2, to: FR_CF, weight: b_walk_CF_front}
  - {from: I3, to: FR_CF, weight: b_roll_CF_front}
  - {from: I4, to: FR_CF, weight: b_roll_CF_front}
  - {from: I1, to: FR_FT, weight: b_walk_FT_front}
  - {from: I2, to: FR_FT, weight: b_walk_FT_front}
  - {from: I3, to: FR_FT, weight: b_roll_FT_front}
  - {from: I4, to: FR_FT, weight: b_roll_FT_front}
  - {from: I1, to: MR_BC, weight: b_walk_BC_middle}
  - {from: I2, to: MR_BC, weight: b_walk_BC_middle}
  - {from: I3, to: MR_BC, weight: b_roll_BC_middle}
  - {from: I4, to: MR_BC, weight: b_roll_BC_middle}
  - {from: I1, to: MR_CF, weight: b_walk_CF_middle}
  - {from: I2, to: MR_CF, weight: b_walk_CF_middle}
  - {from: I3, to: MR_CF, weight: b_roll_CF_middle}
  - {from: I4, to: MR_CF, weight: b_roll_CF_middle}
  - {from: I1, to: MR_FT, weight: b_walk_FT_middle}
  - {from: I2, to: MR_FT, weight: b_walk_FT_middle}
  - {from: I3, to: MR_FT, weight: b_roll_FT_middle}
  - {from: I4, to: MR_FT, weight: b_roll_FT_middle}
  - {from: I1, to: HR_BC, weight: b_walk_BC_hind}
  - {from: I2, to: HR_BC, weight: b_walk_BC_hind}
  - {from: I3, to: HR_BC, weight: b_roll_BC_hind}
  - {from: I4, to: HR_BC, weight: b_roll_BC_hind}
  - {from: I1, to: HR_CF, weight: b_walk_CF_hind}
  - {from: I2, to: HR_CF, weight: b_walk_CF_hind}
  - {from: I3, to: HR_CF, weight: b_roll_CF_hind}
  - {from: I4, to: HR_CF, weight: b_roll_CF_hind}
  - {from: I1, to: HR_FT, weight: b_walk_FT_hind}
  - {from: I2, to: HR_FT, weight: b_walk_FT_hind}
  - {from: I3, to: HR_FT, weight: b_roll_FT_hind}
  - {from: I4, to: HR_FT, weight: b_roll_FT_hind}

behaviours:   # Table 1 [PAPER]
  forward_walking:
    description: "Locomotion: forward walking"
    inputs: {I1: 1, I2: 0, I3: 0, I4: 0}
    direction: forward
  backward_walking:
    description: "Locomotion: backward walking"
    inputs: {I1: 0, I2: 1, I3: 0, I4: 0}
    direction: backward
  ball_rolling_flat:
    description: "Ball rolling: flat ground"
    inputs: {I1: 0, I2: 0, I3: 1, I4: 0}
    direction: backward
  ball_rolling_slope:
    description: "Ball rolling: sloped ground"
    inputs: {I1: 0, I2: 0, I3: 0, I4: 1}
    direction: backward
default_behaviour: forward_walking

switches:   # [PAPER] body inclination above a threshold switches level to slope rolling
  - {from: ball_rolling_flat, to: ball_rolling_slope, signal: BS, above: bs_threshold, for_steps: 15}

robot:
  model: ../models/dung_beetle
  signals:
    # BS: body inclination, nose-down positive, low-passed BS(t) = 0.05 x + 0.95 BS(t-1) [LINEAGE]
    BS: {sensor: body_xaxis, transform: pitch_deg, lowpass: 0.05}
  motors:    # output -1..1 -> joint angle range (deg); ranges = the model's joint limits
    FL_BC: {actuator: FL_BC, range_deg: [-20, 70]}
    FL_CF: {actuator: FL_CF, range_deg: [-20, 110]}
    FL_FT: {actuator: FL_FT, range_deg: [0, 150]}
    ML_BC: {actuator: ML_BC, range_deg: [-130, 45]}
    ML_CF: {actuator: ML_CF, range_deg: [-20, 120]}
    ML_FT: {actuator: ML_FT, range_deg: [0, 150]}
    HL_BC: {actuator: HL_BC, range_deg: [-150, 20]}
    HL_CF: {actuator: HL_CF, range_deg: [-20, 120]}
    HL_FT: {actuator: HL_FT, range_deg: [0, 150]}
    FR_BC: {actuator: FR_BC, range_deg: [-20, 70]}
    FR_CF: {actuator: FR_CF, range_deg: [-20, 110]}
    FR_FT: {actuator: FR_FT, range_deg: [0, 150]}
    MR_BC: {actuator: MR_BC, range_deg: [-130, 45]}
    MR_CF: {actuator: MR_CF, range_deg: [-20, 120]}
    MR_FT: {actuator: MR_FT, range_deg: [0, 150]}
    HR_BC: {actuator: HR_BC, range_deg: [-150, 20]}
    HR_CF: {actuator: HR_CF, range_deg: [-20, 120]}
    HR_FT: {actuator: HR_FT, range_deg: [0, 150]}

objectives:   # scores for netspec tune --objective NAME: expressions of run metrics
  # the paper's rolling: ball travel (capped) and twice its climb, minus a fall, minus 3 x the
  # contact-pattern deficit (hind and middle legs each on the ball >= 30 %, front legs <= 5 %),
  # minus 2 if the slope switch fired on level ground (slope_deg 0; the paper switches on slopes)
  paper_rolling: "min(ball_displacement_m, 1.5) + 2 * ball_uphill_m - fell - 3 * (max(0, 0.3 - leg_on_ball_fraction.HL) + max(0, 0.3 - leg_on_ball_fraction.HR) + max(0, 0.3 - leg_on_ball_fraction.ML) + max(0, 0.3 - leg_on_ball_fraction.MR) + max(0, leg_on_ball_fraction.FL - 0.05) + max(0, leg_on_ball_fraction.FR - 0.05)) - 2 * min(switch_count, 1) * max(0, 1 - slope_deg)"
  # walking the behaviour's way and straight, in a tripod: 1 cm of sideways drift costs as much
  # as 20 cm of travel (the paper: at most 0.5 cm in 120 s), and every leg must carry weight
  # (a straighter gait that holds a leg pair in the air is not the paper's tripod)
  straight_walking: "abs(distance_x_m) - 20 * lateral_deviation_max_m - fell - 5 * (max(0, 0.3 - duty_factor.FL) + max(0, 0.3 - duty_factor.ML) + max(0, 0.3 - duty_factor.HL) + max(0, 0.3 - duty_factor.FR) + max(0, 0.3 - duty_factor.MR) + max(0, 0.3 - duty_factor.HR))"

tunable:   # what netspec tune may change, and within which bounds
  g_walk_BC_front: {min: -1.0, max: 1.0}
  g_walk_BC_middle: {min: -1.0, max: 1.0}
  g_walk_BC_hind: {min: -1.0, max: 1.0}
  g_walk_CF_front: {min: -1.0, max: 1.0}
  g_walk_CF_middle: {min: -1.0, max: 1.0}
  g_walk_CF_hind: {min: -1.0, max: 1.0}
  g_roll_BC_front: {min: -1.0, max: 1.0}
  g_roll_BC_middle: {min: -1.0, max: 1.0}
  g_roll_BC_hind: {min: -1.0, max: 1.0}
  g_roll_CF_front: {min: -1.0, max: 1.0}
  g_roll_CF_middle: {min: -1.0, max: 1.0}
  g_roll_CF_hind: {min: -1.0, max: 1.0}
  g_slope_BC_front: {min: -1.0, max: 1.0}
  g_slope_BC_middle: {min: -1.0, max: 1.0}
  g_slope_BC_hind: {min: -1.0, max: 1.0}
  g_slope_CF_front: {min: -1.0, max: 1.0}
  g_slope_CF_middle: {min: -1.0, max: 1.0}
  g_slope_CF_hind: {min: -1.0, max: 1.0}
  b_walk_BC_front: {min: -1.0, max: 1.0}
  b_walk_BC_middle: {min: -1.0, max: 1.0}
  b_walk_BC_hind: {min: -1.0, max: 1.0}
  b_walk_CF_front: {min: -1.0, max: 1.0}
  b_walk_CF_middle: {min: -1.0, max: 1.0}
  b_walk_CF_hind: {min: -1.0, max: 1.0}
  b_walk_FT_front: {min: -1.0, max: 1.0}
  b_walk_FT_middle: {min: -1.0, max: 1.0}
  b_walk_FT_hind: {min: -1.0, max: 1.0}
  b_roll_BC_front: {min: -1.0, max: 1.0}
  b_roll_BC_middle: {min: -1.0, max: 1.0}
  b_roll_BC_hind: {min: -1.0, max: 1.0}
  b_roll_CF_front: {min: -1.0, max: 1.0}
  b_roll_CF_middle: {min: -1.0, max: 1.0}
  b_roll_CF_hind: {min: -1.0, max: 1.0}
  b_roll_FT_front: {min: -1.0, max: 1.0}
  b_roll_FT_middle: {min: -1.0, max: 1.0}
  b_roll_FT_hind: {min: -1.0, max: 1.0}
  bs_threshold: {min: -5.0, max: 20.0}
