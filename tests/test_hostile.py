"""Hostile input: files a network names outside its tree, files that are not files, and text
meant to break out of the outputs. Each is one clear error (or escaped text), never a hang, a
traceback, or a file's contents echoed."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from netspec.cli import main
from netspec.pipeline import loads

ROOT = Path(__file__).resolve().parent.parent
HEAD = "netspec: 1\nname: h\nrate_hz: 10\n"


def module_net(tmp_path, file: str) -> Path:
    p = tmp_path / "net" / "h.yaml"
    p.parent.mkdir(exist_ok=True)
    p.write_text(HEAD + f"modules:\n  m: {{file: {file!r}}}\ninstances:\n  - {{id: M, module: m}}\n"
                 "neurons:\n  - {id: a, type: tanh}\nsynapses:\n  - {from: a, to: M.in, weight: 1}\n"
                 "  - {from: M.out, to: a, weight: 1}\n")
    return p


@pytest.mark.parametrize("target", ["/etc/passwd", "/proc/self/environ", "../secret.yaml"])
def test_module_files_outside_the_tree_are_refused_unread(tmp_path, capsys, target):
    (tmp_path / "secret.yaml").write_text("SECRET=hunter2\n")
    p = module_net(tmp_path, target)
    assert main(["check", str(p)]) == 1
    err = capsys.readouterr().err
    assert err.count("error[") == 1, err  # one error: the instance and its ports are not
    assert "module-outside" in err or "module-not-found" in err
    assert "hunter2" not in err and "root:" not in err and "PATH=" not in err


def test_netspec_path_lets_a_folder_in(tmp_path, capsys, monkeypatch):
    lib = tmp_path / "lib"
    lib.mkdir()
    (lib / "relay.yaml").write_text("netspec: 1\nmodule: relay\nneurons:\n"
                                    "  - {id: x, type: linear}\ninputs: {in: x}\noutputs: {out: x}\n")
    p = module_net(tmp_path, str(lib / "relay.yaml"))
    assert main(["check", str(p)]) == 1
    assert "module-outside" in capsys.readouterr().err
    monkeypatch.setenv("NETSPEC_PATH", str(lib))
    assert main(["check", str(p)]) == 0, capsys.readouterr().err


def test_a_missing_module_is_one_error(tmp_path, capsys):
    p = module_net(tmp_path, "nowhere.yaml")
    assert main(["check", str(p)]) == 1
    err = capsys.readouterr().err
    assert err.count("error[") == 1 and "module-not-found" in err


def test_shipped_modules_are_found_by_name_from_anywhere(tmp_path, capsys):
    p = tmp_path / "cpg.yaml"
    p.write_text(HEAD + "modules:\n  cpg: {file: modules/so2_cpg.yaml}\n"
                 "instances:\n  - {id: CPG, module: cpg}\n")
    assert main(["check", str(p)]) == 0, capsys.readouterr().err


def test_not_a_regular_file_is_refused_without_blocking(tmp_path):
    """A FIFO named as the network, as a module and as an overlay: refused at once."""
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    p = module_net(tmp_path, str(fifo))
    for args in (["check", str(fifo)], ["check", str(p)],
                 ["run", "--overlay", str(fifo), "--duration", "1", "--out",
                  str(tmp_path / "r")]):
        proc = subprocess.run([sys.executable, "-m", "netspec", *args], capture_output=True,
                              text=True, timeout=60)
        assert proc.returncode in (1, 2) and "Traceback" not in proc.stderr, proc.stderr
        assert "not a regular file" in proc.stderr or "outside" in proc.stderr
    dev = subprocess.run([sys.executable, "-m", "netspec", "check", "/dev/zero"],
                         capture_output=True, text=True, timeout=60)
    assert dev.returncode == 1 and "not a regular file" in dev.stderr


def test_a_huge_file_is_refused_before_it_is_read(tmp_path, capsys):
    big = tmp_path / "big.yaml"
    with big.open("wb") as fh:  # sparse: 8 GB on paper, nothing on disk
        fh.truncate(8 * 1024**3)
    assert main(["check", str(big)]) == 1
    assert "file-too-large" in capsys.readouterr().err


def test_a_symlink_loop_is_an_error(tmp_path, capsys):
    (tmp_path / "net").mkdir()
    os.symlink(tmp_path / "net" / "b.yaml", tmp_path / "net" / "a.yaml")
    os.symlink(tmp_path / "net" / "a.yaml", tmp_path / "net" / "b.yaml")
    p = module_net(tmp_path, "a.yaml")
    assert main(["check", str(p)]) == 1
    err = capsys.readouterr().err
    assert "Traceback" not in err and err.count("error[") == 1


def test_text_from_the_network_cannot_escape_dot_or_svg(tmp_path):
    doc = 'x" URL="javascript:alert(1)" label="pwned'
    text = (HEAD + "neurons:\n  - {id: i, type: linear, role: input}\n"
            f"  - {{id: m, type: linear, role: motor, doc: {doc!r}}}\n"
            "synapses:\n  - {from: i, to: m, weight: 1}\n")
    net = tmp_path / "evil.yaml"
    net.write_text(text)
    from netspec.views.render import network_dot
    dot = network_dot(loads(text).resolved)
    assert 'URL="javascript' not in dot and '\\"' in dot
    svg = tmp_path / "evil.svg"
    assert main(["render", str(net), "-o", str(svg)]) == 0
    data = svg.read_text()
    assert "href" not in data  # no link at all: the doc stayed text in a label
    assert "pwned" in data     # ... shown as written


def test_a_long_line_prints_a_bounded_error(tmp_path, capsys):
    """One 164 KB line of bad references: a few KB of errors, not hundreds of MB."""
    refs = ", ".join(f"{{from: a, to: zz{i}, weight: 1}}" for i in range(5000))
    p = tmp_path / "long.yaml"
    p.write_text(HEAD + "neurons:\n  - {id: a, type: tanh}\nsynapses: [" + refs + "]\n")
    assert len(p.read_bytes()) > 150_000
    assert main(["check", str(p)]) == 1
    err = capsys.readouterr().err
    assert len(err) < 40_000 and "... and " in err and "more" in err


def test_nested_instances_that_multiply_are_refused_early(tmp_path):
    """Seven 250-byte module files, each instantiating the one below ten times: 20 million
    neurons on paper. Refused from the modules' estimated size, before any is built, at the
    instance, as one error."""
    (tmp_path / "m0.yaml").write_text("netspec: 1\nmodule: m0\nneurons:\n  - {id: a, type: tanh}\n"
                                      "  - {id: b, type: tanh}\noutputs: {o: a}\n")
    for k in range(1, 8):
        inst = "\n".join(f"  - {{id: i{j}, module: m}}" for j in range(10))
        (tmp_path / f"m{k}.yaml").write_text(
            f"netspec: 1\nmodule: m{k}\nmodules:\n  m: {{file: m{k - 1}.yaml}}\ninstances:\n"
            f"{inst}\noutputs: {{o: i0.o}}\n")
    net = tmp_path / "net.yaml"
    net.write_text(HEAD + "modules:\n  m: {file: m7.yaml}\ninstances:\n  - {id: X, module: m}\n")
    from netspec.pipeline import load
    with pytest.raises(ValueError) as exc:
        load(net)
    (d,) = exc.value.diagnostics
    assert d.code == "too-large" and d.line == 7 and "expands to about" in d.message
