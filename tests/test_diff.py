"""`netspec diff`: semantic changes between two networks, and the highlighted diagram."""

from netspec.cli import main
from netspec.pipeline import load
from netspec.views.diff import diff_networks

A = """netspec: 1
name: d
rate_hz: 15
parameters: {MI: 0.03, g: 1}
neurons:
  - {id: C1, type: tanh, init: 0.1}
  - {id: C2, type: tanh, init: 0.1}
  - {id: M, type: linear, role: motor}
synapses:
  - {from: C1, to: C1, weight: 1.4}
  - {from: C2, to: C1, weight: 0.18 + MI}
  - {from: C1, to: C2, weight: -(0.18 + MI)}
  - {from: C2, to: C2, weight: 1.4}
  - {from: C1, to: M, weight: g}
behaviours:
  b: {inputs: {M: 0}}
"""


def pair(tmp_path, b_text):
    a, b = tmp_path / "a.yaml", tmp_path / "b.yaml"
    a.write_text(A)
    b.write_text(b_text)
    return a, b


def lines(tmp_path, b_text):
    a, b = pair(tmp_path, b_text)
    return {c.line() for c in diff_networks(load(a).resolved, load(b).resolved)}


def test_identical_and_reordered_are_no_change(tmp_path):
    assert lines(tmp_path, A) == set()
    reordered = A.replace("  - {from: C1, to: C1, weight: 1.4}\n", "") + \
        "  - {from: C1, to: C1, weight: 0.7 * 2}\n"
    reordered = reordered.replace("behaviours:\n  b: {inputs: {M: 0}}\n", "") + \
        "behaviours:\n  b: {inputs: {M: 0}}\n"
    assert lines(tmp_path, reordered) == set()


def test_parameter_change_shows_in_the_weights_it_drives(tmp_path):
    found = lines(tmp_path, A.replace("MI: 0.03", "MI: 0.05"))
    assert "~ parameter MI: 0.03 -> 0.05" in found
    assert "~ synapse C2 -> C1: weight 0.21 -> 0.23" in found
    assert "~ synapse C1 -> C2: weight -0.21 -> -0.23" in found


def test_added_removed_changed(tmp_path):
    b = A.replace("  - {id: M, type: linear, role: motor}\n",
                  "  - {id: M, type: linear, role: motor, bias: 0.2}\n"
                  "  - {id: N, type: tanh}\n")
    b = b.replace("  - {from: C1, to: M, weight: g}\n", "  - {from: C2, to: M, weight: g}\n"
                  "  - {from: M, to: N, weight: 1}\n")
    found = lines(tmp_path, b)
    assert "+ neuron N: tanh" in found
    assert "~ neuron M: bias 0 -> 0.2" in found
    assert "- synapse C1 -> M: weight 1" in found
    assert "+ synapse C2 -> M: weight 1" in found
    assert "+ synapse M -> N: weight 1" in found


def test_instances_and_their_parameters(tmp_path, root):
    mod = root / "networks" / "modules" / "so2_cpg.yaml"
    base = f"netspec: 1\nname: i\nrate_hz: 15\nmodules:\n  cpg: {{file: {mod}}}\ninstances:\n"
    a, b = tmp_path / "a.yaml", tmp_path / "b.yaml"
    a.write_text(base + "  - {id: X, module: cpg}\n")
    b.write_text(base + "  - {id: X, module: cpg, parameters: {MI: 0.1}}\n"
                 "  - {id: Y, module: cpg}\n")
    found = {c.line() for c in diff_networks(load(a).resolved, load(b).resolved)}
    assert "~ instance X: parameter MI 0.03 -> 0.1" in found
    assert "+ instance Y: of cpg" in found
    assert "+ neuron Y.C1: tanh" in found


def test_diff_cli_text_and_diagram(tmp_path, capsys):
    a, b = pair(tmp_path, A.replace("weight: g}", "weight: -g}").replace("g: 1", "g: 1.5"))
    out = tmp_path / "diff.svg"
    assert main(["diff", str(a), str(b), "-o", str(out)]) == 1  # as diff(1): they differ
    text = capsys.readouterr().out
    assert "~ synapse C1 -> M: weight 1 -> -1.5" in text
    assert "0 added, 0 removed, 2 changed" in text
    svg = out.read_text()
    assert "#f46d43" in svg  # the changed synapse drawn in the change colour


def test_diff_cli_exit_status_is_diffs(tmp_path, capsys):
    """0 when the networks are the same (after resolving), 1 when they differ."""
    a, b = pair(tmp_path, A.replace("weight: 1.4}", "weight: 0.7 * 2}"))
    assert main(["diff", str(a), str(b)]) == 0
    assert "no semantic differences" in capsys.readouterr().out
