"""`netspec experiment`: a grid of trials on a process pool, resumable after kill -9, torn
lines rerun, expectations that fail the command, located errors in experiment files."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from netspec.cli import main
from netspec.experiments.runner import digest

ROOT = Path(__file__).resolve().parent.parent

TINY = """netspec-experiment: 1
name: tiny
network: {network}
duration_s: {duration}
grid:
  behaviour: [forward_walking, backward_walking]
  scene: [flat]
  slope_deg: [0, 10]
  seed: [0, 1, 2]
expect:
  - {{metric: success, fraction_at_least: 1.0}}
  - {{metric: distance_x_m, min_at_least: {least}, where: {{behaviour: forward_walking}}}}
"""


def experiment(tmp_path, duration=8, least=0.01, name="tiny.yaml") -> Path:
    # 8 s: the slow straight gait walks 7-10 cm in it, past success's 5 cm
    p = tmp_path / name
    p.write_text(TINY.format(network=ROOT / "networks" / "dung_beetle.yaml",
                             duration=duration, least=least))
    return p


def records(out: Path) -> list[dict]:
    return [json.loads(line) for line in (out / "trials.jsonl").read_text().splitlines()]


def test_pool_and_serial_give_the_same_results(tmp_path, capsys):
    exp = experiment(tmp_path)
    assert main(["experiment", str(exp), "--out", str(tmp_path / "a"), "--workers", "2"]) == 0
    assert main(["experiment", str(exp), "--out", str(tmp_path / "b"), "--workers", "1"]) == 0
    a, b = records(tmp_path / "a"), records(tmp_path / "b")
    assert len(a) == 6  # flat ignores the slope: 2 behaviours x 3 seeds
    assert digest(a) == digest(b)
    summary = json.loads((tmp_path / "a" / "summary.json").read_text())
    assert summary["passed"] and [c["n"] for c in summary["cells"]] == [3, 3]
    assert "| success fraction at least 1 |" in (tmp_path / "a" / "report.md").read_text()
    # a rerun resumes: nothing runs again, nothing appears twice
    assert main(["experiment", str(exp), "--out", str(tmp_path / "a")]) == 0
    assert len(records(tmp_path / "a")) == 6


def test_a_dask_local_cluster_gives_the_pools_results_bit_for_bit(tmp_path):
    exp = experiment(tmp_path)
    assert main(["experiment", str(exp), "--out", str(tmp_path / "pool"), "--workers", "2"]) == 0
    assert main(["experiment", str(exp), "--out", str(tmp_path / "dask"), "--scheduler",
                 "local:2"]) == 0
    assert digest(records(tmp_path / "dask")) == digest(records(tmp_path / "pool"))


def test_an_unreachable_scheduler_is_an_error_not_a_traceback(tmp_path, capsys):
    exp = experiment(tmp_path)
    assert main(["experiment", str(exp), "--out", str(tmp_path / "o"), "--scheduler",
                 "tcp://127.0.0.1:9"]) == 1
    err = capsys.readouterr().err
    assert "error[no-scheduler]" in err and "Traceback" not in err


def test_a_failing_expectation_exits_1_naming_it(tmp_path, capsys):
    exp = experiment(tmp_path, least=5.0)
    assert main(["experiment", str(exp), "--out", str(tmp_path / "o"), "--workers", "2"]) == 1
    err = capsys.readouterr().err
    assert "expectation failed: distance_x_m min at least 5 behaviour=forward_walking" in err


def test_kill_9_then_resume_equals_an_uninterrupted_run(tmp_path):
    exp = experiment(tmp_path, duration=10)
    whole, killed = tmp_path / "whole", tmp_path / "killed"
    assert main(["experiment", str(exp), "--out", str(whole), "--workers", "2"]) == 0
    proc = subprocess.Popen([sys.executable, "-m", "netspec", "experiment", str(exp), "--out",
                             str(killed), "--workers", "2"], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.time() + 120
    trials = killed / "trials.jsonl"
    while time.time() < deadline and not (trials.exists() and trials.read_bytes().count(b"\n")):
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert 1 <= len(records(killed)) < 6
    assert main(["experiment", str(exp), "--out", str(killed), "--workers", "2"]) == 0
    assert digest(records(killed)) == digest(records(whole))


def test_a_torn_last_line_is_cut_and_its_trial_rerun(tmp_path):
    exp = experiment(tmp_path)
    out = tmp_path / "o"
    assert main(["experiment", str(exp), "--out", str(out), "--workers", "2"]) == 0
    full = records(out)
    lines = (out / "trials.jsonl").read_bytes().splitlines(keepends=True)
    (out / "trials.jsonl").write_bytes(b"".join(lines[:4]) + lines[4][:25])  # killed mid-line
    assert main(["experiment", str(exp), "--out", str(out), "--workers", "1"]) == 0
    again = records(out)
    assert len(again) == 6 and digest(again) == digest(full)


def test_another_experiment_does_not_mix_in_unless_forced(tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["experiment", str(experiment(tmp_path)), "--out", str(out)]) == 0
    longer = experiment(tmp_path, duration=10, name="longer.yaml")
    assert main(["experiment", str(longer), "--out", str(out)]) == 1
    assert "resume-mismatch" in capsys.readouterr().err
    assert main(["experiment", str(longer), "--out", str(out), "--force"]) == 0
    assert len(records(out)) == 12


@pytest.mark.parametrize("body,code,line", [
    ("  seed: [0]\n  colour: [red]\n", "unknown-key", 9),
    ("  seed: [-1]\n", "bad-value", 5),
    ("  seed: [0]\nexpect:\n  - {metric: success}\n", "bad-value", 10),
    ("  seed: [0]\nexpect:\n  - {metric: success, min_at_least: 1, max_at_most: 2}\n",
     "bad-value", 10),
    ("  seed: [0]\nexpect:\n  - {metric: success, min_at_least: .nan}\n", "wrong-type", 10),
])
def test_bad_experiment_files_get_located_errors(tmp_path, capsys, body, code, line):
    p = tmp_path / "bad.yaml"
    p.write_text("netspec-experiment: 1\nnetwork: dung_beetle\nduration_s: 1\ngrid:\n"
                 "  behaviour: [forward_walking]\n  scene: [flat]\n  slope_deg: [0]\n" + body)
    assert main(["experiment", str(p), "--out", str(tmp_path / "o")]) == 1
    first = capsys.readouterr().err.splitlines()[0]
    assert first.startswith(f"{p}:{line}:") and f"error[{code}]" in first, first


def test_unknown_behaviour_and_network(tmp_path, capsys):
    p = tmp_path / "bad.yaml"
    p.write_text("netspec-experiment: 1\nnetwork: dung_beetle\nduration_s: 1\ngrid:\n"
                 "  behaviour: [flying]\n")
    assert main(["experiment", str(p), "--out", str(tmp_path / "o")]) == 1
    err = capsys.readouterr().err
    assert err.startswith(f"{p}:5:15: error[unknown-behaviour]") and "'flying'" in err
    p.write_text("netspec-experiment: 1\nnetwork: nowhere.yaml\nduration_s: 1\ngrid:\n"
                 "  behaviour: [forward_walking]\n")
    assert main(["experiment", str(p), "--out", str(tmp_path / "o")]) == 1
    assert f"{p}:2:10: error[file-not-found]" in capsys.readouterr().err


def test_shipped_experiments_load_and_the_schema_accepts_them(capsys):
    import jsonschema
    import yaml

    from netspec.experiments.spec import load_experiment
    assert main(["schema", "--experiment"]) == 0
    schema = json.loads(capsys.readouterr().out)
    jsonschema.Draft202012Validator.check_schema(schema)
    shipped = sorted((ROOT / "experiments").glob("*.yaml"))
    assert shipped
    for path in shipped:
        assert load_experiment(path).trials
        jsonschema.validate(yaml.safe_load(path.read_text()), schema)


def test_network_only_trials_measure_traces_over_a_parameter_sweep(tmp_path):
    """A `simulate:` experiment needs no physics: the CPG period per MI (controller.md)."""
    p = tmp_path / "cpg.yaml"
    p.write_text("netspec-experiment: 1\nnetwork: dung_beetle\nsimulate:\n  steps: 1200\n"
                 "  measure:\n    - {neuron: CPG.C1, quantity: period, from_step: 300, "
                 "as: period}\n    - {neuron: PCPG1.out, quantity: rise_steps, from_step: 300}\n"
                 "grid:\n  behaviour: [forward_walking]\n  parameters: {MI: [0.01, 0.03]}\n"
                 "expect:\n  - {metric: period, mean_at_most: 88.5, where: {MI: 0.03}}\n"
                 "  - {metric: period, mean_at_least: 142, where: {MI: 0.01}}\n")
    assert main(["experiment", str(p), "--out", str(tmp_path / "o")]) == 0
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    by_mi = {c["MI"]: c["metrics"] for c in summary["cells"]}
    assert by_mi[0.03]["period"]["mean"] == pytest.approx(87.5, abs=0.5)
    assert by_mi[0.03]["PCPG1.out.rise_steps"]["mean"] == 15


def test_sweeps_name_the_networks_parameters_and_neurons(tmp_path, capsys):
    p = tmp_path / "bad.yaml"
    p.write_text("netspec-experiment: 1\nnetwork: dung_beetle\nsimulate:\n  steps: 10\n"
                 "  measure:\n    - {neuron: CPG.C9, quantity: max}\n"
                 "grid:\n  behaviour: [forward_walking]\n  parameters: {MJ: [0.1]}\n")
    assert main(["experiment", str(p), "--out", str(tmp_path / "o")]) == 1
    err = capsys.readouterr().err
    assert f"{p}:6:16: error[unknown-neuron]" in err and "'CPG.C1'" in err
    assert f"{p}:9:16: error[unknown-parameter]" in err and "did you mean 'MI'" in err


def test_the_report_has_its_table_per_cell_and_a_real_figure(tmp_path, capsys):
    """report.md: the expectations (paper | ours | n), the `report` metrics per cell as mean
    (min .. max), and report.png drawn from the same summary; text from the file is escaped
    for Markdown and shown literally by matplotlib ($ would start a formula)."""
    p = tmp_path / "cpg.yaml"
    p.write_text("netspec-experiment: 1\nname: cpg $\\frac | <b>\nnetwork: dung_beetle\n"
                 "simulate:\n  steps: 600\n  measure:\n"
                 "    - {neuron: CPG.C1, quantity: period, from_step: 300, as: period}\n"
                 "grid:\n  behaviour: [forward_walking]\n  parameters: {MI: [0.01, 0.03]}\n"
                 "report: [period, nonexistent]\n"
                 "expect:\n  - {metric: period, mean_at_most: 88.5, where: {MI: 0.03}, "
                 "paper: '87.5 | steps'}\n")
    assert main(["experiment", str(p), "--out", str(tmp_path / "o")]) == 0
    report = (tmp_path / "o" / "report.md").read_text()
    assert "| period \\| nonexistent |" not in report  # the metrics are separate columns
    assert "| cell | n | success | period | nonexistent |" in report
    assert "| forward_walking, MI = 0.03 | 1 | 100 % | 87.5 | - |" in report
    assert "| 87.5 \\| steps |" in report and "<b>" not in report
    assert "![The metrics checked, per cell](report.png)" in report
    png = (tmp_path / "o" / "report.png").read_bytes()
    assert png.startswith(b"\x89PNG") and len(png) > 5000


def test_the_experiments_page_refuses_results_that_are_not_the_shipped_battery(tmp_path):
    """tools/experiments_page.py writes nothing from a smoke run or an unfinished folder."""
    page = ROOT / "docs" / "experiments.md"
    before = page.read_bytes()
    (tmp_path / "fig3_cpg").mkdir()
    (tmp_path / "fig3_cpg" / "trials.jsonl").write_text("")
    done = subprocess.run([sys.executable, str(ROOT / "tools" / "experiments_page.py"),
                           "--results", str(tmp_path)], capture_output=True, text=True)
    assert done.returncode == 1
    assert "not writing the experiments page" in done.stderr
    assert "fig7_rolling: 70 of 70 trials not run" in done.stderr
    assert page.read_bytes() == before


def test_the_fig7_comparison_judges_the_slope_mode_by_success_or_by_1_2x_the_climb():
    """The ablation verdict: yes when the slope mode succeeds more often or climbs 1.2x the
    level mode's mean; a level mode that climbs nothing gives the two climbs, not x inf."""
    import importlib.util
    spec = importlib.util.spec_from_file_location("experiments_page",
                                                  ROOT / "tools" / "experiments_page.py")
    page = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(page)

    def cell(slope, success, up):
        return {"slope_deg": slope, "success": success,
                "metrics": {"ball_uphill_m": {"mean": up}, "ball_displacement_m": {"mean": up}}}

    def summary(*cells):
        return {"cells": list(cells)}

    rows = page.fig7_comparison({
        "fig7_rolling": summary(cell(15, 0.9, 0.6), cell(20, 0.0, 0.11), cell(25, 0.0, 0.13),
                                cell(30, 0.0, 0.0)),
        "fig7_fork": summary(cell(15, 0.0, 0.0)),
        "fig7_level_mode": summary(cell(15, 0.0, 0.0), cell(20, 0.0, 0.1), cell(25, 0.0, 0.1),
                                   cell(30, 0.0, 0.0)),
    }).splitlines()
    assert rows[2].endswith("| yes: success 90% vs 0%, mean climb 0.60 vs 0.000 m |")
    assert rows[3].endswith("| NO: success 0% vs 0%, mean climb 0.11 vs 0.100 m |")
    assert rows[4].endswith("| yes: success 0% vs 0%, mean climb 0.13 vs 0.100 m |")
    assert rows[5].endswith("| NO: success 0% vs 0%, mean climb 0.00 vs 0.000 m |")  # neither
    assert "inf" not in "".join(rows)


def test_a_grid_too_large_to_draw_keeps_its_tables_and_says_so(tmp_path, capsys):
    p = tmp_path / "wide.yaml"
    mis = ", ".join(f"{0.01 + 0.001 * i:.3f}" for i in range(61))
    p.write_text("netspec-experiment: 1\nnetwork: dung_beetle\nsimulate:\n  steps: 20\n"
                 "  measure:\n    - {neuron: CPG.C1, quantity: max, as: m}\n"
                 f"grid:\n  behaviour: [forward_walking]\n  parameters: {{MI: [{mis}]}}\n"
                 "expect:\n  - {metric: m, max_at_most: 1.0}\n")
    assert main(["experiment", str(p), "--out", str(tmp_path / "o")]) == 0
    assert "report.png not drawn (61 cells" in capsys.readouterr().err
    assert not (tmp_path / "o" / "report.png").exists()
    report = (tmp_path / "o" / "report.md").read_text()
    assert "61 trials" in report and "report.png" not in report


def test_switches_and_nominal_reach_every_trial_and_the_identity(tmp_path):
    """`switches: false` and `nominal: true` are settings of the whole experiment: every trial
    runs with them (its metrics say so) and they are part of what a resume must match."""
    p = tmp_path / "ablation.yaml"
    p.write_text(f"""netspec-experiment: 1
network: {ROOT / "networks" / "dung_beetle.yaml"}
duration_s: 1
switches: false
nominal: true
grid: {{behaviour: [ball_rolling_flat], scene: [ball_slope], slope_deg: [15], seed: [0, 3]}}
""")
    out = tmp_path / "out"
    assert main(["experiment", str(p), "--out", str(out), "--workers", "1"]) == 0
    rs = records(out)
    assert len(rs) == 2
    for r in rs:
        assert r["metrics"]["switches_enabled"] is False
        assert r["metrics"]["perturbation"]["nominal"] is True
    # nominal: the seed changes nothing
    a, b = (r["metrics"] for r in sorted(rs, key=lambda r: r["trial"]["seed"]))
    assert a["ball_displacement_m"] == b["ball_displacement_m"]
    p.write_text(p.read_text().replace("switches: false", "switches: true"))
    assert main(["experiment", str(p), "--out", str(out), "--workers", "1"]) != 0  # mismatch
