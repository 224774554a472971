"""Write the figure the README shows: docs/figures/paper-table5_top_view.png.

Run from the checkout (a few seconds):

    python scripts/make_figures.py

It flies the shipped mission with the command line, ``bauv mission paper-table5 --plot``, into
a temporary directory, and copies the mission's top view (``mission_top_view.png``) into
docs/figures/. The figure comes from the result files alone, as every ``bauv plot`` figure
does; ``--keep DIR`` keeps the whole result directory and all its figures there instead.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

DOCS = Path(__file__).resolve().parent.parent / "docs" / "figures"
MISSION = "paper-table5"
#: Figure of the result directory -> file under docs/figures/.
SHOWN = {"mission_top_view.png": f"{MISSION}_top_view.png"}


def fly(out: Path) -> None:
    command = [sys.executable, "-m", "bauv_cli", "mission", MISSION, "--out", str(out), "--plot"]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(command[2:])} exited with {done.returncode}:\n{done.stderr}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--keep", type=Path, help="keep the result directory here")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        out = args.keep or Path(scratch) / MISSION
        fly(out)
        DOCS.mkdir(parents=True, exist_ok=True)
        for source, target in SHOWN.items():
            shutil.copyfile(out / "figures" / source, DOCS / target)
            print(f"wrote {DOCS / target}")


if __name__ == "__main__":
    main()
