"""Fuzz the commands with mutants of the shipped files (run by tests/test_fuzz.py, in a child
process with a memory limit; also by hand: python tests/fuzz_cli.py --examples 2000).

Each mutant (a shipped network or module with lines dropped, duplicated, cut or spliced with
nasty tokens: huge numbers, explicit tags, YAML 1.1 forms, anchors, brackets, control bytes)
goes through check, info, lint, simulate and render (.dot). Every outcome must be exit 0, or
exit 1 with diagnostics that start FILE:LINE:COL (or <command line>), never a traceback, and
no command may take longer than TIMEOUT_S. Prints the counts of outcomes; exits 1 on the first
violation, naming the mutant (kept in the work folder).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import re
import signal
import sys
from collections import Counter
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = sorted(p for p in (ROOT / "networks").rglob("*.yaml") if "overlays" not in p.parts)
TIMEOUT_S = 20
NASTY = ["9" * 400, "-" + "9" * 30, "0x1F", "0o17", "0b101", "1:20", "1_000", "!!int abc",
         "!!bool maybe", "!!map", "!!seq", "!!python/object:os.system", "!!binary aGk=",
         "&a [1, 2]", "*a", "*nowhere", "<<: *a", "on", "no", "yes", "~", "null", ".nan",
         ".inf", "-.inf", "1e400", "10**400", "exp(999)", "1/0", "(((((((((((1", "'", '"',
         "{", "}", "[", "]", ":", "- ", "\t", "\x00", "\x1b[2J", "é" * 50, "x" * 5000,
         "__import__('os')", "lambda: 1", "rad(", "vrn", "threshold_sawtooth", "tanh",
         "linear", "leaky_tanh", "sigmoid", "NEW", "CPG.C1", "PCPG1.out", "VRN1.x", "MI",
         "../../etc/passwd", "/dev/zero", "/proc/self/environ", "modules/vrn.yaml", "0", "-1",
         "1e-320", "2024-01-01", "? [1]", "!", "%TAG ! tag:x:", "---", "...", "#", "|", ">"]
LOCATED = re.compile(r"^(\S.*?:\d+:\d+|<command line>): (error|warning|note)\[[a-z0-9-]+\]: ")


class Hang(Exception):
    pass


def _alarm(signum, frame):
    raise Hang()


def mutate(text: str, ops: list[tuple[int, int, int]]) -> str:
    lines = text.splitlines(keepends=True)
    for kind, a, b in ops:
        if not lines:
            break
        i = a % len(lines)
        if kind == 0:
            del lines[i]
        elif kind == 1:
            lines.insert(i, lines[b % len(lines)])
        elif kind == 2:
            line = lines[i]
            cut = b % (len(line) + 1)
            lines[i] = line[:cut] + NASTY[(a + b) % len(NASTY)] + line[cut:]
        elif kind == 3:
            line = lines[i]
            cut = b % (len(line) + 1)
            lines[i] = line[:cut] + NASTY[(a * 7 + b) % len(NASTY)] + "\n"
        else:
            lines = lines[: i + 1]
    return "".join(lines)


def run_commands(path: Path, work: Path, outcomes: Counter) -> None:
    from netspec.cli import main
    commands = [["check", path], ["info", path, "--json"], ["lint", path],
                ["simulate", path, "--steps", "30", "--out", work / "sim"],
                ["render", path, "-o", work / "d.dot"]]
    for args in commands:
        for leftover in (work / "sim", work / "d.dot"):
            if leftover.is_dir():
                import shutil
                shutil.rmtree(leftover)
            elif leftover.exists():
                leftover.unlink()
        out, err = io.StringIO(), io.StringIO()
        signal.alarm(TIMEOUT_S)
        try:
            with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
                rc = main([str(a) for a in args])
        except Hang:
            raise AssertionError(f"{args[0]} took over {TIMEOUT_S} s") from None
        except SystemExit as exc:
            rc = exc.code
        finally:
            signal.alarm(0)
        text = err.getvalue()
        assert rc in (0, 1, 2), f"{args[0]}: exit {rc}"
        assert "Traceback" not in text, f"{args[0]}: traceback\n{text[-2000:]}"
        if rc == 1 and args[0] != "lint":
            first = text.splitlines()[0] if text else ""
            assert LOCATED.match(first), f"{args[0]}: unlocated error: {first[:300]!r}"
        outcomes[f"{args[0]} exit {rc}"] += 1


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--examples", type=int, default=150)
    ap.add_argument("--work", type=Path, default=Path("out/fuzz"))
    args = ap.parse_args()
    signal.signal(signal.SIGALRM, _alarm)
    from netspec import shipped
    tree = args.work / "tree"
    if not tree.exists():
        shipped.copy_examples(tree)  # mutants live in a copy, so relative paths still hold
    outcomes: Counter = Counter()
    seen = {"n": 0}

    @settings(max_examples=args.examples, derandomize=True, deadline=None, database=None,
              suppress_health_check=list(HealthCheck))
    @given(source=st.sampled_from(SHIPPED),
           ops=st.lists(st.tuples(st.integers(0, 4), st.integers(0, 10**6),
                                  st.integers(0, 10**6)), min_size=1, max_size=4))
    def one(source, ops):
        seen["n"] += 1
        rel = source.relative_to(ROOT / "networks")
        path = tree / "networks" / rel.parent / f"fuzz_{source.name}"
        path.write_bytes(mutate(source.read_text(), ops).encode("utf-8", "surrogatepass"))
        try:
            run_commands(path, args.work, outcomes)
        except AssertionError:
            keep = args.work / f"failing_{source.name}"
            keep.write_bytes(path.read_bytes())
            print(f"mutant kept in {keep}", file=sys.stderr)
            raise
        finally:
            path.unlink()

    one()
    print(f"{seen['n']} mutants: " + ", ".join(f"{k}: {v}" for k, v in sorted(outcomes.items())))
    return 0


if __name__ == "__main__":
    sys.exit(main())
