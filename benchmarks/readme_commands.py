"""The README's two commands, timed as a new user meets them: from a bare clone, install included.

    .venv/bin/python benchmarks/readme_commands.py [--only main|tests] [--keep]

Clones this repository's HEAD into a new folder with nothing beside it (so a test that reads
../shared/ skips, as on a user's machine), reads the two commands from README.md (the code blocks
under "Install and run the main job" and "Install and run the tests"), runs each in a clone of its
own and prints its wall time against its target (main job under 5 minutes, tests under 8, on 2
idle cores), the exit code and the last lines of its output. Run it on an idle machine: other jobs
on the cores show up in the figures. --keep leaves the clones (their paths are printed).
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
TARGETS = {"main": 5 * 60, "tests": 8 * 60}  # s, install included
HEADINGS = {"main": "Install and run the main job", "tests": "Install and run the tests"}


def commands(readme: str) -> dict[str, str]:
    """name -> the bash command of the first code block after each heading phrase."""
    out = {}
    for name, phrase in HEADINGS.items():
        at = readme.index(phrase)
        block = re.search(r"```bash\n(.*?)\n```", readme[at:], re.S)
        out[name] = block.group(1).strip()
    return out


def run(name: str, command: str, keep: bool) -> dict:
    folder = Path(tempfile.mkdtemp(prefix=f"qdframe-readme-{name}-"))
    clone = folder / "qdframe"
    subprocess.run(["git", "clone", "-q", str(REPO), str(clone)], check=True)
    t0 = time.monotonic()
    p = subprocess.run(["bash", "-c", command], cwd=clone, capture_output=True, text=True)
    seconds = time.monotonic() - t0
    tail = (p.stdout + p.stderr).strip().splitlines()[-3:]
    if not keep:
        shutil.rmtree(folder, ignore_errors=True)
    return {"name": name, "seconds": seconds, "rc": p.returncode, "tail": tail, "folder": str(clone)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", choices=list(TARGETS))
    ap.add_argument("--keep", action="store_true")
    args = ap.parse_args(argv)
    found = commands((REPO / "README.md").read_text())
    rc = 0
    for name in [args.only] if args.only else list(TARGETS):
        r = run(name, found[name], args.keep)
        ok = r["rc"] == 0 and r["seconds"] <= TARGETS[name]
        rc |= not ok
        print(f"{name}: {r['seconds'] / 60:.1f} min (target {TARGETS[name] // 60} min), exit {r['rc']}"
              f"{'' if ok else '  <- OVER TARGET OR FAILED'}" + (f"; kept in {r['folder']}" if args.keep else ""))
        for line in r["tail"]:
            print(f"    {line}")
    return rc


if __name__ == "__main__":
    sys.exit(main())
