"""The editor agrees with netspec: a real yaml-language-server (the one VS Code's YAML
extension runs; make test installs it with npm), driven over stdio with LSP, finds no problem
in the shipped files and flags broken files on the lines `netspec check` does."""

import json
import os
import select
import shutil
import subprocess
import time
from pathlib import Path

import pytest

from netspec.cli import main

ROOT = Path(__file__).resolve().parent.parent
SERVER = ROOT / ".venv" / "node" / "node_modules" / "yaml-language-server" / "bin" / \
    "yaml-language-server"
SCHEMA = ROOT / "networks" / "netspec.schema.json"


class Client:
    """A minimal LSP client: initialize, open documents, collect published diagnostics."""

    def __init__(self):
        node = shutil.which("node")
        assert node and SERVER.exists(), "make test installs node's yaml-language-server"
        self.proc = subprocess.Popen([node, str(SERVER), "--stdio"], stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
        self.buf = b""
        self.send({"jsonrpc": "2.0", "id": 1, "method": "initialize",
                   "params": {"processId": None, "rootUri": None, "capabilities": {}}})
        while self.read().get("id") != 1:  # wait for the answer to initialize
            pass
        self.send({"jsonrpc": "2.0", "method": "initialized", "params": {}})
        self.send({"jsonrpc": "2.0", "method": "workspace/didChangeConfiguration",
                   "params": {"settings": {"yaml": {"validate": True,
                                                    "schemaStore": {"enable": False}}}}})

    def send(self, msg: dict) -> None:
        data = json.dumps(msg).encode()
        self.proc.stdin.write(b"Content-Length: %d\r\n\r\n" % len(data) + data)
        self.proc.stdin.flush()

    def read(self, timeout: float = 30) -> dict:
        end = time.time() + timeout
        while time.time() < end:
            if b"\r\n\r\n" in self.buf:
                head, rest = self.buf.split(b"\r\n\r\n", 1)
                length = int(next(h for h in head.split(b"\r\n")
                                  if h.lower().startswith(b"content-length")).split(b":")[1])
                if len(rest) >= length:
                    self.buf = rest[length:]
                    return json.loads(rest[:length])
            ready, _, _ = select.select([self.proc.stdout], [], [], 0.5)
            if ready:
                self.buf += os.read(self.proc.stdout.fileno(), 65536)
        raise AssertionError("the language server did not answer")

    def diagnostics(self, path: Path) -> list[tuple[int, int, str]]:
        uri = path.resolve().as_uri()
        self.send({"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {
            "textDocument": {"uri": uri, "languageId": "yaml", "version": 1,
                             "text": path.read_text()}}})
        while True:
            m = self.read()
            if "id" in m and "method" in m:  # the server asks for its configuration
                self.send({"jsonrpc": "2.0", "id": m["id"],
                           "result": [{"validate": True}] * len(m["params"].get("items", [1]))})
            elif m.get("method") == "textDocument/publishDiagnostics" and \
                    m["params"]["uri"] == uri:
                return [(d["range"]["start"]["line"] + 1, d["range"]["start"]["character"] + 1,
                         d["message"]) for d in m["params"]["diagnostics"]]

    def close(self) -> None:
        self.proc.kill()
        self.proc.wait()


@pytest.fixture(scope="module")
def server():
    client = Client()
    yield client
    client.close()


@pytest.mark.parametrize("name", ["dung_beetle.yaml", "so2_oscillator.yaml",
                                  "modules/pcpg.yaml"])
def test_shipped_files_are_clean_in_the_editor(server, name):
    assert server.diagnostics(ROOT / "networks" / name) == []


BROKEN = ["03_unknown_key", "04_wrong_type", "16_unknown_type", "17_missing_key",
          "18_bad_version", "19_bad_name"]


@pytest.mark.parametrize("stem", BROKEN)
def test_the_editor_flags_the_lines_check_does(server, tmp_path, stem, capsys):
    text = (ROOT / "tests" / "data" / "invalid" / f"{stem}.yaml").read_text()
    path = tmp_path / f"{stem}.yaml"
    # the first line (the corpus's `# expect:` header) becomes the modeline: lines keep
    path.write_text(f"# yaml-language-server: $schema={SCHEMA}\n" + text.split("\n", 1)[1])
    editor = server.diagnostics(path)
    assert main(["check", str(path), "--format", "json"]) == 1
    ours = json.loads(capsys.readouterr().out)["diagnostics"]
    assert editor, "the editor saw nothing wrong"
    assert {d["line"] for d in ours} <= {line for line, _, _ in editor}, (ours, editor)


def test_yaml_1_2_booleans_agree(server, tmp_path, capsys):
    """`id: on` is a string to the editor (YAML 1.2) and to netspec."""
    path = tmp_path / "on.yaml"
    path.write_text(f"# yaml-language-server: $schema={SCHEMA}\nnetspec: 1\nname: on\n"
                    "rate_hz: 10\nneurons:\n  - {id: on, type: tanh, doc: no}\n")
    assert server.diagnostics(path) == []
    assert main(["check", str(path)]) == 0, capsys.readouterr().err
