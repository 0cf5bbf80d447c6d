"""What a trial measured: metrics from its time series, as plain JSON-able data.

Contract: `measure(rec, scene, switches, ...)` reads the recorded columns by name and returns
the metrics dict of docs/running.md (distance, speed, lateral deviation and drift, fall, duty
factors and, in ball scenes, ball travel, uphill distance, contacts per leg, stuck, success).
The thresholds that define a fall, a stuck ball and success are the constants below. numpy
only.
"""

from __future__ import annotations

import math

import numpy as np

from .record import Recorder
from .scenes import BALL_RADIUS, SceneInfo, uphill_distance

FALL_HEIGHT = 0.02       # body centre below this (m): fallen
FALL_TILT = 45.0         # |roll| or |pitch| above this (deg, relative to the ground): fallen
OFF_BALL_S = 3.0         # no robot-ball contact for this long: fell from the ball
BALL_FAR = 0.35          # robot-ball distance above this (m): fell from the ball
STUCK_WINDOW_S = 20.0    # the ball moving less than STUCK_MOVE in such a window: stuck
STUCK_MOVE = 0.01
UPHILL_SUCCESS = 0.5     # on a ramp, the ball must end at least this far up it (m)
WALK_SUCCESS = 0.05      # walking must travel at least this far the intended way (m)


def flat(metrics: dict, prefix: str = "") -> dict[str, float | bool | None]:
    """The numbers of a metrics dict by name, nested ones dotted (`leg_on_ball_fraction.HL`),
    as objective expressions and experiment summaries name them; null stays None (undefined in
    this trial); text and lists are left out."""
    out: dict = {}
    for key, value in metrics.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flat(value, name + "."))
        elif value is None or isinstance(value, (bool, int, float)):
            out[name] = value
    return out


def euler(q) -> tuple[float, float, float]:
    """Roll, pitch (nose down positive), yaw in degrees from a unit quaternion (w, x, y, z)."""
    w, x, y, z = q
    roll = math.degrees(math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)))
    # a positive rotation about y tips the nose down in a z-up, x-forward frame
    pitch = math.degrees(math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x)))))
    yaw = math.degrees(math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))
    return roll, pitch, yaw


def path_drift(t: np.ndarray, lateral: np.ndarray) -> float:
    """How far sideways the path went over the run, without the sway of the steps: the change
    of a least-squares straight line through the lateral position over time (m, >= 0)."""
    if len(t) < 2 or t[-1] <= t[0]:
        return 0.0
    slope = np.polyfit(t, lateral, 1)[0]
    return float(abs(slope) * (t[-1] - t[0]))


def measure(rec: Recorder, scene: SceneInfo, switches: list[dict], *, behaviour: str,
            scene_name: str, seed: int, direction: int, yaw0: float, rate: float,
            legs: list[str]) -> dict:
    xy = rec.columns_of(["x", "y"])
    heading = np.array([math.cos(yaw0), math.sin(yaw0)])
    lateral_axis = np.array([-heading[1], heading[0]])
    disp = xy - xy[0]
    along = disp @ heading
    lateral = disp @ lateral_axis
    t = rec.column("t")
    duration = t[-1]
    quats = rec.columns_of(["qw", "qx", "qy", "qz"])
    eul = np.array([euler(q) for q in quats[:: max(1, int(rate // 3))]])
    z = rec.column("z")
    slope = scene.slope_deg
    fell = bool(z.min() < FALL_HEIGHT or np.abs(eul[:, 0]).max() > FALL_TILT or
                np.abs(eul[:, 1]).max() > FALL_TILT + slope)
    metrics = {
        "behaviour": behaviour,
        "scene": scene_name,
        "slope_deg": scene.slope_deg if scene.ramp_foot_x is not None else 0.0,
        "duration_s": round(float(duration), 6),
        "seed": seed,
        "distance_x_m": float(along[-1]),
        "speed_m_s": float(along[-1] / duration) if duration else 0.0,
        "lateral_deviation_max_m": float(np.abs(lateral).max()),
        "lateral_drift_m": path_drift(t, lateral),
        "fell": fell,
        "ball_displacement_m": None,
        "ball_uphill_m": None,
        "success": False,
        "behaviour_switches": switches,
        "first_switch_s": switches[0]["time_s"] if switches else None,
        "switch_count": len(switches),
    }
    ground = rec.columns_of([f"ground_{leg}" for leg in legs]) > 0
    metrics["duty_factor"] = {leg: float(ground[1:, i].mean()) for i, leg in enumerate(legs)}
    metrics["final_yaw_change_deg"] = float((eul[-1, 2] - math.degrees(yaw0) + 180) % 360 - 180)
    if not scene.has_ball:
        metrics["success"] = bool(not fell and direction * along[-1] >= WALK_SUCCESS)
        return metrics
    ball = rec.columns_of(["ball_x", "ball_y", "ball_z"])
    bdisp = (ball[:, :2] - ball[0, :2]) @ heading * direction
    contact = rec.columns_of([f"ball_{leg}" for leg in legs] + ["ball_body"]).max(axis=1) > 0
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
        "leg_on_ball_fraction": {leg: float((rec.column(f"ball_{leg}")[1:] > 0).mean())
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
