"""Regenerate the figures the README shows (nothing imports this).

  python tools/make_figures.py          # rewrite docs/images/* (runs the robot: ~30 s)
  python tools/make_figures.py --no-runs  # only the diagrams and the network plot
  python tools/make_figures.py --check  # exit 1 if the diagram source or the schema is stale

It also writes networks/netspec.schema.json (the built-in neuron types' schema, for editors).
"""

import json
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from netspec.pipeline import load  # noqa: E402
from netspec.views.render import network_dot, render  # noqa: E402

IMAGES = ROOT / "docs" / "images"
SCHEMA = ROOT / "networks" / "netspec.schema.json"
NETWORK = ROOT / "networks" / "dung_beetle.yaml"
DIAGRAM_DOT = IMAGES / "dung_beetle.dot"


def diagram_source() -> str:
    # rendered from the repository root so the file names in the DOT text are relative
    return network_dot(load(NETWORK.relative_to(ROOT)).resolved)


def schema_text() -> str:
    from netspec import neurons
    from netspec.lang.spec import json_schema
    return json.dumps(json_schema(set(neurons.builtin_names())), indent=2) + "\n"


def main() -> int:
    import os
    os.chdir(ROOT)
    if "--check" in sys.argv:
        stale = [path for path, fresh in ((DIAGRAM_DOT, diagram_source()),
                                          (SCHEMA, schema_text()))
                 if path.read_text() != fresh]
        for path in stale:
            print(f"{path.relative_to(ROOT)} is stale: run python tools/make_figures.py")
        if not stale:
            print("figures up to date")
        return 1 if stale else 0
    dot = diagram_source()
    DIAGRAM_DOT.write_text(dot)
    SCHEMA.write_text(schema_text())
    for suffix in ("svg", "png"):
        render(dot, IMAGES / f"dung_beetle.{suffix}")
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([sys.executable, "-m", "netspec.cli", "simulate", str(NETWORK),
                        "--behaviour", "forward_walking", "--steps", "300", "--out", tmp,
                        "--plot"], check=True)
        (IMAGES / "dung_beetle_forward_walking.png").write_bytes(
            (Path(tmp) / "traces.png").read_bytes())
    subprocess.run([sys.executable, "-m", "netspec.cli", "render", str(NETWORK), "-o",
                    str(IMAGES / "dung_beetle_ball_rolling_slope.svg"), "--behaviour",
                    "ball_rolling_slope"], check=True)
    if "--no-runs" not in sys.argv:
        robot_figures()
    print(f"wrote {', '.join(p.name for p in sorted(IMAGES.iterdir()))}")
    return 0


RUNS = [  # (name, netspec run arguments, plots to keep)
    ("forward_walking", ["--behaviour", "forward_walking", "--duration", "120"],
     ["joints", "trajectory"]),
    ("backward_walking", ["--behaviour", "backward_walking", "--duration", "120"], ["joints"]),
    ("ball_flat", ["--behaviour", "ball_rolling_flat", "--scene", "ball_flat", "--duration",
                   "180"], ["trajectory", "joints"]),
    ("ball_slope_15", ["--behaviour", "ball_rolling_flat", "--scene", "ball_slope",
                       "--slope-deg", "15", "--duration", "180"], ["inclination", "joints"]),
    ("ball_slope_25", ["--behaviour", "ball_rolling_flat", "--scene", "ball_slope",
                       "--slope-deg", "25", "--duration", "180"], ["inclination"]),
]


def robot_figures() -> None:
    """Seed-0 runs whose plots the README and docs/experiments.md show."""
    for name, run_args, keep in RUNS:
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "run"
            subprocess.run([sys.executable, "-m", "netspec.cli", "run", str(NETWORK), "--out",
                            str(out), *run_args], check=True)
            for plot in keep:
                (IMAGES / f"run_{name}_{plot}.png").write_bytes((out / f"{plot}.png")
                                                                .read_bytes())


if __name__ == "__main__":
    sys.exit(main())
