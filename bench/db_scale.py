#!/usr/bin/env python3
"""The world in a database at scale: kitchens of about 1,000, 10,000 and 100,000 elements (L
loaves of 8 slices, each on one of L/5 counters) loaded into SQLite and PostgreSQL, then single
`move` steps applied with `catplan db apply` (each its own transaction) and a plan of moves run
with `catplan db execute`. Prints medians: the whole `apply` process, and the step itself inside
its transaction (the phases `CATPLAN_DB_TIMING=1` prints: read, match and rewrite, diff, write),
with how much of the world the step read.

Usage: python3 bench/db_scale.py [--loaves 90,900,9000] [--steps 7] [--postgres postgresql://u@host/postgres]
(without --postgres, CATPLAN_TEST_POSTGRES_URL is used if set; .ci/start-postgres.sh starts a server)
"""
import argparse, os, re, shutil, statistics, subprocess, sys, tempfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
KITCHEN = os.path.join(ROOT, "examples/kitchen/kitchen.cat")


def world_file(loaves, slices, path):
    counters = max(2, loaves // 5)
    out = [f"import {KITCHEN!r}".replace("'", '"'), "", "instance big : Kitchen {", "  stool : Stool",
           '  stool.stool_is.name = "stool"']
    for c in range(counters):
        out += [f"  c{c} : Countertop", f'  c{c}.counter_is.name = "counter {c}"']
    for l in range(loaves):
        out += [f"  loaf{l} : BreadLoaf", f'  loaf{l}.loaf_is.name = "loaf {l}"',
                f"  on{l} : InOn {{ above = loaf{l}, below = c{l % counters} }}",
                "  " + ", ".join(f"s{l}_{i}" for i in range(slices)) + f" : BreadSlice {{ slice_of = loaf{l} }}"]
    out.append("}")
    open(path, "w").write("\n".join(out) + "\n")
    return 1 + 2 * counters + loaves * (3 + slices) + 1


def timed(cmd, env=None):
    t = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True, env=env)
    dt = time.perf_counter() - t
    if r.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed: {r.stdout}{r.stderr}")
    return dt, r.stderr


PHASE = re.compile(r"^catplan-db: (.*): ([0-9.]+) ms$", re.M)


def phases(stderr):
    """The step's time inside its transaction (ms, the phases summed) and how it read."""
    laps = PHASE.findall(stderr)
    reads = [what for what, _ in laps if "read" in what]
    return sum(float(ms) for _, ms in laps), reads


def bench(catplan, world, path, steps, tmp, counters):
    timed([catplan, "db", "init", world, "--schema", KITCHEN])
    load, _ = timed([catplan, "db", "load", world, path, "big"])
    env = dict(os.environ, CATPLAN_DB_TIMING="1")
    # The rules come from kitchen.cat: the world itself is in the database, not in a file.
    runs = [timed([catplan, "db", "apply", world, KITCHEN, "--rule", "move", "--bind", f"loaf=loaf{k}",
                   "--bind", "to=stool" if k % 2 == 0 else f"to=c{k + 2}"], env) for k in range(steps)]
    inside = [phases(err) for _, err in runs]
    plan = os.path.join(tmp, "plan.txt")
    moves = range(steps, 2 * steps)
    open(plan, "w").write("".join(f"move(loaf=loaf{k}, from=c{k % counters}, to=stool)\n" for k in moves))
    execute, err = timed([catplan, "db", "execute", world, KITCHEN, plan], env)
    show, _ = timed([catplan, "db", "show", world, "--json"])
    per_step = statistics.median([sum(float(ms) for _, ms in PHASE.findall(block)) for block in
                                  err.split("catplan-db: write")[:-1]] or [0])
    return {
        "load": load, "apply": statistics.median(t for t, _ in runs),
        "step_ms": statistics.median(ms for ms, _ in inside), "read": inside[0][1][0] if inside[0][1] else "?",
        "execute": execute, "execute_step_ms": per_step, "show": show,
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--loaves", default="90,900,9000", help="comma-separated world sizes in loaves")
    ap.add_argument("--slices", type=int, default=8)
    ap.add_argument("--steps", type=int, default=7)
    ap.add_argument("--postgres", default=os.environ.get("CATPLAN_TEST_POSTGRES_URL"))
    ap.add_argument("--catplan", default=os.path.join(ROOT, "target", "release", "catplan"))
    a = ap.parse_args()
    if not os.path.exists(a.catplan):
        subprocess.run(["cargo", "build", "--release", "-p", "catplan"], cwd=ROOT, check=True)
    print(f"{'elements':>9} {'backend':>10} {'load s':>7} {'apply s':>8} {'step ms':>8} {'execute s':>10} "
          f"{'exec step ms':>12} {'show s':>7}  read")
    for loaves in [int(x) for x in a.loaves.split(",")]:
        tmp = tempfile.mkdtemp()
        try:
            path = os.path.join(tmp, "big.cat")
            n = world_file(loaves, a.slices, path)
            worlds = [("sqlite", os.path.join(tmp, "big.db"))]
            if a.postgres:
                db = f"catplan_bench_{os.getpid()}_{loaves}"
                subprocess.run(["psql", a.postgres, "-qc", f"CREATE DATABASE {db}"], check=True)
                worlds.append(("postgresql", a.postgres.rsplit("/", 1)[0] + "/" + db))
            for name, world in worlds:
                r = bench(a.catplan, world, path, a.steps, tmp, max(2, loaves // 5))
                print(f"{n:>9} {name:>10} {r['load']:7.2f} {r['apply']:8.3f} {r['step_ms']:8.1f} "
                      f"{r['execute']:10.3f} {r['execute_step_ms']:12.1f} {r['show']:7.2f}  {r['read']}", flush=True)
            if a.postgres:
                subprocess.run(["psql", a.postgres, "-qc", f"DROP DATABASE {db}"], check=True)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
