"""Scenes: a model folder's scene.xml plus, built with MjSpec, a ramp and a ball.

Contract: `build_scene(model_dir, scene, slope_deg, travel)` returns the compiled `MjModel` and a
frozen `SceneInfo` (where the ramp is, whether there is a ball). Scene names:

  flat        the model folder's scene.xml as it is
  slope       a ramp of `slope_deg` whose foot lies RAMP_GAP_WALK ahead in the travel direction
  ball_flat   flat ground and a ball (radius 0.065 m, 2.3 kg) behind the robot
  ball_slope  level ground first, then a ramp rising in the push direction, its foot
              RAMP_FOOT_BALL behind the body centre (about 0.15 m behind the ball), so the
              robot meets the slope on the way, as in the paper's Fig. 10

The ramp is a tilted box 4 m long and 6 m wide (wide enough that a curving path cannot go round
it) whose top face meets the floor along a line. mujoco is imported inside the functions, so
importing this module is cheap.

Model conventions (what makes a model folder runnable; docs/running.md): one free joint carries
the robot's root body; every foot is a geom `<leg>_foot` with a contact sensor `<leg>_ground`
(foot vs the world body). Ball scenes add, per leg, a sensor `<leg>_ball` (the leg's subtree vs
the ball) and `body_ball` (the root body's own geoms vs the ball).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

SCENES = ("flat", "slope", "ball_flat", "ball_slope")
BALL_RADIUS = 0.065
BALL_MASS = 2.3
RAMP_LENGTH, RAMP_WIDTH, RAMP_THICKNESS = 4.0, 6.0, 0.02
RAMP_GAP_WALK = 0.2
RAMP_FOOT_BALL = 0.40
MAX_SLOPE_DEG = 30.0


@dataclass(frozen=True)
class SceneInfo:
    name: str
    slope_deg: float
    has_ball: bool
    ramp_foot_x: float | None  # x of the line where the ramp meets the floor
    ramp_dir: int              # +1: rises towards +x; -1: towards -x


def build_scene(model_dir: str | Path, scene: str, slope_deg: float, travel: int):
    """Compile the scene; `travel` is +1 (forward) or -1 (backward) along the robot's x."""
    import mujoco
    if scene not in SCENES:
        raise ValueError(f"unknown scene {scene!r}; scenes: {', '.join(SCENES)}")
    spec = mujoco.MjSpec.from_file(str(Path(model_dir) / "scene.xml"))
    has_ball = scene.startswith("ball")
    ramp_foot = None
    ramp_dir = travel if scene == "slope" else -1
    if scene in ("slope", "ball_slope") and slope_deg > 0:
        ramp_foot = ramp_dir * (RAMP_GAP_WALK if scene == "slope" else RAMP_FOOT_BALL)
        add_ramp(spec, ramp_foot, ramp_dir, slope_deg)
    if has_ball:
        add_ball(spec, robot_legs(spec.compile()))
    return spec.compile(), SceneInfo(scene, slope_deg if ramp_foot is not None else 0.0,
                                     has_ball, ramp_foot, ramp_dir)


def add_ramp(spec, foot_x: float, direction: int, slope_deg: float) -> None:
    """A box whose top face rises from the line x = foot_x, towards `direction`."""
    import mujoco
    th = math.radians(slope_deg)
    # unit vector up the surface and the surface normal, in the x-z plane
    ux, uz = direction * math.cos(th), math.sin(th)
    nx, nz = -direction * math.sin(th), math.cos(th)
    half = RAMP_LENGTH / 2
    cx = foot_x + half * ux - RAMP_THICKNESS / 2 * nx
    cz = half * uz - RAMP_THICKNESS / 2 * nz
    # rotate about y so the box's x axis runs up the slope
    angle = -direction * th
    spec.worldbody.add_geom(
        name="ramp", type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[half, RAMP_WIDTH / 2, RAMP_THICKNESS / 2], pos=[cx, 0, cz],
        quat=[math.cos(angle / 2), 0, math.sin(angle / 2), 0], contype=1, conaffinity=14,
        friction=[1.0, 0.005, 0.0001], rgba=[0.62, 0.6, 0.52, 1])


def legs(model) -> list[str]:
    """Leg names, from the model's `<leg>_ground` contact sensors, in model order."""
    import mujoco
    names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_SENSOR, i) or ""
             for i in range(model.nsensor)]
    return [n[: -len("_ground")] for n in names if n.endswith("_ground")]


def root_joint(model) -> int:
    """The robot's free joint: the first free joint that is not the ball's."""
    import mujoco
    for j in range(model.njnt):
        if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE and \
                mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) != "ball":
            return j
    raise ValueError("the model has no free joint for the robot")


def robot_legs(model) -> dict[str, tuple[str, str]]:
    """leg -> (name of the leg's root body, name of the robot's root body)."""
    root = int(model.jnt_bodyid[root_joint(model)])
    out = {}
    for leg in legs(model):
        body = int(model.geom_bodyid[model.geom(f"{leg}_foot").id])
        while int(model.body_parentid[body]) != root:
            body = int(model.body_parentid[body])
        out[leg] = (model.body(body).name, model.body(root).name)
    return out


def add_ball(spec, leg_roots: dict[str, tuple[str, str]]) -> None:
    """The dung ball on a free joint, and contact sensors telling leg-on-ball from ground."""
    import mujoco
    body = spec.worldbody.add_body(name="ball", pos=[-0.5, 0, BALL_RADIUS])
    body.add_freejoint(name="ball")
    # condim 6 with rolling friction stands in for a soft ball on soil; priority 1 makes the
    # ball's friction govern leg-ball contacts (except the fork tibiae, priority 2)
    body.add_geom(name="ball", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[BALL_RADIUS, 0, 0],
                  mass=BALL_MASS, condim=6, priority=1, friction=[1.0, 0.005, 0.002],
                  contype=4, conaffinity=11, rgba=[0.45, 0.3, 0.18, 1])
    for leg, (leg_body, _) in leg_roots.items():
        spec.add_sensor(name=f"{leg}_ball", type=mujoco.mjtSensor.mjSENS_CONTACT,
                        objtype=mujoco.mjtObj.mjOBJ_XBODY, objname=leg_body,
                        reftype=mujoco.mjtObj.mjOBJ_GEOM, refname="ball", intprm=[1, 0, 1])
    roots = {root for _, root in leg_roots.values()}
    for root in roots:
        spec.add_sensor(name="body_ball", type=mujoco.mjtSensor.mjSENS_CONTACT,
                        objtype=mujoco.mjtObj.mjOBJ_BODY, objname=root,
                        reftype=mujoco.mjtObj.mjOBJ_GEOM, refname="ball", intprm=[1, 0, 1])


def uphill_distance(info: SceneInfo, ball_pos) -> float:
    """How far the ball's contact point lies up the ramp surface from its foot (0 below it)."""
    if info.ramp_foot_x is None:
        return 0.0
    th = math.radians(info.slope_deg)
    d = info.ramp_dir
    # contact point = centre - r * normal, then projected onto the up-slope direction
    px = ball_pos[0] + d * BALL_RADIUS * math.sin(th)
    pz = ball_pos[2] - BALL_RADIUS * math.cos(th)
    s = d * (px - info.ramp_foot_x) * math.cos(th) + pz * math.sin(th)
    return max(0.0, s)
