#!/usr/bin/env python3
"""Subgraph-monomorphism counting: catplan's compiled hom search against networkx's VF2.

Installs networkx from PyPI into bench/.venv (first run only), generates seeded random sparse
directed graphs (no self-loops, no parallel edges) and small patterns, checks that both count
the same number of monomorphisms (outside truth), and prints medians and the ratio.

Usage: python3 bench/vf2_compare.py [--sizes 100,1000,10000] [--repeat 5]
catplan's time is the whole process (start-up, JSON parsing, search); networkx's is the
matcher loop alone, so the ratio favours networkx.
"""
import argparse, json, os, random, statistics, subprocess, sys, tempfile, time, venv

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VENV = os.path.join(ROOT, "bench", ".venv")


def ensure_networkx():
    py = os.path.join(VENV, "bin", "python")
    if not os.path.exists(py):
        venv.create(VENV, with_pip=True)
    if subprocess.run([py, "-c", "import networkx"], capture_output=True).returncode != 0:
        subprocess.run([py, "-m", "pip", "install", "-q", "networkx"], check=True)
    return py


def random_digraph(n, m, seed):
    rng = random.Random(seed)
    edges = set()
    while len(edges) < m:
        a, b = rng.randrange(n), rng.randrange(n)
        if a != b:
            edges.add((a, b))
    return n, sorted(edges)


PATTERNS = {
    "path3": (3, [(0, 1), (1, 2)]),
    "triangle": (3, [(0, 1), (1, 2), (2, 0)]),
    "square": (4, [(0, 1), (1, 2), (2, 3), (3, 0)]),
    "out-star3": (4, [(0, 1), (0, 2), (0, 3)]),
}

SCHEMA = {"Ob": [{"name": "V"}, {"name": "E"}],
          "Hom": [{"name": "src", "dom": "E", "codom": "V"}, {"name": "tgt", "dom": "E", "codom": "V"}],
          "AttrType": [], "Attr": [], "equations": []}


def acset(n, edges):
    return {"V": [{"_id": i + 1} for i in range(n)],
            "E": [{"_id": k + 1, "src": a + 1, "tgt": b + 1} for k, (a, b) in enumerate(edges)]}


NX_COUNT = """
import json, sys, time, networkx as nx
from networkx.algorithms import isomorphism as iso
g, p = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
G = nx.DiGraph(); G.add_nodes_from(range(g["n"])); G.add_edges_from(map(tuple, g["edges"]))
P = nx.DiGraph(); P.add_nodes_from(range(p["n"])); P.add_edges_from(map(tuple, p["edges"]))
t = time.perf_counter()
c = sum(1 for _ in iso.DiGraphMatcher(G, P).subgraph_monomorphisms_iter())
print(json.dumps({"count": c, "seconds": time.perf_counter() - t}))
"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default="100,1000,10000")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--catplan", default=os.path.join(ROOT, "target", "release", "catplan"))
    args = ap.parse_args()
    if not os.path.exists(args.catplan):
        subprocess.run(["cargo", "build", "--release", "-p", "catplan"], cwd=ROOT, check=True)
    py = ensure_networkx()
    tmp = tempfile.mkdtemp()
    def path(name):
        return os.path.join(tmp, name)
    json.dump(SCHEMA, open(path("schema.json"), "w"))
    open(path("nx.py"), "w").write(NX_COUNT)
    print(f"{'graph':>14} {'pattern':>10} {'count':>8} {'catplan ms':>11} {'networkx ms':>12} {'ratio':>7}")
    ratios = []
    for n in map(int, args.sizes.split(",")):
        gn, ge = random_digraph(n, 3 * n, seed=n)
        json.dump(acset(gn, ge), open(path("g.json"), "w"))
        json.dump({"n": gn, "edges": ge}, open(path("g.nx.json"), "w"))
        for pname, (pn, pe) in PATTERNS.items():
            json.dump(acset(pn, pe), open(path("p.json"), "w"))
            json.dump({"n": pn, "edges": pe}, open(path("p.nx.json"), "w"))
            ct, nt, counts = [], [], set()
            for _ in range(args.repeat):
                t = time.perf_counter()
                out = subprocess.run([args.catplan, "hom", "--schema", path("schema.json"), "--monic", "--count",
                                      path("p.json"), path("g.json")], capture_output=True, text=True, check=True)
                ct.append(time.perf_counter() - t)
                counts.add(("catplan", int(out.stdout)))
                r = json.loads(subprocess.run([py, path("nx.py"), path("g.nx.json"), path("p.nx.json")],
                                              capture_output=True, text=True, check=True).stdout)
                nt.append(r["seconds"])
                counts.add(("networkx", r["count"]))
            values = {c for _, c in counts}
            if len(values) != 1:
                sys.exit(f"count mismatch on n={n} {pname}: {sorted(counts)}")
            mc, mn = statistics.median(ct) * 1e3, statistics.median(nt) * 1e3
            ratios.append(mn / mc)
            print(f"{'n=' + str(n) + ' m=' + str(3 * n):>14} {pname:>10} {values.pop():>8} {mc:>11.2f} {mn:>12.2f} {mn / mc:>6.1f}x")
    geo = statistics.geometric_mean(ratios)
    print(f"geometric mean speed-up of catplan over networkx VF2: {geo:.1f}x")


if __name__ == "__main__":
    main()
