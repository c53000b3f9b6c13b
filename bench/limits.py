#!/usr/bin/env python3
"""How well `catplan plan` keeps its limits: wall time past `--max-time`, and peak memory
against `--max-memory`, on the IPC sample's hardest problems (those the default search does
not solve in the limit: grounding, relaxation and landmark builds and the search all run into
it) and on a C-set world with huge states (3,000 interchangeable loaves, where one expansion
makes thousands of successors).

Usage: python3 bench/limits.py [--catplan target/release/catplan] [--max-time 5] [--ipc DIR]
Prints a Markdown table: the problem, the limit, the search's own clock (`time_secs`), the
process's wall time and how far past the limit each ended.
"""
import argparse, glob, json, os, subprocess, sys, tempfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOMAINS = ["visitall-sat14-strips", "barman-sat14-strips", "childsnack-sat14-strips", "termes-sat18-strips",
           "parcprinter-sat11-strips"]
# Problems whose input itself is big: psr-small p25's domain has 9,400 actions in 260,000 lines,
# whose reading and translation take seconds of the budget.
EXTRA = [("psr-small", "p25-s40-n3-l4-f10.pddl", "p25-domain.pddl")]


def bakery(loaves):
    """The loaves world of crates/catplan/tests/cli_limits.rs: slicing creates slices."""
    out = ["schema Bakery {", "  ob Loaf, Slice, Table, On", "  hom slice_of : Slice -> Loaf",
           "  hom on_loaf : On -> Loaf", "  hom on_table : On -> Table", "  unique On(on_loaf)", "}",
           "instance start : Bakery {", "  t1, t2 : Table"]
    for i in range(loaves):
        out += [f"  l{i} : Loaf", f"  o{i} : On {{ on_loaf = l{i}, on_table = t1 }}"]
    out += ["}", "rule slice : Bakery {", "  keep { l : Loaf }", "  add { s : Slice { slice_of = l } }", "}",
            "rule carry : Bakery {", "  keep { l : Loaf; a, b : Table }",
            "  delete { o : On { on_loaf = l, on_table = a } }", "  add { p : On { on_loaf = l, on_table = b } }", "}",
            "problem many : Bakery {", "  init start", "  rules slice, carry",
            "  goal { s1, s2, s3, s4, s5, s6 : Slice { slice_of = @l0 } }", "}"]
    return "\n".join(out) + "\n"


def run(catplan, args, max_time):
    """Runs `catplan plan ARGS --max-time T --json`; (status, limit, time_secs, wall, peak MB)."""
    start = time.monotonic()
    kill = max_time * 10 + 30
    try:
        p = subprocess.run([catplan, "plan", *args, "--max-time", str(max_time), "--json"], capture_output=True,
                           text=True, timeout=kill)
    except subprocess.TimeoutExpired:
        return f"killed at {kill:g} s", "time", None, time.monotonic() - start, 0.0
    wall = time.monotonic() - start
    try:
        v = json.loads(p.stdout)
        return v["status"], v.get("limit"), v["stats"]["time_secs"], wall, v["stats"]["peak_memory_mb"]
    except (json.JSONDecodeError, KeyError):
        return f"exit {p.returncode}", None, None, wall, 0.0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--catplan", default=os.path.join(ROOT, "target/release/catplan"))
    ap.add_argument("--max-time", type=float, default=5.0)
    ap.add_argument("--ipc", default=os.path.join(ROOT, "..", "shared", "benchmarks", "ipc"))
    ap.add_argument("--per-domain", type=int, default=2, help="the largest N problems of each domain")
    a = ap.parse_args()
    cases = []
    for d in DOMAINS:
        probs = sorted(p for p in glob.glob(os.path.join(a.ipc, d, "*.pddl")) if "domain" not in os.path.basename(p))
        for p in probs[-a.per_domain:]:
            domain = os.path.join(a.ipc, d, "domain.pddl")
            if not os.path.exists(domain):
                domain = p.replace(".pddl", "-domain.pddl")
            cases.append((f"{d}/{os.path.basename(p)}", ["--pddl", domain, p]))
    for d, p, domain in EXTRA:
        if os.path.exists(os.path.join(a.ipc, d, p)):
            cases.append((f"{d}/{p}", ["--pddl", os.path.join(a.ipc, d, domain), os.path.join(a.ipc, d, p)]))
    tmp = tempfile.mkdtemp(prefix="catplan-limits-")
    cat = os.path.join(tmp, "bakery3000.cat")
    with open(cat, "w") as f:
        f.write(bakery(3000))
    for search in (["--search", "astar", "--heuristic", "blind"], ["--search", "bfs"], []):
        cases.append((f"bakery 3000 loaves {' '.join(search) or '(default)'}", [cat, *search]))
    print(f"`{' '.join(sys.argv)}`, limit {a.max_time:g} s\n")
    print("| problem | status | limit | search clock (s) | wall (s) | past the limit (s) | peak MB |")
    print("|---|---|---|---|---|---|---|")
    worst = 0.0
    for name, args in cases:
        status, limit, secs, wall, peak = run(a.catplan, args, a.max_time)
        past = wall - a.max_time if limit == "time" else None
        worst = max(worst, past or 0.0)
        fmt = lambda x: "" if x is None else f"{x:.2f}"
        print(f"| {name} | {status} | {limit or ''} | {fmt(secs)} | {wall:.2f} | {fmt(past)} | {peak:.0f} |")
    print(f"\nWorst wall time past the limit: {worst:.2f} s")


if __name__ == "__main__":
    main()
