"""`netspec render`: DOT structure, determinism, real graphviz output, the README figure."""

import re
import subprocess
import sys

import pytest

from netspec.cli import main
from netspec.pipeline import load
from netspec.views.render import RenderOptions, network_dot


@pytest.fixture(scope="module")
def beetle(request):
    return load(request.config.rootpath / "networks" / "dung_beetle.yaml")


EDGE = re.compile(r'^\s+("[^"]*"(?::"[^"]*")?|\S+) -> ("[^"]*"(?::"[^"]*")?|\S+) \[', re.M)


def clusters(dot: str) -> list[str]:
    return re.findall(r'subgraph "cluster_([^"]+)"', dot)


def test_one_cluster_per_instance(beetle):
    dot = network_dot(beetle.resolved)
    instances = [i.path for i in beetle.resolved.instances]
    assert sorted(c for c in clusters(dot) if c != "legend") == sorted(instances)
    assert len(instances) == 17


def test_collapsed_boxes_have_ports_and_edges_use_them(beetle):
    dot = network_dot(beetle.resolved)
    assert 'shape=record, label="{{<in> in}|PCPG1\\n(pcpg)|{<out> out}}"' in dot
    assert '"PCPG1":"out" -> "VRN1":"x"' in dot
    assert '"CPG":"C1" -> "PCPG2":"in"' in dot
    # collapsed: 4 CPG->PCPG, 24 I->H, 24 into the VRNs, 18 VRN->motor (FT included),
    # 4 inputs -> joint-bias bus, bus -> 18 motors
    edges = EDGE.findall(dot)
    real = [e for e in edges if not e[0].startswith("legend")]
    assert len(real) == 4 + 24 + 24 + 18 + 4 + 18


def test_expanded_draws_every_synapse(beetle):
    dot = network_dot(beetle.resolved, RenderOptions(expand=True))
    edges = [e for e in EDGE.findall(dot)
             if not e[0].startswith("legend")]
    pairs = {(s.pre, s.post) for s in beetle.resolved.synapses}
    assert len(edges) == len(pairs)
    assert '"PCPG1.out" -> "VRN1.x"' in dot


def test_excitatory_and_inhibitory_are_told_apart_and_weights_labelled(beetle):
    dot = network_dot(beetle.resolved, RenderOptions(weights=True))
    line = next(ln for ln in dot.splitlines() if '"CPG":"C1" -> "PCPG2":"in"' in ln)
    assert "arrowhead=tee" in line and 'label="-1"' in line
    line = next(ln for ln in dot.splitlines() if '"CPG":"C1" -> "PCPG1":"in"' in ln)
    assert "arrowhead=normal" in line and 'label="1"' in line
    assert "leg 0 front left, body-coxa" in dot  # motors labelled with their joints
    assert "cluster_legend" in dot


def test_same_file_same_dot(beetle, root):
    again = load(root / "networks" / "dung_beetle.yaml")
    assert network_dot(beetle.resolved) == network_dot(again.resolved)


def test_behaviour_greys_out_inactive_pathways(root, tmp_path, capsys):
    out = tmp_path / "walk.dot"
    assert main(["render", str(root / "networks" / "dung_beetle.yaml"), "-o", str(out),
                 "--behaviour", "forward_walking"]) == 0
    dot = out.read_text()
    i3 = next(ln for ln in dot.splitlines() if ln.strip().startswith('"I3" -> "H1"'))
    assert "dashed" in i3
    i1 = next(ln for ln in dot.splitlines() if ln.strip().startswith('"I1" -> "H1"'))
    assert "dashed" not in i1


@pytest.mark.parametrize("suffix,magic", [("svg", b"<?xml"), ("png", b"\x89PNG"),
                                          ("pdf", b"%PDF")])
def test_real_rendering(root, tmp_path, suffix, magic, capsys):
    out = tmp_path / f"beetle.{suffix}"
    assert main(["render", str(root / "networks" / "dung_beetle.yaml"), "-o", str(out)]) == 0
    data = out.read_bytes()
    assert data.startswith(magic) and len(data) > 20_000
    if suffix == "svg":
        assert data.count(b'class="cluster"') >= 17


def test_bad_format_is_a_diagnostic(root, tmp_path, capsys):
    assert main(["render", str(root / "networks" / "so2_oscillator.yaml"), "-o",
                 str(tmp_path / "x.jpeg")]) == 2  # a usage error
    assert "bad-format" in capsys.readouterr().err


def test_without_dot_program_dot_output_still_works(root, tmp_path):
    """With PATH emptied, .dot is written and .svg explains how to install graphviz."""
    env = {"PATH": "/nonexistent"}
    cmd = [sys.executable, "-m", "netspec.cli", "render", str(root / "networks" /
           "so2_oscillator.yaml"), "-o"]
    ok = subprocess.run(cmd + [str(tmp_path / "a.dot")], env=env, capture_output=True, text=True)
    assert ok.returncode == 0 and (tmp_path / "a.dot").read_text().startswith("digraph")
    bad = subprocess.run(cmd + [str(tmp_path / "a.svg")], env=env, capture_output=True,
                         text=True)
    assert bad.returncode == 1 and "apt-get install graphviz" in bad.stderr
    assert "Traceback" not in bad.stderr and not (tmp_path / "a.svg").exists()


def test_readme_diagram_is_up_to_date(root):
    proc = subprocess.run([sys.executable, str(root / "tools" / "make_figures.py"), "--check"],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert (root / "docs" / "images" / "dung_beetle.svg").exists()
    assert "docs/images/dung_beetle.svg" in (root / "README.md").read_text()
