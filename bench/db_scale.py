#!/usr/bin/env python3
"""The world in a database at scale: a kitchen of about 100,000 elements (L loaves of 8 slices,
each on one of L/5 counters) loaded into SQLite and PostgreSQL, then single `move` steps applied
with `catplan db apply` (each its own transaction, the whole process timed). Prints the medians;
`CATPLAN_DB_TIMING=1` makes each step print its phases (read, match and rewrite, diff, write).

Usage: python3 bench/db_scale.py [--loaves 9000] [--steps 5] [--postgres postgresql://u@host/postgres]
(without --postgres, CATPLAN_TEST_POSTGRES_URL is used if set; .ci/start-postgres.sh starts a server)
"""
import argparse, os, statistics, subprocess, sys, tempfile, time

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


def timed(cmd):
    t = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True)
    dt = time.perf_counter() - t
    if r.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed: {r.stdout}{r.stderr}")
    return dt


def bench(catplan, world, path, steps):
    timed([catplan, "db", "init", world, "--schema", KITCHEN])
    load = timed([catplan, "db", "load", world, path, "big"])
    # The rules come from kitchen.cat: the world itself is in the database, not in a file.
    applies = [timed([catplan, "db", "apply", world, KITCHEN, "--rule", "move", "--bind", f"loaf=loaf{k}",
                      "--bind", "to=stool" if k % 2 == 0 else f"to=c{k + 2}"]) for k in range(steps)]
    show = timed([catplan, "db", "show", world, "--json"])
    return load, statistics.median(applies), show


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--loaves", type=int, default=9000)
    ap.add_argument("--slices", type=int, default=8)
    ap.add_argument("--steps", type=int, default=5)
    ap.add_argument("--postgres", default=os.environ.get("CATPLAN_TEST_POSTGRES_URL"))
    ap.add_argument("--catplan", default=os.path.join(ROOT, "target", "release", "catplan"))
    a = ap.parse_args()
    if not os.path.exists(a.catplan):
        subprocess.run(["cargo", "build", "--release", "-p", "catplan"], cwd=ROOT, check=True)
    tmp = tempfile.mkdtemp()
    path = os.path.join(tmp, "big.cat")
    n = world_file(a.loaves, a.slices, path)
    check = timed([a.catplan, "check", path])
    print(f"world: {n} elements ({a.loaves} loaves); `catplan check` of the .cat file: {check:.2f} s")
    print(f"{'backend':>10} {'load s':>8} {'apply s (median)':>17} {'show --json s':>14}")
    worlds = [("sqlite", os.path.join(tmp, "big.db"))]
    if a.postgres:
        db = f"catplan_bench_{os.getpid()}"
        subprocess.run(["psql", a.postgres, "-qc", f"CREATE DATABASE {db}"], check=True)
        worlds.append(("postgresql", a.postgres.rsplit("/", 1)[0] + "/" + db))
    for name, world in worlds:
        load, apply, show = bench(a.catplan, world, path, a.steps)
        print(f"{name:>10} {load:8.2f} {apply:17.3f} {show:14.2f}")
    if a.postgres:
        subprocess.run(["psql", a.postgres, "-qc", f"DROP DATABASE {db}"], check=True)


if __name__ == "__main__":
    main()
