"""`netspec lint`: each warning at its line, and the shipped networks are clean."""

from pathlib import Path

import pytest

from netspec.cli import main
from netspec.pipeline import load
from netspec.views.lint import lint, mirror

ROOT = Path(__file__).resolve().parent.parent
MODS = ROOT / "networks" / "modules"

BASE = "netspec: 1\nname: l\nrate_hz: 10\n"


def run(tmp_path, body):
    p = tmp_path / "net.yaml"
    p.write_text(BASE + body)
    return {(d.code, d.span.line if d.span else None) for d in lint(load(p))}, p


def test_unreachable_and_dead_end(tmp_path):
    found, _ = run(tmp_path, "neurons:\n  - {id: A, type: tanh}\n  - {id: B, type: tanh}\n"
                             "  - {id: M, type: linear, role: motor}\n"
                             "synapses:\n  - {from: A, to: B, weight: 1}\n")
    assert ("unreachable-neuron", 5) in found          # A: nothing reaches it
    assert ("dead-end-neuron", 6) in found             # B feeds nothing
    assert ("motor-unreachable", 7) in found           # M: no path from input or oscillator
    assert ("unreachable-neuron", 7) in found


def test_unused_parameter_and_module(tmp_path):
    found, _ = run(tmp_path, f"parameters:\n  used: 1\n  spare: 2\nmodules:\n"
                             f"  cpg: {{file: {MODS / 'so2_cpg.yaml'}}}\n"
                             "neurons:\n  - {id: I, type: linear, role: input}\n"
                             "  - {id: M, type: linear, role: motor}\n"
                             "synapses:\n  - {from: I, to: M, weight: used}\n")
    assert ("unused-parameter", 6) in found
    assert ("unused-module", 8) in found
    assert not any(code == "unused-parameter" and line == 5 for code, line in found)


def test_oscillator_period_and_a_non_oscillator(tmp_path, root):
    good = lint(load(root / "networks" / "so2_oscillator.yaml"))
    note = next(d for d in good if d.code == "oscillator-period")
    assert note.severity == "note" and "87.5 steps" in note.message
    found, _ = run(tmp_path, "neurons:\n  - {id: C1, type: tanh, init: 0.1}\n"
                             "  - {id: C2, type: tanh, init: 0.1}\nsynapses:\n"
                             "  - {from: C1, to: C1, weight: 0.9}\n"
                             "  - {from: C2, to: C1, weight: 0.2}\n"
                             "  - {from: C1, to: C2, weight: -0.2}\n"
                             "  - {from: C2, to: C2, weight: 0.9}\n")
    assert ("no-oscillation", 5) in found


def test_threshold_above_the_cpg_amplitude(tmp_path):
    """The PCPG pitfall: threshold 0.9 sits above the CPG's 0.877 amplitude."""
    found, _ = run(tmp_path, f"modules:\n  cpg: {{file: {MODS / 'so2_cpg.yaml'}}}\n"
                             f"  pcpg: {{file: {MODS / 'pcpg.yaml'}}}\n"
                             "instances:\n  - {id: CPG, module: cpg}\n"
                             "  - {id: P, module: pcpg, parameters: {threshold: 0.9}}\n"
                             "neurons:\n  - {id: M, type: linear, role: motor}\n"
                             "synapses:\n  - {from: CPG.C1, to: P.in, weight: 1}\n"
                             "  - {from: P.out, to: M, weight: 1}\n"
                             "  - {from: CPG.C2, to: M, weight: 0.1}\n")
    assert ("threshold-unreached", 9) in found


def test_mirror_asymmetry(tmp_path):
    found, _ = run(tmp_path, "neurons:\n  - {id: I, type: linear, role: input}\n"
                             "  - {id: FL_CF, type: linear, role: motor}\n"
                             "  - {id: FR_CF, type: linear, role: motor}\n"
                             "synapses:\n  - {from: I, to: FL_CF, weight: 0.5}\n"
                             "  - {from: I, to: FR_CF, weight: 0.6}\n")
    assert ("mirror-asymmetry", 7) in found
    assert mirror("FL_BC") == "FR_BC" and mirror("hip_L") == "hip_R"
    assert mirror("leg.left") == "leg.right" and mirror("CPG.C1") is None


@pytest.mark.parametrize("path", sorted(p for p in (ROOT / "networks").rglob("*.yaml")
                                         if "overlays" not in p.parts),
                         ids=lambda p: p.name)
def test_shipped_networks_lint_clean(path):
    assert [d for d in lint(load(path)) if d.severity == "warning"] == []


def test_lint_cli_prints_warnings_and_exits_0(tmp_path, capsys):
    _, p = run(tmp_path, "neurons:\n  - {id: A, type: tanh}\n")
    assert main(["lint", str(p)]) == 0
    out = capsys.readouterr().out  # findings are the command's output: stdout
    assert f"{p}:5:10: warning[unreachable-neuron]" in out
    assert main(["check", str(p)]) == 0  # warnings never change check's exit code
