"""Seeded perturbations, --nominal, --no-switches, the segmented model and metric objectives."""

import json
import math
from dataclasses import replace
from pathlib import Path

import mujoco
import numpy as np
import pytest

from netspec.cli import main
from netspec.diagnostics import NetspecError
from netspec.pipeline import load, loads
from netspec.robot.metrics import flat
from netspec.robot.perturb import SIGNAL_NOISE_SD, apply_physics, draw
from netspec.robot.scenes import build_scene
from netspec.robot.trial import RunConfig, simulate_robot
from netspec.tune import _expression_score, objective_expression

ROOT = Path(__file__).resolve().parent.parent
NET = ROOT / "networks" / "dung_beetle.yaml"
MODEL = ROOT / "models" / "dung_beetle"


@pytest.fixture(scope="module")
def beetle():
    return load(NET)


def test_draws_are_reproducible_bounded_and_independent_per_stream():
    a, b, c = draw(7, False, 18, 18), draw(7, False, 18, 18), draw(8, False, 18, 18)
    assert a == b and a != c
    for p in (a, c):
        assert abs(p.yaw_deg) <= 3 and all(abs(x) <= 2 for x in p.joint_offsets_deg)
        assert 0.8 <= p.ground_friction_scale <= 1.2 and 0.8 <= p.ball_friction_scale <= 1.2
        assert 0.9 <= p.ball_mass_scale <= 1.1
        assert all(0.9 <= k <= 1.1 for k in p.servo_kp_scale)
        assert 0 <= p.cpg_extra_steps < 87 and p.signal_noise_sd == SIGNAL_NOISE_SD
    # the physics stream does not depend on how many joints the start stream drew
    assert draw(7, False, 12, 18).ground_friction_scale == a.ground_friction_scale
    n = draw(7, True, 18, 18)
    assert n.nominal and n.yaw_deg == 0 and n.servo_kp_scale == (1.0,) * 18
    assert n.signal_noise_sd == 0 and n.ground_friction_scale == 1.0
    assert replace(n, seed=0) == replace(draw(99, True, 18, 18), seed=0)


def test_physics_draws_scale_the_model_as_recorded():
    model, _ = build_scene(MODEL, "ball_slope", 10, -1)
    ref, _ = build_scene(MODEL, "ball_slope", 10, -1)
    p = draw(3, False, 18, model.nu)
    root = int(model.jnt_bodyid[0])
    apply_physics(model, p, root)
    floor, ball = model.geom("floor").id, model.geom("ball").id
    foot, tibia = model.geom("FL_foot").id, model.geom("HL_tibia").id
    g, b = p.ground_friction_scale, p.ball_friction_scale
    assert model.geom_friction[floor, 0] == pytest.approx(ref.geom_friction[floor, 0] * g)
    assert model.geom_friction[model.geom("ramp").id, 0] == pytest.approx(1.0 * g)
    assert model.geom_friction[foot, 0] == pytest.approx(ref.geom_friction[foot, 0] * g)
    # the gripping tibiae govern their ball contacts: they take the ball's factor
    assert model.geom_friction[tibia, 0] == pytest.approx(ref.geom_friction[tibia, 0] * b)
    assert model.geom_friction[ball, 0] == pytest.approx(ref.geom_friction[ball, 0] * b)
    bb = model.body("ball").id
    assert model.body_mass[bb] == pytest.approx(ref.body_mass[bb] * p.ball_mass_scale)
    for a, k in enumerate(p.servo_kp_scale):
        assert model.actuator_gainprm[a, 0] == pytest.approx(ref.actuator_gainprm[a, 0] * k)
        assert model.actuator_biasprm[a, 1] == pytest.approx(ref.actuator_biasprm[a, 1] * k)
        # the damping ratio kv / (2 sqrt(kp m)) is kept
        assert model.actuator_biasprm[a, 2] / math.sqrt(model.actuator_gainprm[a, 0]) == \
            pytest.approx(ref.actuator_biasprm[a, 2] / math.sqrt(ref.actuator_gainprm[a, 0]))


def test_nominal_ignores_the_seed_and_records_no_draws(beetle):
    cfg = dict(behaviour="ball_rolling_flat", scene="ball_flat", duration_s=3, nominal=True)
    a = simulate_robot(beetle, RunConfig(seed=1, **cfg))
    b = simulate_robot(beetle, RunConfig(seed=5, **cfg))
    assert np.array_equal(a.series, b.series, equal_nan=True)
    p = a.metrics["perturbation"]
    assert p["nominal"] and p["ground_friction_scale"] == 1.0 and p["signal_noise_sd"] == 0
    assert set(p["servo_kp_scale"]) == set(a.joint_names)


def test_seeded_trial_records_every_draw_and_repeats_bit_for_bit(beetle):
    cfg = dict(behaviour="ball_rolling_flat", scene="ball_flat", duration_s=3)
    a = simulate_robot(beetle, RunConfig(seed=4, **cfg))
    b = simulate_robot(beetle, RunConfig(seed=4, **cfg))
    c = simulate_robot(beetle, RunConfig(seed=4, nominal=True, **cfg))
    assert np.array_equal(a.series, b.series, equal_nan=True) and not np.array_equal(a.series, c.series, equal_nan=True)
    p, want = a.metrics["perturbation"], draw(4, False, 18, 18)
    assert p["ball_mass_scale"] == want.ball_mass_scale
    assert list(p["joint_offsets_deg"].values()) == list(want.joint_offsets_deg)
    assert p["cpg_extra_steps"] == want.cpg_extra_steps
    # BS sensor noise: the recorded (filtered) signal differs from the noiseless one's
    bs = a.columns.index("signal_BS")
    assert not np.allclose(a.series[5:, bs], c.series[5:, bs])


def test_no_switches_keeps_the_start_behaviour_on_a_ramp(beetle):
    on = simulate_robot(beetle, RunConfig("ball_rolling_slope", scene="ball_slope",
                                          slope_deg=20, duration_s=2, nominal=True))
    assert on.metrics["switches_enabled"] is True
    # a rule that fires at once: BS above -90 deg for one step
    text = NET.read_text().replace("above: bs_threshold, for_steps: 15",
                                   "above: -90, for_steps: 1")
    text = text.replace("../models/dung_beetle", str(MODEL)).replace(
        "file: modules/", f"file: {ROOT / 'networks' / 'modules'}/")
    eager = loads(text, str(ROOT / "networks" / "eager.yaml"))
    fired = simulate_robot(eager, RunConfig("ball_rolling_flat", scene="ball_flat",
                                            duration_s=1, nominal=True))
    held = simulate_robot(eager, RunConfig("ball_rolling_flat", scene="ball_flat",
                                           duration_s=1, nominal=True, switches=False))
    assert fired.metrics["switch_count"] == 1
    assert held.metrics["switch_count"] == 0 and held.metrics["switches_enabled"] is False
    col = held.columns.index("behaviour")
    assert set(held.series[:, col]) == {list(eager.behaviours).index("ball_rolling_flat")}


def test_run_cli_nominal_and_no_switches_reach_the_metrics(tmp_path):
    out = tmp_path / "r"
    assert main(["run", "--behaviour", "ball_rolling_flat", "--scene", "ball_slope",
                 "--slope-deg", "15", "--duration", "1", "--nominal", "--no-switches",
                 "--out", str(out)]) == 0
    m = json.loads((out / "metrics.json").read_text())
    man = json.loads((out / "manifest.json").read_text())
    assert m["perturbation"]["nominal"] and m["switches_enabled"] is False
    assert man["nominal"] is True and man["switches"] is False


def test_segmented_body_is_drawn_only_and_keeps_the_paper_box():
    m = mujoco.MjModel.from_xml_path(str(MODEL / "scene.xml"))
    hull = m.geom("body")
    assert list(hull.size * 2) == pytest.approx([0.186, 0.103, 0.043])
    for name in ("head", "thorax", "abdomen"):
        g = m.geom(name)
        assert g.contype[0] == 0 and g.conaffinity[0] == 0  # drawn, never touching
        # inside the paper's box
        assert abs(g.pos[0]) + g.size[0] <= 0.093 + 1e-9 and g.size[1] <= 0.0515 + 1e-9
    assert m.body_subtreemass[m.body("body").id] == pytest.approx(1.1, abs=0.01)
    # long hind and middle legs reach round the ball: femur + tibia of 17 and 16 cm
    for leg, longer_than in (("ML", 0.16), ("HL", 0.17)):
        femur = np.linalg.norm(m.body(f"{leg}_tibia").pos)
        tibia = np.linalg.norm(m.geom(f"{leg}_foot").pos)
        assert femur + tibia >= longer_than - 1e-3
    # the paper's colours: coxa yellow, femur blue, tibia purple, body brown
    r, g_, b, _ = m.geom("FL_femur").rgba
    assert b > r and b > g_
    r, g_, b, _ = m.geom("abdomen").rgba
    assert r > g_ > b


def test_flat_metrics_for_expressions():
    m = {"fell": True, "ball_uphill_m": None, "distance_x_m": -1.5, "behaviour": "x",
         "leg_on_ball_fraction": {"HL": 0.25}, "behaviour_switches": [{"time_s": 1}]}
    f = flat(m)
    assert f == {"fell": True, "ball_uphill_m": None, "distance_x_m": -1.5,
                 "leg_on_ball_fraction.HL": 0.25}
    assert _expression_score(m, "abs(distance_x_m) - fell + 2 * leg_on_ball_fraction.HL") \
        == pytest.approx(1.5 - 1 + 0.5)
    with pytest.raises(ValueError, match="ball_uphill_m"):
        _expression_score(m, "ball_uphill_m + 1")


def test_declared_objectives_are_found_and_bad_ones_located(beetle, tmp_path):
    name, text = objective_expression(beetle, "paper_rolling", "ball_slope")
    assert name == "paper_rolling" and "leg_on_ball_fraction.HL" in text
    assert objective_expression(beetle, None, "ball_flat") == ("ball", None)
    assert objective_expression(beetle, "a + 2 * b", "flat") == ("a + 2 * b", "a + 2 * b")
    with pytest.raises(NetspecError) as exc:
        objective_expression(beetle, "paper_rollin", "ball_slope")
    assert "paper_rolling" in exc.value.diagnostics[0].hint
    bad = NET.read_text().replace('straight_walking: "abs(', 'straight_walking: "abs((')
    p = tmp_path / "bad.yaml"
    p.write_text(bad.replace("../models/dung_beetle", str(MODEL)).replace(
        "file: modules/", f"file: {ROOT / 'networks' / 'modules'}/"))
    with pytest.raises(NetspecError) as exc:
        load(p)
    (d,) = exc.value.diagnostics
    line = next(i for i, t in enumerate(bad.splitlines(), 1) if "straight_walking:" in t)
    assert d.code == "bad-expression" and d.path == "objectives.straight_walking"
    assert d.span.line == line and d.span.col == 25


def test_tune_refuses_an_objective_naming_no_metric(tmp_path, capsys):
    rc = main(["tune", str(NET), "--behaviour", "ball_rolling_flat", "--scene", "ball_flat",
               "--objective", "ball_displacement_m - fel", "--duration", "1", "--seeds", "0",
               "--params", "g_roll_BC_front", "--generations", "1", "--popsize", "2",
               "--out", str(tmp_path / "t")])
    err = capsys.readouterr().err
    assert rc != 0 and "'fel' is not a metric" in err and "fell" in err
    assert not (tmp_path / "t").exists()


def test_network_errors_cross_process_boundaries_intact():
    """A worker's NetworkError unpickles with its records (a pool or Dask re-raises it)."""
    import pickle

    from netspec.diagnostics import Diagnostic, NetworkError, SourceSpan
    err = NetworkError([Diagnostic("bad-value", "no", SourceSpan("f.yaml", 3, 4), "a.b",
                                   hint="try 1")], dropped=2)
    back = pickle.loads(pickle.dumps(err))
    assert type(back) is NetworkError and back.diagnostics == err.diagnostics
    assert back.dropped == 2 and str(back) == str(err)
