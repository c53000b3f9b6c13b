#!/usr/bin/env python3
"""Growing kitchens: N counters, L loaves with S slices each, all loaves on counter 0; the goal
puts K named loaves on the stool. Writes one .cat per size and times `catplan plan` on it.

Usage: python3 bench/kitchen_scale.py [--sizes 10,100,1000] [--search gbfs --heuristic hff]
"""
import argparse, os, subprocess, sys, tempfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCHEMA = open(os.path.join(ROOT, "examples/kitchen/kitchen.cat")).read().split("instance start")[0]
MOVE = """
rule move {
  keep   { loaf : BreadLoaf;  from, to : Thing }
  delete { r : InOn { above = loaf, below = from } }
  add    { r2 : InOn { above = loaf, below = to } }
  forbid { x : InOn { below = loaf } }
  cost 1
}
"""


def kitchen(loaves, slices, counters, goal_loaves):
    out = [SCHEMA, "instance big : Kitchen {", "  stool : Stool", '  stool.stool_is.name = "stool"']
    for c in range(counters):
        out.append(f"  c{c} : Countertop")
        out.append(f'  c{c}.counter_is.name = "counter {c}"')
    for l in range(loaves):
        out.append(f"  loaf{l} : BreadLoaf")
        out.append(f'  loaf{l}.loaf_is.name = "loaf {l}"')
        out.append(f"  on{l} : InOn {{ above = loaf{l}, below = c{l % counters} }}")
        names = ", ".join(f"s{l}_{i}" for i in range(slices))
        out.append(f"  {names} : BreadSlice {{ slice_of = loaf{l} }}")
    out.append("}")
    out.append(MOVE)
    goal = []
    for g in range(goal_loaves):
        goal.append(f"    r{g} : InOn {{ above = @loaf{g}, below = @stool }}")
    out.append("problem serve_many : Kitchen {\n  init big\n  rules move\n  goal {\n" + "\n".join(goal) + "\n  }\n}\n")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default="10,100,1000")
    ap.add_argument("--slices", type=int, default=8)
    ap.add_argument("--goal", type=int, default=3)
    ap.add_argument("--search", default="gbfs")
    ap.add_argument("--heuristic", default="hff")
    ap.add_argument("--catplan", default=os.path.join(ROOT, "target", "release", "catplan"))
    a = ap.parse_args()
    if not os.path.exists(a.catplan):
        subprocess.run(["cargo", "build", "--release", "-p", "catplan"], cwd=ROOT, check=True)
    tmp = tempfile.mkdtemp()
    print(f"{'loaves':>7} {'elements':>9} {'plan':>5} {'expanded':>9} {'seconds':>8}")
    for n in map(int, a.sizes.split(",")):
        path = os.path.join(tmp, f"k{n}.cat")
        open(path, "w").write(kitchen(n, a.slices, max(2, n // 5), min(a.goal, n)))
        t = time.perf_counter()
        r = subprocess.run([a.catplan, "plan", path, "--search", a.search, "--heuristic", a.heuristic, "--json"],
                           capture_output=True, text=True)
        dt = time.perf_counter() - t
        if r.returncode != 0:
            sys.exit(f"n={n}: exit {r.returncode}: {r.stderr[-2000:]}")
        import json
        v = json.loads(r.stdout)
        elements = 1 + 1 + n * (2 + a.slices) + 2 * max(2, n // 5) + n + 1
        print(f"{n:>7} {elements:>9} {len(v['steps']):>5} {v['stats']['expanded']:>9} {dt:>8.3f}")


if __name__ == "__main__":
    main()
