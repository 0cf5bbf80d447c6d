"""The closed loop: network -> adapter -> MuJoCo -> sensors -> network, and what it measured.

Contract: `simulate_robot(loaded, RunConfig)` builds the scene, checks the binding, places the
robot (and ball), runs the network at its rate_hz with physics substeps in between (outputs
held), applies the network's switching rules, and returns a `RunResult`: metrics (plain JSON
data), a time series (one row per network step) and the behaviour switches. MuJoCo warnings
and non-finite states stop the run with `SimulationError` naming the simulated time.

A run, in order (times in simulated seconds):
  1. pose: every joint at its behaviour's neutral angle (the motor outputs with only the input
     neurons active), seed noise added; the body lowered until the lowest foot touches;
  2. ball scenes: the ball slid in from behind (along -x) until it touches the robot;
  3. settle for `settle_s` holding that pose;
  4. the network runs `warmup_steps` (+ a seed-chosen 0..86) steps alone, so the PCPGs have
     measured their phases; then its commands are blended in from the pose over `blend_steps`;
  5. `duration_s` of closed loop; t = 0 of the metrics and time series is the start of step 5.

Seeds (`seed` > 0; seed 0 is the nominal start): body yaw +-3 deg, every joint +-2 deg, the CPG
phase (0..86 extra warm-up steps) and, in ball scenes, the ball's lateral offset +-1 cm.
Everything else is deterministic: the same seed gives bit-identical results.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from .adapter import bind, signal_value
from .diagnostics import Diagnostic, NetspecError, did_you_mean
from .engine import Engine
from .load import Loaded
from .scenes import (
    BALL_RADIUS,
    MAX_SLOPE_DEG,
    SCENES,
    build_scene,
    legs,
    root_joint,
    uphill_distance,
)

FALL_HEIGHT = 0.02       # body centre below this (m): fallen
FALL_TILT = 45.0         # |roll| or |pitch| above this (deg, relative to the ground): fallen
OFF_BALL_S = 3.0         # no robot-ball contact for this long: fell from the ball
BALL_FAR = 0.35          # robot-ball distance above this (m): fell from the ball
STUCK_WINDOW_S = 20.0    # the ball moving less than STUCK_MOVE in such a window: stuck
STUCK_MOVE = 0.01
UPHILL_SUCCESS = 0.5     # on a ramp, the ball must end at least this far up it (m)
WALK_SUCCESS = 0.05      # walking must travel at least this far the intended way (m)


class SimulationError(Exception):
    def __init__(self, time_s: float, message: str):
        super().__init__(f"at t = {time_s:.3f} s: {message}")
        self.time_s = time_s


@dataclass
class RunConfig:
    behaviour: str
    scene: str = "flat"
    slope_deg: float = 15.0
    duration_s: float = 120.0
    seed: int = 0
    warmup_steps: int = 200
    settle_s: float = 1.0
    blend_steps: int = 15
    frame_callback: object = None   # called as f(model, data) at video frame times
    frame_rate: float = 30.0
    progress: object = None         # called as f(done_fraction)


@dataclass
class RunResult:
    metrics: dict
    columns: list[str]
    series: np.ndarray
    switches: list[dict] = field(default_factory=list)
    joint_names: tuple[str, ...] = ()
    scene: object = None
    loop_wall_s: float = 0.0          # wall time of step 5 alone (for tools/bench_sim.py)
    start_state: np.ndarray | None = None   # full physics state at t = 0 of step 5
    substeps: tuple[int, ...] = ()


def check_config(loaded: Loaded, cfg: RunConfig) -> None:
    """User mistakes in the run settings, as diagnostics (before anything is built)."""
    net = loaded.compiled
    problems = []
    if loaded.resolved.robot is None:
        problems.append(Diagnostic("no-robot", f"{loaded.path} has no 'robot:' binding, so it "
                                   "cannot drive a MuJoCo model", None,
                                   hint="add robot: {model, motors} (docs/format.md)"))
    if not cfg.behaviour:
        problems.append(Diagnostic("unknown-behaviour", "--behaviour: the network declares no "
                                   "default_behaviour; name one", None,
                                   hint=did_you_mean("", net.behaviours)))
    elif cfg.behaviour not in net.behaviours:
        problems.append(Diagnostic("unknown-behaviour", f"--behaviour: network {net.name!r} has "
                                   f"no behaviour {cfg.behaviour!r}", None,
                                   hint=did_you_mean(cfg.behaviour, net.behaviours)))
    if cfg.scene not in SCENES:
        problems.append(Diagnostic("unknown-scene", f"--scene: no scene {cfg.scene!r}", None,
                                   hint=did_you_mean(cfg.scene, SCENES)))
    if not 0 <= cfg.slope_deg <= MAX_SLOPE_DEG:
        problems.append(Diagnostic("bad-value", f"--slope-deg must be in [0, {MAX_SLOPE_DEG:g}],"
                                   f" got {cfg.slope_deg:g}", None))
    if not 0 < cfg.duration_s <= 3600:
        problems.append(Diagnostic("bad-value", f"--duration must be in (0, 3600] s, got "
                                   f"{cfg.duration_s:g}", None))
    if cfg.seed < 0:
        problems.append(Diagnostic("bad-value", f"--seed must be >= 0, got {cfg.seed}", None))
    if problems:
        raise NetspecError(problems)


def _yaw_quat(yaw: float) -> np.ndarray:
    return np.array([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])


def _euler(q: np.ndarray) -> tuple[float, float, float]:
    """Roll, pitch (nose down positive), yaw in degrees from a unit quaternion."""
    w, x, y, z = q
    roll = math.degrees(math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)))
    # a positive rotation about y tips the nose down in a z-up, x-forward frame
    pitch = math.degrees(math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x)))))
    yaw = math.degrees(math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))
    return roll, pitch, yaw


def neutral_outputs(net, inputs: dict[str, float]) -> np.ndarray:
    """Motor outputs when only the input neurons are active: the behaviour's posture."""
    o = np.zeros(net.n + 1)
    o[net.n] = 1.0
    for name, v in inputs.items():
        o[net.index[name]] = v
    a = net.W @ o
    lo, hi = net.groups["linear_clipped"]
    a[lo:hi] = np.clip(a[lo:hi], net.clip_lo, net.clip_hi)
    return a[: net.n]


def simulate_robot(loaded: Loaded, cfg: RunConfig) -> RunResult:
    import mujoco
    check_config(loaded, cfg)
    net, robot = loaded.compiled, loaded.resolved.robot
    direction = loaded.resolved.behaviour_direction.get(cfg.behaviour, 1)
    model, scene = build_scene(robot.model_dir, cfg.scene, cfg.slope_deg, direction)
    binding = bind(robot, net, model, robot.model_dir + "/scene.xml")
    data = mujoco.MjData(model)
    rng = np.random.default_rng(cfg.seed)
    perturb = cfg.seed > 0
    inputs = dict(net.behaviours[cfg.behaviour])

    # 1. the pose --------------------------------------------------------------------------
    neutral_cmd = binding.ctrl(neutral_outputs(net, inputs))
    leg_names = legs(model)
    root_j = root_joint(model)
    root = int(model.jnt_qposadr[root_j])
    root_body = int(model.jnt_bodyid[root_j])
    yaw0 = math.radians(rng.uniform(-3, 3)) if perturb else 0.0
    data.qpos[root:root + 3] = [0, 0, 0.2]
    data.qpos[root + 3:root + 7] = _yaw_quat(yaw0)
    noise = np.radians(rng.uniform(-2, 2, len(neutral_cmd))) if perturb else 0.0
    data.qpos[binding.qpos_adr] = neutral_cmd + noise
    mujoco.mj_kinematics(model, data)
    feet = [model.geom(f"{leg}_foot").id for leg in leg_names]
    lowest = min(data.geom_xpos[g][2] - model.geom_size[g][0] for g in feet)
    data.qpos[root + 2] -= lowest - 0.0005
    ball_q = None
    if scene.has_ball:
        ball_q = model.joint("ball").qposadr[0]
        _place_ball(model, data, ball_q, root_body, rng.uniform(-0.01, 0.01) if perturb else 0.0)
    data.ctrl[:] = neutral_cmd
    mujoco.mj_forward(model, data)

    # 2. settle, holding the pose ---------------------------------------------------------------
    dt = model.opt.timestep
    mujoco.mj_step(model, data, nstep=max(1, round(cfg.settle_s / dt)))
    _check_state(model, data, -cfg.settle_s)

    # 3. the network alone, then blended in ---------------------------------------------------
    engine = Engine(net, inputs=inputs)
    extra = int(rng.integers(0, 87)) if perturb else 0
    for _ in range(cfg.warmup_steps + extra):
        engine.step()

    # 4. the closed loop -------------------------------------------------------------------------
    rate = net.rate_hz
    ticks = int(round(cfg.duration_s * rate))
    period = 1.0 / rate
    sd = data.sensordata
    ground_adr = [model.sensor(f"{leg}_ground").adr[0] for leg in leg_names]
    ball_adr = [model.sensor(f"{leg}_ball").adr[0] for leg in leg_names] if scene.has_ball \
        else []
    body_ball_adr = model.sensor("body_ball").adr[0] if scene.has_ball else None
    signal_names = [s.name for s in binding.signals]
    columns = (["t", "x", "y", "z", "qw", "qx", "qy", "qz"] + [f"signal_{n}" for n in
               signal_names] + ["behaviour"] + [f"angle_{j}" for j in binding.joint_names]
               + [f"cmd_{j}" for j in binding.joint_names] + [f"ground_{leg}" for leg in leg_names]
               + ([f"ball_{leg}" for leg in leg_names] + ["ball_body", "ball_x", "ball_y", "ball_z"]
                  if scene.has_ball else []))
    series = np.zeros((ticks + 1, len(columns)))
    behaviours = list(net.behaviours)
    current = cfg.behaviour
    filtered = [None] * len(binding.signals)
    counters = [0] * len(loaded.resolved.switches)
    rule_signal = [signal_names.index(rule.signal) for rule in loaded.resolved.switches]
    switches: list[dict] = []
    t_sim0 = data.time
    substep_edges = [round(k * period / dt) for k in range(ticks + 1)]
    frame_next = 0.0
    sig_off = 8
    beh_col = sig_off + len(signal_names)
    ang0 = beh_col + 1
    nj = len(binding.joint_names)
    g0 = ang0 + 2 * nj
    # two gathers per row: everything from qpos, everything from sensordata
    q_src = list(range(root, root + 7)) + list(binding.qpos_adr)
    q_dst = list(range(1, 8)) + list(range(ang0, ang0 + nj))
    nl = len(leg_names)
    s_src, s_dst = list(ground_adr), list(range(g0, g0 + nl))
    if ball_q is not None:
        q_src += list(range(ball_q, ball_q + 3))
        q_dst += list(range(g0 + 2 * nl + 1, g0 + 2 * nl + 4))
        s_src += list(ball_adr) + [body_ball_adr]
        s_dst += list(range(g0 + nl, g0 + 2 * nl + 1))
    q_src, q_dst, s_src, s_dst = (np.array(v, dtype=np.intp) for v in (q_src, q_dst, s_src,
                                                                          s_dst))
    cmd_cols = slice(ang0 + nj, ang0 + 2 * nj)
    qpos = data.qpos

    def record(k: int, cmd: np.ndarray) -> None:
        row = series[k]
        row[0] = data.time - t_sim0
        row[q_dst] = qpos[q_src]
        row[s_dst] = sd[s_src]
        row[cmd_cols] = cmd
        for i, v in enumerate(filtered):
            row[sig_off + i] = v if v is not None else np.nan
        row[beh_col] = behaviours.index(current)

    record(0, data.ctrl.copy())
    start_state = np.empty(mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS))
    mujoco.mj_getState(model, data, start_state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    loop_started = time.perf_counter()
    for k in range(ticks):
        # sensors -> signals -> switching rules
        for i, slot in enumerate(binding.signals):
            x = signal_value(slot, sd)
            prev = filtered[i]
            filtered[i] = x if prev is None else slot.lowpass * x + (1 - slot.lowpass) * prev
        for r, rule in enumerate(loaded.resolved.switches):
            if rule.source != current:
                counters[r] = 0
                continue
            value = filtered[rule_signal[r]]
            hit = (rule.above is not None and value > rule.above) or \
                  (rule.below is not None and value < rule.below)
            counters[r] = counters[r] + 1 if hit else 0
            if counters[r] >= rule.for_steps:
                switches.append({"time_s": round(data.time - t_sim0, 6), "from": current,
                                 "to": rule.target})
                current = rule.target
                inputs = dict(net.behaviours[current])
                engine.set_inputs(inputs)
                counters = [0] * len(counters)
                break
        if binding.input_neurons:
            fed = dict(inputs)
            for name, sig in zip(binding.input_neurons, binding.input_signals):
                fed[name] = filtered[signal_names.index(sig)]
            engine.set_inputs(fed)
        out = engine.step()
        cmd = binding.ctrl(out)
        if k < cfg.blend_steps:
            alpha = (k + 1) / cfg.blend_steps
            cmd = neutral_cmd + alpha * (cmd - neutral_cmd)
        data.ctrl[:] = cmd
        n_sub = substep_edges[k + 1] - substep_edges[k]
        if cfg.frame_callback is None:
            mujoco.mj_step(model, data, nstep=n_sub)
        else:  # stop at every frame time; splitting nstep leaves the physics unchanged
            done = 0
            while done < n_sub:
                now = data.time - t_sim0
                if now >= frame_next - 1e-9:
                    cfg.frame_callback(model, data)
                    frame_next += 1.0 / cfg.frame_rate
                until = min(n_sub - done, max(1, round((frame_next - now) / dt)))
                mujoco.mj_step(model, data, nstep=until)
                done += until
        _check_state(model, data, data.time - t_sim0)
        record(k + 1, cmd)
        if cfg.progress is not None and (k % 150 == 0 or k == ticks - 1):
            cfg.progress((k + 1) / ticks)
    loop_wall = time.perf_counter() - loop_started
    metrics = _metrics(cfg, scene, series, columns, switches, direction, yaw0, rate, leg_names)
    substeps = tuple(substep_edges[k + 1] - substep_edges[k] for k in range(ticks))
    return RunResult(metrics, columns, series, switches, binding.joint_names, scene, loop_wall,
                     start_state, substeps)


def _place_ball(model, data, ball_q: int, root_body: int, lateral: float) -> None:
    """Slide the ball in from behind (-x) until it first touches the robot."""
    import mujoco
    ball_geom = model.geom("ball").id
    robot_bodies = {b for b in range(model.nbody) if int(model.body_rootid[b]) == root_body}
    mujoco.mj_kinematics(model, data)
    rear = min(data.geom_xpos[g][0] - model.geom_rbound[g] for g in range(model.ngeom)
               if model.geom_bodyid[g] in robot_bodies)
    x = rear - BALL_RADIUS - 0.03
    for _ in range(400):
        data.qpos[ball_q:ball_q + 7] = [x, lateral, BALL_RADIUS + 0.0005, 1, 0, 0, 0]
        mujoco.mj_forward(model, data)
        touching = any(
            ball_geom in (c.geom1, c.geom2) and
            model.geom_bodyid[c.geom2 if c.geom1 == ball_geom else c.geom1] in robot_bodies
            for c in data.contact[:data.ncon])
        if touching:
            return
        x += 0.001
    raise SimulationError(0.0, "could not place the ball against the robot")


def _check_state(model, data, t: float) -> None:
    """Stop on any MuJoCo warning, or a velocity that is NaN, infinite or above 1000."""
    import mujoco
    counts = data.warning.number
    if counts.any():
        names = [mujoco.mjtWarning(i).name for i in np.nonzero(counts)[0]]
        raise SimulationError(t, f"MuJoCo warning {', '.join(names)}: the simulation became "
                              "unstable")
    fastest = np.abs(data.qvel).max()
    if not fastest < 1e3:  # also catches NaN
        what = "non-finite state (NaN or inf)" if not np.isfinite(fastest) else \
            "the state is diverging (a velocity above 1000)"
        raise SimulationError(t, what)


def _metrics(cfg, scene, series, columns, switches, direction, yaw0, rate, legs) -> dict:
    col = {c: i for i, c in enumerate(columns)}
    xy = series[:, [col["x"], col["y"]]]
    heading = np.array([math.cos(yaw0), math.sin(yaw0)])
    lateral_axis = np.array([-heading[1], heading[0]])
    disp = xy - xy[0]
    along = disp @ heading
    lateral = disp @ lateral_axis
    duration = series[-1, col["t"]]
    quats = series[:, col["qw"]:col["qz"] + 1]
    eul = np.array([_euler(q) for q in quats[:: max(1, int(rate // 3))]])
    z = series[:, col["z"]]
    slope = scene.slope_deg
    fell = bool(z.min() < FALL_HEIGHT or np.abs(eul[:, 0]).max() > FALL_TILT or
                np.abs(eul[:, 1]).max() > FALL_TILT + slope)
    metrics = {
        "behaviour": cfg.behaviour,
        "scene": cfg.scene,
        "slope_deg": scene.slope_deg if scene.ramp_foot_x is not None else 0.0,
        "duration_s": round(float(duration), 6),
        "seed": cfg.seed,
        "distance_x_m": float(along[-1]),
        "speed_m_s": float(along[-1] / duration) if duration else 0.0,
        "lateral_deviation_max_m": float(np.abs(lateral).max()),
        "fell": fell,
        "ball_displacement_m": None,
        "ball_uphill_m": None,
        "success": False,
        "behaviour_switches": switches,
    }
    ground = series[:, [col[f"ground_{leg}"] for leg in legs]] > 0
    metrics["duty_factor"] = {leg: float(ground[1:, i].mean()) for i, leg in enumerate(legs)}
    metrics["final_yaw_change_deg"] = float((eul[-1, 2] - math.degrees(yaw0) + 180) % 360 - 180)
    if not scene.has_ball:
        metrics["success"] = bool(not fell and direction * along[-1] >= WALK_SUCCESS)
        return metrics
    ball = series[:, [col["ball_x"], col["ball_y"], col["ball_z"]]]
    bdisp = (ball[:, :2] - ball[0, :2]) @ heading * direction
    contact = series[:, [col[f"ball_{leg}"] for leg in legs] + [col["ball_body"]]].max(axis=1) > 0
    dt = 1.0 / rate
    longest_off = run = 0
    for c in contact[1:]:
        run = 0 if c else run + 1
        longest_off = max(longest_off, run)
    dist = np.linalg.norm(ball[:, :2] - xy, axis=1) - BALL_RADIUS
    window = int(STUCK_WINDOW_S * rate)
    stuck = False
    if len(ball) > window:
        moved = np.linalg.norm(ball[window:, :2] - ball[:-window, :2], axis=1)
        stuck = bool(moved.min() < STUCK_MOVE)
    fell_off = bool(longest_off * dt > OFF_BALL_S or dist.max() > BALL_FAR or fell)
    uphill = uphill_distance(scene, ball[-1])
    metrics.update({
        "fell": fell_off,
        "ball_displacement_m": float(bdisp[-1]),
        "ball_uphill_m": float(uphill),
        "ball_stuck": stuck,
        "ball_contact_fraction": float(contact[1:].mean()),
        "longest_off_ball_s": round(longest_off * dt, 6),
        "leg_on_ball_fraction": {leg: float((series[1:, col[f"ball_{leg}"]] > 0).mean())
                                 for leg in legs},
    })
    ok = not fell_off and not stuck
    if scene.ramp_foot_x is not None:
        ok = ok and uphill >= UPHILL_SUCCESS
        ups = [uphill_distance(scene, b) for b in ball]
        reached = next((i for i, u in enumerate(ups) if u >= UPHILL_SUCCESS), None)
        metrics["time_to_uphill_0_5_m_s"] = None if reached is None else float(reached * dt)
    metrics["success"] = bool(ok)
    return metrics
