"""Regenerate the figures the README shows (run from anywhere; nothing imports this)."""

import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([sys.executable, "-m", "netspec.cli", "simulate",
                        str(ROOT / "networks" / "dung_beetle.yaml"), "--behaviour",
                        "forward_walking", "--steps", "300", "--out", tmp, "--plot"],
                       check=True, cwd=ROOT)
        target = ROOT / "docs" / "images" / "dung_beetle_forward_walking.png"
        target.write_bytes((Path(tmp) / "traces.png").read_bytes())
        print(f"wrote {target.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
