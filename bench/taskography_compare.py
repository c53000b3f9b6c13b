#!/usr/bin/env python3
"""Taskography both ways: the PDDL route and the categorical one, side by side.

For each problem: `catplan import --from taskography PROBLEM.pddl -o p.cat`, then
`catplan plan p.cat` (categorical) and `catplan plan --pddl domain.pddl PROBLEM.pddl` (PDDL),
with the same search and heuristic; prints a Markdown table of plan length, wall time of the
`plan` process (best of --repeat runs), expansions and ground actions. Release build.

    python3 bench/taskography_compare.py                 # the 8 rows of BENCHMARKS.md
    python3 bench/taskography_compare.py --set v2tiny10 --problems 0-39 --search lazy-gbfs --heuristic hff
"""

import argparse
import json
import os
import subprocess
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "..", "shared", "benchmarks", "taskography")

# (set, problem, search, heuristic): the rows of BENCHMARKS.md.
ROWS = [("v2tiny1", p, "astar", "hmax") for p in range(4)] + [("v2tiny10", p, "lazy-gbfs", "hff") for p in range(4)]


def plan(catplan, args, search, heuristic, repeat):
    """Best wall time of `catplan plan ARGS --json` and what the last run said."""
    best, out = float("inf"), None
    for _ in range(repeat):
        start = time.perf_counter()
        r = subprocess.run([catplan, "plan", *args, "--search", search, "--heuristic", heuristic, "--json",
                            "--max-time", "300"], capture_output=True, text=True)
        best = min(best, time.perf_counter() - start)
        out = json.loads(r.stdout) if r.stdout.strip() else {"status": r.stderr.strip()[:80]}
    return best, out


def cell(wall, out):
    if out.get("status") != "solved":
        return f"{out.get('status')} / {wall:.2f} s", "-", "-"
    s = out["stats"]
    return f"{int(out['cost'])} / {wall:.2f} s", f"{s['expanded']:,}", f"{s.get('ground_actions', 0):,}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--catplan", default=os.path.join(ROOT, "target", "release", "catplan"))
    ap.add_argument("--set", help="one problem set (v2tiny1, v2tiny10, ...) instead of the 8 rows")
    ap.add_argument("--problems", default="0-3", help="with --set: a range a-b")
    ap.add_argument("--search", default="lazy-gbfs")
    ap.add_argument("--heuristic", default="hff")
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    rows = ROWS
    if a.set:
        lo, hi = (int(x) for x in a.problems.split("-"))
        rows = [(a.set, p, a.search, a.heuristic) for p in range(lo, hi + 1)]
    print("| problem | search | categorical: length / time | PDDL: length / time | expanded (cat / PDDL) "
          "| ground actions (cat / PDDL) |")
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for st, p, search, heuristic in rows:
            folder = os.path.join(DATA, "taskography" + st)
            problem = os.path.join(folder, f"problem{p}.pddl")
            cat = os.path.join(tmp, f"{st}_{p}.cat")
            subprocess.run([a.catplan, "import", "--from", "taskography", problem, "-o", cat], check=True)
            c = cell(*plan(a.catplan, [cat], search, heuristic, a.repeat))
            d = cell(*plan(a.catplan, ["--pddl", os.path.join(folder, "domain.pddl"), problem], search, heuristic,
                           a.repeat))
            name = st.replace("v2", "v2 ")
            print(f"| {name} p{p} | {search}/{heuristic} | {c[0]} | {d[0]} | {c[1]} / {d[1]} | {c[2]} / {d[2]} |",
                  flush=True)


if __name__ == "__main__":
    main()
