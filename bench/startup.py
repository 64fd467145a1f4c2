"""What a fresh interpreter pays to import the training stack, with and without the garbage collector
paused (``humanoid_rl.startup.heavy_imports``, as the entry points import it).

Each of ``--runs`` rounds starts one process of each kind, one after the other. The table gives,
as the median and the range over the rounds, the CPU time of the import itself (measured in the
process) and of the whole process (user + system, from the operating system: the import, and the
interpreter's collection as it exits, which leaves out frozen objects), and how many full
collections the import made.

    python bench/startup.py --runs 5
"""

from __future__ import annotations

import argparse
import json
import resource
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STACK = "import humanoid_rl.agents, humanoid_rl.evaluation.walking"
START = "import time\nt = time.process_time()\n"
PROBE = "import gc, json\nprint(json.dumps([time.process_time() - t, gc.get_stats()[2]['collections']]))"
KINDS = {
    "collector on": f"{START}{STACK}\n{PROBE}",
    "collector paused (heavy_imports)": (
        f"{START}from humanoid_rl.startup import heavy_imports\nwith heavy_imports():\n    {STACK}\n{PROBE}"
    ),
}


def cpu_seconds_of(code: str) -> tuple[float, float, int]:
    """The CPU time of a fresh ``python -c code``, and the import's CPU time and full collections it reports."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    imported, collections = json.loads(out.stdout.strip().splitlines()[-1])
    return cpu, imported, collections


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--runs", type=int, default=5)
    args = p.parse_args(argv)
    cpu_seconds_of(KINDS["collector on"])  # the first import reads every file from disk: left out
    rows: dict[str, list[tuple[float, float, int]]] = {k: [] for k in KINDS}
    for _ in range(args.runs):
        for kind, code in KINDS.items():
            rows[kind].append(cpu_seconds_of(code))
    print(f"| `{STACK}` | import, CPU s | range | process, CPU s | range | full collections |")
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    for kind, got in rows.items():
        cells = []
        for i in (1, 0):
            v = [row[i] for row in got]
            cells += [f"{statistics.median(v):.2f}", f"{min(v):.2f}-{max(v):.2f}"]
        print(f"| {kind} | {' | '.join(cells)} | {got[0][2]} |")


if __name__ == "__main__":
    main()
