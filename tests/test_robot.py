"""The MuJoCo side: model folders, scenes, the binding's checks and short closed-loop runs."""

import json
from pathlib import Path

import mujoco
import numpy as np
import pytest

from netspec.cli import main
from netspec.diagnostics import NetspecError
from netspec.engine import Engine
from netspec.pipeline import load
from netspec.robot.metrics import path_drift
from netspec.robot.scenes import SCENES, build_scene, uphill_distance
from netspec.robot.trial import (
    Controller,
    RunConfig,
    SimulationError,
    Trial,
    check_state,
    simulate_robot,
)

ROOT = Path(__file__).resolve().parent.parent
NET = ROOT / "networks" / "dung_beetle.yaml"
MODEL = ROOT / "models" / "dung_beetle"


@pytest.fixture(scope="module")
def beetle():
    return load(NET)


def test_model_folders_follow_menagerie_conventions():
    """Each models/<robot>/ holds <robot>.xml, scene.xml and README.md."""
    folders = [p for p in (ROOT / "models").iterdir() if p.is_dir()]
    assert folders
    for folder in folders:
        for name in (f"{folder.name}.xml", "scene.xml", "README.md"):
            assert (folder / name).is_file(), f"{folder.name}/ lacks {name}"


def test_every_mjcf_file_compiles():
    for xml in (ROOT / "models").rglob("*.xml"):
        mujoco.MjModel.from_xml_path(str(xml))


def test_robot_numbers():
    m = mujoco.MjModel.from_xml_path(str(MODEL / "scene.xml"))
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    assert m.nu == 18 and m.njnt == 19
    robot_mass = m.body_subtreemass[m.body("body").id]
    assert robot_mass == pytest.approx(1.1, abs=0.01)
    body = m.geom("body").size
    assert list(body * 2) == pytest.approx([0.186, 0.103, 0.043])
    for leg in ("FL", "ML", "HL", "FR", "MR", "HR"):
        for j in ("BC", "CF", "FT"):
            assert m.actuator(f"{leg}_{j}").trnid[0] == m.joint(f"{leg}_{j}").id


def test_joint_signs_mean_the_same_on_both_sides():
    """BC + moves the foot forward, CF + lifts the femur, on the left and on the right."""
    m = mujoco.MjModel.from_xml_path(str(MODEL / "scene.xml"))
    d = mujoco.MjData(m)
    for leg in ("FL", "FR", "HL", "HR"):
        foot = m.geom(f"{leg}_foot").id
        mujoco.mj_resetData(m, d)
        mujoco.mj_kinematics(m, d)
        x0 = d.geom_xpos[foot].copy()
        d.qpos[m.joint(f"{leg}_BC").qposadr[0]] = 0.3
        mujoco.mj_kinematics(m, d)
        assert d.geom_xpos[foot][0] > x0[0] + 0.01
        d.qpos[m.joint(f"{leg}_BC").qposadr[0]] = 0.0
        d.qpos[m.joint(f"{leg}_CF").qposadr[0]] = 0.3
        mujoco.mj_kinematics(m, d)
        assert d.geom_xpos[foot][2] > x0[2] + 0.01


@pytest.mark.parametrize("scene", SCENES)
@pytest.mark.parametrize("slope", [0.0, 15.0, 30.0])
def test_every_scene_compiles_and_steps_without_warnings(scene, slope):
    model, info = build_scene(MODEL, scene, slope, -1)
    data = mujoco.MjData(model)
    mujoco.mj_resetData(model, data)
    mujoco.mj_step(model, data, nstep=500)
    assert not data.warning.number.any()
    assert np.isfinite(data.qpos).all()
    assert (info.ramp_foot_x is not None) == (scene.endswith("slope") and slope > 0)


def test_ramp_geometry_and_uphill_distance():
    model, info = build_scene(MODEL, "ball_slope", 20.0, -1)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    ramp = model.geom("ramp").id
    # the ramp's top surface at 1 m up the slope is 1 m * sin(20 deg) high
    th = np.radians(20)
    u = np.array([-np.cos(th), 0, np.sin(th)])
    p = np.array([info.ramp_foot_x, 0, 0]) + 1.0 * u
    normal = np.array([np.sin(th), 0, np.cos(th)])
    centre = p + normal * 0.065
    assert uphill_distance(info, centre) == pytest.approx(1.0, abs=1e-9)
    size = model.geom_size[ramp]
    assert size[1] * 2 == 6.0  # wide enough that a curving path cannot go round it
    assert uphill_distance(info, [info.ramp_foot_x + 0.3, 0, 0.065]) == 0.0


def write_variant(tmp_path, old, new):
    text = NET.read_text().replace(old, new)
    assert text != NET.read_text()
    p = tmp_path / "beetle.yaml"
    p.write_text(text.replace("../models/dung_beetle", str(MODEL)).replace(
        "file: modules/", f"file: {ROOT / 'networks' / 'modules'}/"))
    return p


def run_error(path, **kw):
    cfg = RunConfig(behaviour="forward_walking", duration_s=1.0, **kw)
    with pytest.raises(NetspecError) as exc:
        simulate_robot(load(path), cfg)
    return exc.value.diagnostics


def test_unknown_actuator_names_both_sides(tmp_path):
    p = write_variant(tmp_path, "FL_BC: {actuator: FL_BC,", "FL_BC: {actuator: FL_BCX,")
    (d,) = [d for d in run_error(p) if d.code == "unknown-actuator"]
    assert "robot.motors.FL_BC" in d.message and "'FL_BCX'" in d.message
    assert d.hint.startswith("did you mean 'FL_BC'") and d.span.line > 1


def test_range_outside_joint_limits(tmp_path):
    p = write_variant(tmp_path, "FL_BC: {actuator: FL_BC, range_deg: [-20, 70]}",
                      "FL_BC: {actuator: FL_BC, range_deg: [-40, 70]}")
    (d,) = [d for d in run_error(p) if d.code == "range-outside-joint"]
    assert "[-40, 70]" in d.message and "'FL_BC'" in d.message and "[-20, 70]" in d.message


def test_unknown_sensor(tmp_path):
    p = write_variant(tmp_path, "sensor: body_xaxis", "sensor: body_xaxes")
    (d,) = [d for d in run_error(p) if d.code == "unknown-sensor"]
    assert "did you mean 'body_xaxis'" in d.hint


def test_unbound_motor_neuron_is_a_check_error(tmp_path, capsys):
    p = write_variant(tmp_path, "    HR_FT: {actuator: HR_FT, range_deg: [0, 150]}\n", "")
    assert main(["check", str(p)]) == 1
    err = capsys.readouterr().err
    assert "error[unbound-motor]" in err and "'HR_FT'" in err


def test_switch_with_unknown_signal_is_a_check_error(tmp_path, capsys):
    p = write_variant(tmp_path, "signal: BS,", "signal: BZ,")
    assert main(["check", str(p)]) == 1
    assert "unknown-signal" in capsys.readouterr().err


def test_unstable_state_is_reported_with_the_time():
    m = mujoco.MjModel.from_xml_path(str(MODEL / "scene.xml"))
    d = mujoco.MjData(m)
    d.qvel[0] = np.nan
    with pytest.raises(SimulationError, match="at t = 1.500 s: non-finite"):
        check_state(m, d, 1.5)


def test_forward_and_backward_walking_travel_the_right_way(beetle):
    fwd = simulate_robot(beetle, RunConfig("forward_walking", duration_s=12)).metrics
    bwd = simulate_robot(beetle, RunConfig("backward_walking", duration_s=12)).metrics
    assert fwd["distance_x_m"] > 0.1 and not fwd["fell"] and fwd["success"]
    assert bwd["distance_x_m"] < -0.1 and not bwd["fell"] and bwd["success"]
    assert fwd["lateral_deviation_max_m"] < 0.05
    assert 0 <= fwd["lateral_drift_m"] <= fwd["lateral_deviation_max_m"] * 2


def test_a_trial_starts_in_the_gait_pose_the_warm_up_reached(beetle):
    """t = 0 holds the network's own command after the warm-up (no standing posture blended
    in): the joints there, the left and right legs of a pair apart as the tripod has them."""
    cfg = RunConfig("forward_walking", duration_s=1, nominal=True)
    r = simulate_robot(beetle, cfg)
    ctl = Controller.of(beetle)
    engine = Engine(ctl.compiled, inputs=ctl.compiled.behaviours["forward_walking"])
    engine.advance(cfg.warmup_steps)  # nominal: no seed-drawn extra steps
    expected = Trial(ctl, cfg).binding.ctrl(engine.outputs)
    cols = r.columns
    held = r.series[0, [cols.index(f"cmd_{j}") for j in r.joint_names]]
    angles = r.series[0, [cols.index(f"angle_{j}") for j in r.joint_names]]
    np.testing.assert_allclose(held, expected, atol=1e-12)
    assert np.degrees(np.abs(angles - held)).max() < 2.0   # the settle held the pose
    fl, fr = (r.series[0, cols.index(f"cmd_{leg}_BC")] for leg in ("FL", "FR"))
    assert abs(np.degrees(fl - fr)) > 5.0


def test_path_drift_leaves_out_the_sway_of_the_steps():
    """A body that sways 2 cm to each side every 5.8 s has drifted nowhere; one that also
    heads 1 deg off has drifted ~4.4 cm in 2.5 m, whatever the phase of the sway."""
    t = np.arange(0, 120, 1 / 15)
    sway = 0.02 * np.sin(2 * np.pi * t / 5.8 + 0.7)
    assert path_drift(t, sway) < 0.002
    heading = 0.025 * t * np.tan(np.radians(1.0))  # 2.5 m in 120 s
    assert path_drift(t, sway + heading) == pytest.approx(heading[-1], rel=0.05)
    assert path_drift(t, -(sway + heading)) == pytest.approx(heading[-1], rel=0.05)
    assert path_drift(t[:1], sway[:1]) == 0.0


def test_ball_on_a_slope_switches_to_slope_rolling(beetle):
    # the nominal robot reaches the ramp foot and switches ~35 s in; 50 s sees the ball go up
    r = simulate_robot(beetle, RunConfig("ball_rolling_flat", scene="ball_slope",
                                         slope_deg=15, duration_s=50, nominal=True))
    m = r.metrics
    (sw,) = m["behaviour_switches"]
    assert sw["to"] == "ball_rolling_slope" and sw["signal"] == "BS"
    assert m["switch_count"] == 1 and m["first_switch_s"] == sw["time_s"]
    assert m["ball_displacement_m"] > 0.2 and not m["fell"] and m["ball_uphill_m"] > 0.0
    # the rule as declared: BS above the threshold for the 15 steps up to the switch, and the
    # slope behaviour's index in the series from then on. Row j records the filtered signal
    # the loop read at step j - 1; the switch at step k (time t[k]) read row k + 1's value.
    t, bs = r.series[:, r.columns.index("t")], r.series[:, r.columns.index("signal_BS")]
    k = int(np.searchsorted(t, sw["time_s"] - 1e-9))
    assert (bs[k - 13:k + 2] > sw["threshold"]).all() and not bs[k - 14] > sw["threshold"]
    behaviour = r.series[:, r.columns.index("behaviour")]
    slope = list(beetle.behaviours).index("ball_rolling_slope")
    assert (behaviour[k + 1:] == slope).all() and (behaviour[:k - 1] != slope).all()


def test_the_switch_follows_the_threshold(beetle):
    """A threshold above anything BS reaches on level ground: no switch there."""
    high = load(NET, {"bs_threshold": 20.0})
    m = simulate_robot(high, RunConfig("ball_rolling_flat", scene="ball_flat",
                                       duration_s=30, nominal=True)).metrics
    assert m["behaviour_switches"] == [] and m["ball_displacement_m"] > 0.2
    assert m["switch_count"] == 0 and m["first_switch_s"] is None


def test_the_paper_contact_pattern_hind_and_middle_legs_on_the_ball(beetle):
    # 30 s: the first strokes from the start pose hold the ball less (MR 27 % over 20 s)
    m = simulate_robot(beetle, RunConfig("ball_rolling_flat", scene="ball_flat",
                                         duration_s=30, nominal=True)).metrics
    on = m["leg_on_ball_fraction"]
    assert min(on["HL"], on["HR"], on["ML"], on["MR"]) >= 0.3
    assert max(on["FL"], on["FR"]) <= 0.05
    assert m["duty_factor"]["ML"] <= 0.05 and m["duty_factor"]["FL"] >= 0.3  # front legs walk


def test_same_seed_same_metrics_other_seed_differs(beetle):
    a = simulate_robot(beetle, RunConfig("forward_walking", duration_s=5, seed=3))
    b = simulate_robot(beetle, RunConfig("forward_walking", duration_s=5, seed=3))
    c = simulate_robot(beetle, RunConfig("forward_walking", duration_s=5, seed=4))
    assert a.metrics == b.metrics
    assert a.series.tobytes() == b.series.tobytes()
    assert a.metrics["distance_x_m"] != c.metrics["distance_x_m"]


def test_run_cli_writes_a_fresh_directory(tmp_path, capsys):
    out = tmp_path / "run"
    video = tmp_path / "run.mp4"
    assert main(["run", str(NET), "--duration", "2", "--out", str(out), "--video",
                 str(video)]) == 0
    metrics = json.loads((out / "metrics.json").read_text())
    for key in ("behaviour", "scene", "slope_deg", "duration_s", "seed", "distance_x_m",
                "speed_m_s", "lateral_deviation_max_m", "fell", "ball_displacement_m",
                "ball_uphill_m", "success", "behaviour_switches"):
        assert key in metrics
    assert metrics["behaviour"] == "forward_walking" and metrics["scene"] == "flat"
    assert metrics["ball_displacement_m"] is None
    for name in ("timeseries.csv", "trajectory.png", "joints.png", "manifest.json"):
        assert (out / name).stat().st_size > 1000
    header = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert "angle_deg_FL_BC" in header and "ground_HR" in header
    assert video.read_bytes()[4:8] == b"ftyp" and video.stat().st_size > 10_000
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["mujoco"] == "4.0.1" and len(manifest["network_sha256"]) == 64
    # a second run into the same directory is refused, and changes nothing
    before = (out / "metrics.json").read_bytes()
    assert main(["run", str(NET), "--duration", "1", "--out", str(out)]) == 1
    assert "output-exists" in capsys.readouterr().err
    assert (out / "metrics.json").read_bytes() == before


def test_run_cli_ball_scene_plots_inclination(tmp_path, capsys):
    out = tmp_path / "ball"
    assert main(["run", str(NET), "--behaviour", "ball_rolling_flat", "--scene", "ball_slope",
                 "--slope-deg", "10", "--duration", "3", "--out", str(out)]) == 0
    assert (out / "inclination.png").stat().st_size > 1000
    m = json.loads((out / "metrics.json").read_text())
    assert m["ball_uphill_m"] is not None and m["slope_deg"] == 10


@pytest.mark.parametrize("args,code", [
    (["--scene", "ballflat"], "unknown-scene"),
    (["--behaviour", "walk"], "unknown-behaviour"),
])
def test_run_cli_mistakes(tmp_path, capsys, args, code):
    """Option values the network or the scene list refuses: usage errors (exit 2)."""
    assert main(["run", str(NET), "--out", str(tmp_path / "x"), *args]) == 2
    err = capsys.readouterr().err
    assert f"error[{code}]" in err and "Traceback" not in err
    assert not (tmp_path / "x").exists()


@pytest.mark.parametrize("args", [["--slope-deg", "45", "--scene", "slope"],
                                  ["--duration", "0"], ["--duration", "nan"],
                                  ["--seed", "-1"]])
def test_run_cli_bad_option_values_are_usage_errors(tmp_path, capsys, args):
    with pytest.raises(SystemExit) as exc:
        main(["run", str(NET), "--out", str(tmp_path / "x"), *args])
    assert exc.value.code == 2
    assert "error: argument" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def test_network_without_robot_cannot_run(tmp_path, capsys):
    assert main(["run", str(ROOT / "networks" / "so2_oscillator.yaml"), "--out",
                 str(tmp_path / "x")]) == 1
    assert "no-robot" in capsys.readouterr().err


def test_viewer_without_a_display_is_refused(tmp_path, capsys, monkeypatch):
    """The passive viewer would end the process with no display: refuse it first."""
    monkeypatch.delenv("DISPLAY", raising=False)
    assert main(["run", str(NET), "--viewer", "--duration", "1", "--out",
                 str(tmp_path / "v")]) == 1
    err = capsys.readouterr().err
    assert "error[no-display]" in err and "--video" in err


def test_video_frames_do_not_change_the_physics(beetle):
    frames = []
    cfg = RunConfig("forward_walking", duration_s=2, frame_callback=lambda m, d: frames.append(
        d.time))
    with_video = simulate_robot(beetle, cfg)
    plain = simulate_robot(beetle, RunConfig("forward_walking", duration_s=2))
    assert with_video.series.tobytes() == plain.series.tobytes()
    assert len(frames) == 60  # 30 frames per second of closed loop


def test_another_robot_is_another_yaml_and_mjcf(tmp_path, capsys):
    """Nothing in the run loop is beetle-specific: a 4-legged test robot runs too."""
    net = ROOT / "tests" / "data" / "quadruped" / "trot.yaml"
    loaded = load(net)
    m = simulate_robot(loaded, RunConfig("trot", duration_s=3)).metrics
    assert sorted(m["duty_factor"]) == ["LF", "LH", "RF", "RH"]
    assert not m["fell"] and abs(m["distance_x_m"]) > 0.01
    ball = simulate_robot(loaded, RunConfig("trot", scene="ball_flat", duration_s=2)).metrics
    assert sorted(ball["leg_on_ball_fraction"]) == ["LF", "LH", "RF", "RH"]
    out = tmp_path / "q"
    assert main(["run", str(net), "--duration", "2", "--out", str(out)]) == 0
    assert (out / "joints.png").stat().st_size > 1000
