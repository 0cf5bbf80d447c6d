"""Seeded perturbations of a trial: the start and the physics, drawn reproducibly from the seed.

Contract: `draw(seed, nominal, ...)` returns a frozen `Perturbation` (plain numbers; its
`record()` is the `perturbation` entry of metrics.json); `apply_physics(model, p, ...)` changes
the compiled MjModel in place before the trial starts. `nominal=True` draws nothing: every
factor 1, every offset 0, no sensor noise, so the seed changes nothing.

What a seed draws (uniform unless stated), each from its own stream of the seed so adding a
draw never shifts another:
  start   body yaw +-3 deg, every joint +-2 deg, the CPG phase (0..86 extra warm-up steps),
          the ball's lateral offset +-1 cm
  physics ground friction x U(0.8, 1.2): the floor, the ramp and every robot geom that walks
            or slides on them (feet, body hull), so each ground contact's mu scales by the
            factor (MuJoCo takes the larger mu of the two geoms of a contact);
          ball friction x U(0.8, 1.2): the ball and the geoms whose own mu governs their
            contacts with it (priority above the ball's: the gripping tibiae);
          ball mass x U(0.9, 1.1) (inertia scaled with it);
          servo kp x U(0.9, 1.1) per servo, damping scaled by sqrt so the damping ratio holds;
  sensor  Gaussian noise of SIGNAL_NOISE_SD (the signal's unit: deg for BS) on every raw
          signal value, each network step, before its low-pass filter
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

YAW_DEG, JOINT_DEG, CPG_STEPS, BALL_LATERAL_M = 3.0, 2.0, 87, 0.01
FRICTION, BALL_MASS, SERVO_KP = 0.2, 0.1, 0.1
SIGNAL_NOISE_SD = 0.5

_STREAMS = ("start", "physics", "sensor")


@dataclass(frozen=True)
class Perturbation:
    nominal: bool
    yaw_deg: float
    joint_offsets_deg: tuple[float, ...]
    cpg_extra_steps: int
    ball_lateral_m: float
    ground_friction_scale: float
    ball_friction_scale: float
    ball_mass_scale: float
    servo_kp_scale: tuple[float, ...]
    signal_noise_sd: float
    seed: int

    def sensor_noise(self) -> np.random.Generator:
        """The stream of sensor noise draws (fresh, so a trial always sees the same noise)."""
        return np.random.default_rng([self.seed, _STREAMS.index("sensor")])

    def record(self, joint_names, actuator_names) -> dict:
        return {
            "nominal": self.nominal,
            "yaw_deg": self.yaw_deg,
            "joint_offsets_deg": dict(zip(joint_names, self.joint_offsets_deg)),
            "cpg_extra_steps": self.cpg_extra_steps,
            "ball_lateral_m": self.ball_lateral_m,
            "ground_friction_scale": self.ground_friction_scale,
            "ball_friction_scale": self.ball_friction_scale,
            "ball_mass_scale": self.ball_mass_scale,
            "servo_kp_scale": dict(zip(actuator_names, self.servo_kp_scale)),
            "signal_noise_sd": self.signal_noise_sd,
        }


def draw(seed: int, nominal: bool, n_joints: int, n_servos: int) -> Perturbation:
    if nominal:
        return Perturbation(True, 0.0, (0.0,) * n_joints, 0, 0.0, 1.0, 1.0, 1.0,
                            (1.0,) * n_servos, 0.0, seed)
    start = np.random.default_rng([seed, _STREAMS.index("start")])
    phys = np.random.default_rng([seed, _STREAMS.index("physics")])

    def u(rng, half: float, size=None):
        return rng.uniform(-half, half, size)

    return Perturbation(
        nominal=False,
        yaw_deg=float(u(start, YAW_DEG)),
        joint_offsets_deg=tuple(float(x) for x in u(start, JOINT_DEG, n_joints)),
        cpg_extra_steps=int(start.integers(0, CPG_STEPS)),
        ball_lateral_m=float(u(start, BALL_LATERAL_M)),
        ground_friction_scale=float(1 + u(phys, FRICTION)),
        ball_friction_scale=float(1 + u(phys, FRICTION)),
        ball_mass_scale=float(1 + u(phys, BALL_MASS)),
        servo_kp_scale=tuple(float(1 + x) for x in u(phys, SERVO_KP, n_servos)),
        signal_noise_sd=SIGNAL_NOISE_SD,
        seed=seed,
    )


def apply_physics(model, p: Perturbation, root_body: int) -> None:
    """Scale frictions, the ball's mass and the servos of a compiled model, in place."""
    import mujoco
    if p.nominal:
        return
    world = [g for g in range(model.ngeom) if model.geom_bodyid[g] == 0]
    robot = [g for g in range(model.ngeom)
             if int(model.body_rootid[model.geom_bodyid[g]]) == root_body]
    ball_body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "ball")
    ball = [g for g in range(model.ngeom) if model.geom_bodyid[g] == ball_body] \
        if ball_body >= 0 else []
    ball_priority = max((int(model.geom_priority[g]) for g in ball), default=0)
    grips = {g for g in robot if int(model.geom_priority[g]) > ball_priority}
    # what touches the ground: colliding robot geoms that do not grip the ball
    ground_touching = [g for g in robot if g not in grips and
                       (model.geom_contype[g] or model.geom_conaffinity[g])]
    for g in world + ground_touching:
        model.geom_friction[g, 0] *= p.ground_friction_scale
    for g in ball + sorted(grips):
        model.geom_friction[g, 0] *= p.ball_friction_scale
    if ball_body >= 0:
        model.body_mass[ball_body] *= p.ball_mass_scale
        model.body_inertia[ball_body] *= p.ball_mass_scale
    for a, f in enumerate(p.servo_kp_scale):
        # position servo: force = kp (ctrl - q) - kv qdot; kv of a fixed damping ratio ~ sqrt(kp)
        model.actuator_gainprm[a, 0] *= f
        model.actuator_biasprm[a, 1] *= f
        model.actuator_biasprm[a, 2] *= math.sqrt(f)
