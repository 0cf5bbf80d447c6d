"""The closed loop: network -> binding -> MuJoCo -> sensors -> network, one trial.

Contract: `simulate_robot(controller, RunConfig)` builds the scene, checks the binding, places
the robot (and ball), runs the network at its rate_hz with physics substeps in between
(outputs held), applies the network's switching rules, and returns a `RunResult`: metrics
(plain JSON data), a time series (one row per network step) and the behaviour switches. A
`Controller` is what a trial needs of a network (its compiled arrays, robot binding, switching
rules and behaviour directions; `Controller.of(network)` takes them from a loaded network).
MuJoCo warnings and non-finite states stop the run with `SimulationError` naming the time.

A trial, in order (the methods of `Trial`; times in simulated seconds):
  1. `warm_up`: the network runs `warmup_steps` (+ a seed-chosen 0..86) steps alone, so the
     PCPGs have measured their phases and the rhythm is under way;
  2. `place`: every joint at the network's command of that moment (the gait's own pose at its
     phase), seed noise added; the body lowered until the lowest foot touches; in ball scenes
     the ball slid in from behind (along -x) until it touches the robot;
  3. `settle` for `settle_s` holding that pose;
  4. `loop`: `duration_s` of closed loop, the network's commands continuing from that pose;
     t = 0 of the metrics and time series is its start.
Why the robot starts in the gait's pose rather than a standing posture: blending from a
standing posture into a rhythm already under way drags planted feet through the first second
(up to 30 deg of a joint), which kicked the walking heading by ~4 deg before the first step.

Seeds: every seed draws, reproducibly, a start (body yaw, joint angles, CPG phase, ball
offset), the physics (ground and ball friction, ball mass, servo gains) and sensor noise
(`perturb.py` lists them); `nominal=True` draws nothing, so the seed then changes nothing.
metrics["perturbation"] records every drawn value. The same seed gives bit-identical results.
`switches=False` ignores the network's switching rules (the start behaviour throughout).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

from ..diagnostics import Diagnostic, NetspecError, did_you_mean
from ..engine import CompiledNetwork, Engine
from ..extras import require
from ..ir import RobotMap, SwitchRule
from .binding import bind, signal_value
from .metrics import measure
from .perturb import apply_physics, draw
from .record import Recorder
from .scenes import BALL_RADIUS, MAX_SLOPE_DEG, SCENES, build_scene, legs, root_joint
from .switching import SignalFilter, Switcher

FrameCallback = Callable[[object, object], None]  # f(model, data) at video frame times


class SimulationError(Exception):
    def __init__(self, time_s: float, message: str):
        super().__init__(f"at t = {time_s:.3f} s: {message}")
        self.time_s = time_s


@dataclass(frozen=True)
class Controller:
    """What a trial needs of a network."""

    compiled: CompiledNetwork
    robot: RobotMap | None
    switches: tuple[SwitchRule, ...]
    directions: Mapping[str, int]
    source: str  # the network file, for messages

    @classmethod
    def of(cls, network) -> Controller:
        """From a loaded `netspec.Network`."""
        r = network.resolved
        return cls(network.compile(), r.robot, r.switches, dict(r.behaviour_direction),
                   network.path)


@dataclass
class RunConfig:
    behaviour: str
    scene: str = "flat"
    slope_deg: float = 15.0
    duration_s: float = 120.0
    seed: int = 0
    nominal: bool = False   # no perturbation: the seed changes nothing
    switches: bool = True   # False: the network's switching rules are ignored
    warmup_steps: int = 200
    settle_s: float = 1.0
    frame_callback: FrameCallback | None = None
    frame_rate: float = 30.0
    progress: Callable[[float], None] | None = None  # called with the fraction done


@dataclass
class RunResult:
    metrics: dict
    columns: list[str]
    series: np.ndarray
    switches: list[dict] = field(default_factory=list)
    joint_names: tuple[str, ...] = ()
    scene: object = None
    loop_wall_s: float = 0.0          # wall time of the loop alone (for tools/bench_sim.py)
    start_state: np.ndarray | None = None   # full physics state at t = 0 of the loop
    substeps: tuple[int, ...] = ()


def check_config(ctl: Controller, cfg: RunConfig) -> None:
    """User mistakes in the run settings, as diagnostics (before anything is built)."""
    net = ctl.compiled
    problems = []
    if ctl.robot is None:
        problems.append(Diagnostic("no-robot", f"{ctl.source} has no 'robot:' binding, so it "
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


class Trial:
    """One closed-loop trial, phase by phase (see the module docstring)."""

    def __init__(self, ctl: Controller, cfg: RunConfig):
        require("a MuJoCo trial", "mujoco")
        import mujoco
        check_config(ctl, cfg)
        self.mj = mujoco
        self.ctl, self.cfg = ctl, cfg
        self.net = ctl.compiled
        self.direction = ctl.directions.get(cfg.behaviour, 1)
        robot = ctl.robot
        self.model, self.scene = build_scene(robot.model_dir, cfg.scene, cfg.slope_deg,
                                             self.direction)
        self.binding = bind(robot, self.net, self.model, robot.model_dir + "/scene.xml")
        root_j = root_joint(self.model)
        self.root = int(self.model.jnt_qposadr[root_j])
        self.root_body = int(self.model.jnt_bodyid[root_j])
        self.perturbation = draw(cfg.seed, cfg.nominal, len(self.binding.joint_names),
                                 self.model.nu)
        apply_physics(self.model, self.perturbation, self.root_body)
        self.data = mujoco.MjData(self.model)
        self.inputs = dict(self.net.behaviours[cfg.behaviour])
        self.legs = legs(self.model)
        self.yaw0 = 0.0
        self.ball_q = None

    # 1. the network alone ----------------------------------------------------------------------
    def warm_up(self) -> None:
        self.engine = Engine(self.net, inputs=self.inputs)
        self.engine.advance(self.cfg.warmup_steps + self.perturbation.cpg_extra_steps)

    # 2. the pose: the gait's, at the phase the warm-up reached ----------------------------------
    def place(self) -> None:
        model, data, p, root = self.model, self.data, self.perturbation, self.root
        self.start_cmd = self.binding.ctrl(self.engine.outputs)
        self.yaw0 = math.radians(p.yaw_deg)
        data.qpos[root:root + 3] = [0, 0, 0.2]
        data.qpos[root + 3:root + 7] = _yaw_quat(self.yaw0)
        noise = np.radians(np.array(p.joint_offsets_deg))
        data.qpos[self.binding.qpos_adr] = self.start_cmd + noise
        self.mj.mj_kinematics(model, data)
        feet = [model.geom(f"{leg}_foot").id for leg in self.legs]
        lowest = min(data.geom_xpos[g][2] - model.geom_size[g][0] for g in feet)
        data.qpos[root + 2] -= lowest - 0.0005
        if self.scene.has_ball:
            self.ball_q = model.joint("ball").qposadr[0]
            self._place_ball(p.ball_lateral_m)
        data.ctrl[:] = self.start_cmd
        self.mj.mj_forward(model, data)

    def _place_ball(self, lateral: float) -> None:
        """Slide the ball in from behind (-x) until it first touches the robot."""
        model, data, q = self.model, self.data, self.ball_q
        ball_geom = model.geom("ball").id
        robot_bodies = {b for b in range(model.nbody)
                        if int(model.body_rootid[b]) == self.root_body}
        self.mj.mj_kinematics(model, data)
        rear = min(data.geom_xpos[g][0] - model.geom_rbound[g] for g in range(model.ngeom)
                   if model.geom_bodyid[g] in robot_bodies)
        x = rear - BALL_RADIUS - 0.03
        for _ in range(400):
            data.qpos[q:q + 7] = [x, lateral, BALL_RADIUS + 0.0005, 1, 0, 0, 0]
            self.mj.mj_forward(model, data)
            touching = any(
                ball_geom in (c.geom1, c.geom2) and
                model.geom_bodyid[c.geom2 if c.geom1 == ball_geom else c.geom1] in robot_bodies
                for c in data.contact[:data.ncon])
            if touching:
                return
            x += 0.001
        raise SimulationError(0.0, "could not place the ball against the robot")

    # 3. settle, holding the pose -----------------------------------------------------------------
    def settle(self) -> None:
        dt = self.model.opt.timestep
        self.mj.mj_step(self.model, self.data, nstep=max(1, round(self.cfg.settle_s / dt)))
        self.check_state(-self.cfg.settle_s)

    # 4. the closed loop --------------------------------------------------------------------------
    def recorder(self) -> Recorder:
        rec = Recorder()
        b, model = self.binding, self.model
        rec.values(["t"])
        rec.qpos(["x", "y", "z", "qw", "qx", "qy", "qz"], range(self.root, self.root + 7))
        self.signal_cols = rec.values([f"signal_{s.name}" for s in b.signals])
        self.behaviour_col = rec.values(["behaviour"]).start
        rec.qpos([f"angle_{j}" for j in b.joint_names], b.qpos_adr)
        self.cmd_cols = rec.values([f"cmd_{j}" for j in b.joint_names])
        rec.sensors([f"ground_{leg}" for leg in self.legs],
                    [model.sensor(f"{leg}_ground").adr[0] for leg in self.legs])
        if self.ball_q is not None:
            rec.sensors([f"ball_{leg}" for leg in self.legs] + ["ball_body"],
                        [model.sensor(f"{leg}_ball").adr[0] for leg in self.legs]
                        + [model.sensor("body_ball").adr[0]])
            rec.qpos(["ball_x", "ball_y", "ball_z"], range(self.ball_q, self.ball_q + 3))
        return rec

    def check_state(self, t: float) -> None:
        check_state(self.model, self.data, t)

    def loop(self) -> RunResult:
        mj, model, data, cfg = self.mj, self.model, self.data, self.cfg
        net, binding, engine = self.net, self.binding, self.engine
        rate = net.rate_hz
        ticks = int(round(cfg.duration_s * rate))
        period, dt = 1.0 / rate, model.opt.timestep
        sd = data.sensordata
        signal_names = [s.name for s in binding.signals]
        behaviours = list(net.behaviours)
        signals = SignalFilter([s.lowpass for s in binding.signals])
        switcher = Switcher(self.ctl.switches if cfg.switches else (), signal_names,
                            cfg.behaviour)
        noise_sd = self.perturbation.signal_noise_sd
        noise = self.perturbation.sensor_noise()
        fed_from = [signal_names.index(sig) for sig in binding.input_signals]
        inputs = self.inputs
        switches: list[dict] = []
        outside, outside_max = 0, 0.0  # motor outputs beyond [-1, 1]
        rec = self.recorder()
        rec.allocate(ticks + 1)
        t_sim0 = data.time
        substep_edges = [round(k * period / dt) for k in range(ticks + 1)]
        frame_next = 0.0

        def record(k: int, cmd: np.ndarray) -> None:
            row = rec.gather(k, data.qpos, sd)
            row[0] = data.time - t_sim0
            row[self.cmd_cols] = cmd
            for i, v in enumerate(signals.values):
                row[self.signal_cols.start + i] = v if v is not None else np.nan
            row[self.behaviour_col] = behaviours.index(switcher.current)

        record(0, data.ctrl.copy())
        start_state = np.empty(mj.mj_stateSize(model, mj.mjtState.mjSTATE_FULLPHYSICS))
        mj.mj_getState(model, data, start_state, mj.mjtState.mjSTATE_FULLPHYSICS)
        loop_started = time.perf_counter()
        for k in range(ticks):
            raw = [signal_value(slot, sd) for slot in binding.signals]
            if noise_sd:
                raw = [x + noise_sd * float(noise.standard_normal()) for x in raw]
            filtered = signals.update(raw)
            before = switcher.current
            target = switcher.update(filtered)
            if target is not None:
                rule = switcher.fired
                switches.append({"time_s": round(data.time - t_sim0, 6), "from": before,
                                 "to": target, "signal": rule.signal,
                                 "threshold": rule.above if rule.above is not None
                                 else rule.below})
                inputs = dict(net.behaviours[target])
                engine.set_inputs(inputs)
            if binding.input_neurons:
                fed = dict(inputs)
                for name, i in zip(binding.input_neurons, fed_from):
                    fed[name] = filtered[i]
                engine.set_inputs(fed)
            outputs = engine.step()
            motor = outputs[binding.motor_index]
            worst = float(np.abs(motor).max()) if len(motor) else 0.0
            if worst > 1.0 + 1e-9:  # outside the range the binding maps onto the joints
                if not np.isfinite(worst):
                    bad = binding.motor_names[int(np.argmax(~np.isfinite(motor)))]
                    raise SimulationError(data.time - t_sim0, f"motor neuron {bad!r} output "
                                          "is not finite")
                outside += 1
                outside_max = max(outside_max, worst)
            cmd = binding.ctrl_offset + binding.ctrl_scale * motor  # = binding.ctrl(outputs)
            data.ctrl[:] = cmd
            n_sub = substep_edges[k + 1] - substep_edges[k]
            if cfg.frame_callback is None:
                mj.mj_step(model, data, nstep=n_sub)
            else:  # stop at every frame time; splitting nstep leaves the physics unchanged
                done = 0
                while done < n_sub:
                    now = data.time - t_sim0
                    if now >= frame_next - 1e-9:
                        cfg.frame_callback(model, data)
                        frame_next += 1.0 / cfg.frame_rate
                    until = min(n_sub - done, max(1, round((frame_next - now) / dt)))
                    mj.mj_step(model, data, nstep=until)
                    done += until
            self.check_state(data.time - t_sim0)
            record(k + 1, cmd)
            if cfg.progress is not None and (k % 150 == 0 or k == ticks - 1):
                cfg.progress((k + 1) / ticks)
        loop_wall = time.perf_counter() - loop_started
        metrics = measure(rec, self.scene, switches, behaviour=cfg.behaviour,
                          scene_name=cfg.scene, seed=cfg.seed, direction=self.direction,
                          yaw0=self.yaw0, rate=rate, legs=self.legs)
        metrics["motor_outputs_outside_range"] = {"ticks": outside, "max_abs": outside_max}
        metrics["switches_enabled"] = cfg.switches
        metrics["perturbation"] = self.perturbation.record(
            binding.joint_names, [model.actuator(a).name for a in range(model.nu)])
        substeps = tuple(substep_edges[k + 1] - substep_edges[k] for k in range(ticks))
        return RunResult(metrics, rec.columns, rec.series, switches, binding.joint_names,
                         self.scene, loop_wall, start_state, substeps)


def simulate_robot(controller, cfg: RunConfig) -> RunResult:
    """One trial; `controller` is a `Controller` or a loaded `netspec.Network`."""
    ctl = controller if isinstance(controller, Controller) else Controller.of(controller)
    trial = Trial(ctl, cfg)
    trial.warm_up()
    trial.place()
    trial.settle()
    return trial.loop()


def check_state(model, data, t: float) -> None:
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
