#!/usr/bin/env python3
"""Growing categorical worlds, timed with a catplan binary (issue 13, item 6).

Three worlds, each written as a .cat problem per size:
  battery   a robot on an N x N grid of rooms (doors both ways), `battery : Int`, moves guarded
            by `where ?b >= 1` and draining one unit, recharge at docks on the diagonal; goal: the
            far corner (`--far-docks`: the only docks in the other two corners). Sizes are N (8 = the 8 x 8 grid).
  kitchen   loaves on counters, slicing a whole loaf on the board creates two slices (part of
            their loaf: moving the loaf moves its slices); goal: some loaves sliced and on the
            stool. Sizes are objects (loaves and counters).
  building  items in boxes on carts, rooms on floors (two levels of implied effects), a lift
            between the floors; goal: box 0 on floor 2 but not in the hall (a goal `forbid`).
            Sizes are items.

Every file is checked with `catplan check`, every plan found is checked with `catplan validate`.
For each size and configuration it prints wall time, expansions, expansions per second, peak
memory (the child's maximum resident set, from wait4) and the status.

Usage:
  python3 bench/cat_scale.py [--world battery,kitchen,building] [--sizes battery=8,16:kitchen=10,100]
      [--configs default,astar-hmax,lazy-hff,ucs] [--no-ground-too] [--max-time 120]
      [--catplan target/release/catplan] [--keep DIR] [--json]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# ---------------------------------------------------------------- battery grid


def battery_world(n, numeric_goal=None, unnamed=False, exhaust=False, far_docks=False):
    """The N x N battery grid; `numeric_goal` (an int) asks for that much battery left at the
    goal (left out while it is None); `exhaust` puts the goal in a room no door reaches, so that
    a search expands every reachable state and proves it; `far_docks` puts the only two docks in
    the other two corners with a battery of N - 1, so that every plan detours through one of
    them and most shortest paths of the grid run dry (the numbers matter)."""
    step = max(2, n // 4)
    cap = n - 1 if far_docks else 2 * step
    out = [
        "schema Nav {",
        "  ob Robot, Room, At, Door, Dock",
        "  hom who : At -> Robot",
        "  hom loc : At -> Room",
        "  hom door_from, door_to : Door -> Room",
        "  hom dock_at : Dock -> Room",
        "  attrtype N = Int",
        "  attr battery : Robot -> N",
        "  unique At(who, loc)",
        "}",
        "instance grid : Nav {",
        f"  bot : Robot {{ battery = {cap} }}",
    ]
    rooms = [f"r{i}_{j}" for i in range(n) for j in range(n)]
    for k in range(0, len(rooms), 32):
        out.append("  " + ", ".join(rooms[k:k + 32]) + " : Room")
    if exhaust:
        out.append("  nowhere : Room")
    out.append("  p : At { who = bot, loc = r0_0 }")
    k = 0
    for i in range(n):
        for j in range(n):
            for a, b in ((i + 1, j), (i, j + 1)):
                if a < n and b < n:
                    out.append(f"  d{k} : Door {{ door_from = r{i}_{j}, door_to = r{a}_{b} }}")
                    out.append(f"  d{k + 1} : Door {{ door_from = r{a}_{b}, door_to = r{i}_{j} }}")
                    k += 2
    docks = [(0, 0, n - 1), (1, n - 1, 0)] if far_docks else [(i, i, i) for i in range(0, n, step)]
    for k, i, j in docks:
        out.append(f"  k{k} : Dock {{ dock_at = r{i}_{j} }}")
    out.append("}")
    out.append(f"""
rule move {{
  keep   {{ r : Robot {{ battery = ?b }}; d : Door; x, y : Room; d.door_from = x; d.door_to = y }}
  delete {{ p : At {{ who = r, loc = x }} }}
  add    {{ q : At {{ who = r, loc = y }} }}
  where ?b >= 1
  set r.battery = ?b - 1
}}

rule recharge {{
  keep {{ r : Robot {{ battery = ?b }}; k : Dock; x : Room; k.dock_at = x; p : At {{ who = r, loc = x }} }}
  where ?b < {cap}
  set r.battery = {cap}
}}
""")
    out.append("problem reach : Nav {")
    out.append("  init grid")
    if not unnamed:
        out.append("  named")
    out.append("  rules move, recharge")
    out.append(battery_goal("@nowhere" if exhaust else f"@r{n - 1}_{n - 1}", numeric_goal))
    out.append("}")
    return "\n".join(out) + "\n", n * n + 1 + 1 + 4 * n * (n - 1) + len(docks)


def battery_goal(far, numeric_goal):
    """The goal clause: the robot in room `far` (with at least `numeric_goal` left)."""
    if numeric_goal is None:
        return f"  goal {{ g : At {{ who = @bot, loc = {far} }} }}"
    return (f"  goal {{ g : At {{ who = @bot, loc = {far} }}; @bot.battery = ?e }}\n"
            f"  where ?e >= {numeric_goal}")


# ---------------------------------------------------------------- bread kitchen

KITCHEN_SCHEMA = """schema Kitchen {
  ob Thing, BreadLoaf, BreadSlice, Countertop, Stool, Board, InOn, Whole
  hom loaf_is    : BreadLoaf  -> Thing       # is-a
  hom slice_of   : BreadSlice -> BreadLoaf   # part-of: slices go where their loaf goes
  hom counter_is : Countertop -> Thing
  hom stool_is   : Stool      -> Thing
  hom board_is   : Board      -> Thing
  hom above, below : InOn -> Thing           # above is in/on below
  hom whole : Whole -> BreadLoaf             # a loaf not yet sliced
  unique InOn(above, below)
  unique Whole(whole)
}
"""

KITCHEN_RULES = """
rule move {
  keep   { loaf : BreadLoaf;  from, to : Thing }
  delete { r : InOn { above = loaf, below = from } }
  add    { r2 : InOn { above = loaf, below = to } }
  forbid { x : InOn { below = loaf } }
  cost 1
}

rule slice {
  keep   { loaf : BreadLoaf; b : Board; on : InOn { above = loaf, below = b } }
  delete { w : Whole { whole = loaf } }
  add    { s1, s2 : BreadSlice { slice_of = loaf } }
  cost 1
}
"""


def kitchen_world(objects, goal_loaves=3):
    """`objects` things: four fifths loaves (half of them already sliced), the rest counters."""
    loaves = max(1, objects * 4 // 5)
    counters = max(1, objects - loaves)
    out = [KITCHEN_SCHEMA, "instance big : Kitchen {", "  stool : Stool", "  board : Board"]
    out += [f"  c{c} : Countertop" for c in range(counters)]
    elements = 2 * 2 + 2 * counters
    for l in range(loaves):
        out.append(f"  loaf{l} : BreadLoaf")
        out.append(f"  on{l} : InOn {{ above = loaf{l}.loaf_is, below = c{l % counters}.counter_is }}")
        elements += 3
        if l % 2 == 1:
            out.append(f"  s{l}_0, s{l}_1 : BreadSlice {{ slice_of = loaf{l} }}")
            elements += 2
        else:
            out.append(f"  w{l} : Whole {{ whole = loaf{l} }}")
            elements += 1
    out.append("}")
    out.append(KITCHEN_RULES)
    goal = []
    for g in range(min(goal_loaves, loaves)):
        goal.append(f"    g{g} : InOn {{ above = @loaf{g}.loaf_is, below = @stool.stool_is }}")
        goal.append(f"    sl{g} : BreadSlice {{ slice_of = @loaf{g} }}")
    out.append("problem serve : Kitchen {\n  init big\n  named\n  rules move, slice\n  goal {\n"
               + "\n".join(goal) + "\n  }\n}\n")
    return "\n".join(out), elements


# ---------------------------------------------------------------- building

BUILDING_SCHEMA = """schema Building {
  ob Floor, Room, Door, Cart, Box, Item, CartAt, BoxOn, ItemIn
  hom room_floor : Room -> Floor             # rooms on floors
  hom door_from, door_to : Door -> Room
  hom cart_of : CartAt -> Cart
  hom cart_room : CartAt -> Room
  hom box_of : BoxOn -> Box
  hom box_cart : BoxOn -> Cart               # a box goes where its cart goes
  hom item_of : ItemIn -> Item
  hom item_box : ItemIn -> Box               # an item goes where its box goes
  unique CartAt(cart_of, cart_room)
  unique BoxOn(box_of, box_cart)
  unique ItemIn(item_of, item_box)
}
"""

BUILDING_RULES = """
rule push {
  keep   { c : Cart; d : Door; x, y : Room; d.door_from = x; d.door_to = y }
  nonmonic Floor
  delete { a : CartAt { cart_of = c, cart_room = x } }
  add    { a2 : CartAt { cart_of = c, cart_room = y } }
}

rule shift {
  keep   { b : Box; c1, c2 : Cart; r : Room;
           a1 : CartAt { cart_of = c1, cart_room = r }; a2 : CartAt { cart_of = c2, cart_room = r } }
  delete { o : BoxOn { box_of = b, box_cart = c1 } }
  add    { o2 : BoxOn { box_of = b, box_cart = c2 } }
}
"""


def building_world(items, rooms_per_floor=4):
    """Two floors of `rooms_per_floor` rooms in a row, each floor's room 0 its hall, a lift
    between the halls; items five to a box, boxes two to a cart, carts in floor 1's rooms."""
    boxes = max(1, (items + 4) // 5)
    carts = max(1, (boxes + 1) // 2)
    out = [BUILDING_SCHEMA, "instance site : Building {", "  f1, f2 : Floor"]
    rooms = [f"hall{f}" if i == 0 else f"room{f}_{i}" for f in (1, 2) for i in range(rooms_per_floor)]
    for f in (1, 2):
        for i in range(rooms_per_floor):
            out.append(f"  {rooms[(f - 1) * rooms_per_floor + i]} : Room {{ room_floor = f{f} }}")
    doors = []
    for f in (1, 2):
        row = rooms[(f - 1) * rooms_per_floor:f * rooms_per_floor]
        doors += list(zip(row, row[1:]))
    doors.append(("hall1", "hall2"))
    for k, (a, b) in enumerate(doors):
        out.append(f"  d{2 * k} : Door {{ door_from = {a}, door_to = {b} }}")
        out.append(f"  d{2 * k + 1} : Door {{ door_from = {b}, door_to = {a} }}")
    for c in range(carts):
        room = rooms[1 + c % (rooms_per_floor - 1)] if rooms_per_floor > 1 else rooms[0]
        out.append(f"  cart{c} : Cart")
        out.append(f"  ca{c} : CartAt {{ cart_of = cart{c}, cart_room = {room} }}")
    for b in range(boxes):
        out.append(f"  box{b} : Box")
        out.append(f"  bo{b} : BoxOn {{ box_of = box{b}, box_cart = cart{b // 2} }}")
    for i in range(items):
        out.append(f"  item{i} : Item")
        out.append(f"  ii{i} : ItemIn {{ item_of = item{i}, item_box = box{i // 5} }}")
    out.append("}")
    out.append(BUILDING_RULES)
    out.append("""problem deliver : Building {
  init site
  named
  rules push, shift
  goal {
    c : Cart
    r : Room
    o : BoxOn { box_of = @box0, box_cart = c }
    a : CartAt { cart_of = c, cart_room = r }
    r.room_floor = @f2
  }
  forbid { r = @hall2 }
}
""")
    elements = 2 + 2 * rooms_per_floor + 2 * len(doors) + 2 * carts + 2 * boxes + 2 * items
    return "\n".join(out), elements


# ---------------------------------------------------------------- running

WORLDS = {
    # name: (generator, default sizes, has a ground form without numbers)
    "battery": (battery_world, [8, 16, 32, 64, 128], True),
    "kitchen": (kitchen_world, [10, 100, 1000, 5000], False),
    "building": (building_world, [10, 100, 1000, 5000], True),
}

CONFIGS = {
    "default": [],
    "astar-hmax": ["--search", "astar", "--heuristic", "hmax"],
    "lazy-hff": ["--search", "lazy-gbfs", "--heuristic", "hff"],
    "ucs": ["--search", "ucs"],
    "astar-blind": ["--search", "astar", "--heuristic", "blind"],
}


def json_rate(out):
    """Expansions per second of search time in a `--json` result (0 if unreadable)."""
    try:
        st = json.loads(out)["stats"]
        return st["expanded"] / st["time_secs"]
    except (ValueError, KeyError, ZeroDivisionError, TypeError):
        return 0.0


def run(cmd):
    """Run `cmd`; (exit code, stdout, stderr, wall seconds, peak resident MB of the child)."""
    t = time.perf_counter()
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        p = subprocess.Popen(cmd, stdout=out, stderr=err)
        try:
            _, status, usage = os.wait4(p.pid, 0)
        except KeyboardInterrupt:
            p.kill()
            raise
        p.returncode = os.waitstatus_to_exitcode(status)
        dt = time.perf_counter() - t
        out.seek(0)
        err.seek(0)
        return p.returncode, out.read().decode(), err.read().decode(), dt, usage.ru_maxrss / 1024


def check(catplan, path):
    """`catplan check` must accept the generated file."""
    r = subprocess.run([catplan, "check", path], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"{path}: catplan check failed:\n{r.stdout}{r.stderr}")


def validate(catplan, path, plan):
    """`catplan validate` on a plan found; True when it accepts."""
    r = subprocess.run([catplan, "validate", path, "--plan", plan], capture_output=True, text=True)
    return r.returncode == 0


def measure(a, world, size, config, no_ground, tmp):
    """One run: generate, check, plan, validate; a result row."""
    gen = WORLDS[world][0]
    kwargs = {}
    if world == "battery":
        kwargs = {"numeric_goal": a.numeric_goal, "unnamed": a.unnamed, "exhaust": a.exhaust,
                  "far_docks": a.far_docks}
    text, elements = gen(size, **kwargs)
    path = os.path.join(tmp, f"{world}{size}.cat")
    with open(path, "w") as f:
        f.write(text)
    check(a.catplan, path)
    plan = os.path.join(tmp, f"{world}{size}-{config}{'-ng' if no_ground else ''}.plan")
    cmd = [a.catplan, "plan", path, "--json", "--plan-out", plan, "--max-time", str(a.max_time)]
    cmd += CONFIGS[config] + (["--no-ground"] if no_ground else [])
    if a.max_memory:
        cmd += ["--max-memory", str(a.max_memory)]
    code, out, err, wall, rss = run(cmd)
    for _ in range(a.repeat - 1):
        again = run(cmd)
        if again[0] == code and json_rate(again[1]) > json_rate(out):
            code, out, err, wall, rss = again
    path_note = ""
    if world == "battery" and a.exhaust:
        path_note += " (exhaust)"
    if world == "battery" and a.far_docks:
        path_note += " (far docks)"
    if world == "battery" and a.numeric_goal is not None:
        path_note += f" (goal battery >= {a.numeric_goal})"
    row = {"world": world + path_note, "size": size, "elements": elements,
           "config": config + (" --no-ground" if no_ground else ""), "wall_s": wall,
           "peak_mb": rss, "exit": code}
    try:
        v = json.loads(out)
    except ValueError:
        row.update(status=f"exit {code}: {err.strip()[-200:]}", expanded=None, rate=None, cost=None)
        return row
    st = v.get("stats", {})
    status = v.get("status", "?") + (f" ({v['limit']})" if v.get("limit") else "")
    if v.get("status") == "solved" and os.path.exists(plan) and not validate(a.catplan, path, plan):
        status = "solved, INVALID plan"
    secs = st.get("time_secs") or wall
    row.update(status=status, expanded=st.get("expanded"), cost=v.get("cost"),
               rate=(st.get("expanded") or 0) / secs if secs else None, search_s=secs)
    return row


def sizes_of(spec):
    """`battery=8,16:kitchen=10` -> {"battery": [8, 16], "kitchen": [10]}."""
    out = {}
    for part in filter(None, spec.split(":")):
        name, vals = part.split("=")
        out[name] = [int(x) for x in vals.split(",")]
    return out


def fmt(row):
    """A table line."""
    def num(x, f):
        return "-" if x is None else format(x, f)
    return (f"| {row['world']} | {row['size']} | {row['elements']} | `{row['config']}` | {row['status']} "
            f"| {num(row.get('cost'), '.0f')} | {num(row['expanded'], 'd')} | {num(row['rate'], '.0f')} "
            f"| {row['wall_s']:.2f} | {row['peak_mb']:.0f} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--world", default="battery,kitchen,building")
    ap.add_argument("--sizes", default="", help="per world, e.g. battery=8,16:kitchen=10,100")
    ap.add_argument("--configs", default="default,astar-hmax,lazy-hff")
    ap.add_argument("--no-ground-too", action="store_true",
                    help="also run each configuration with --no-ground where the world has a ground form")
    ap.add_argument("--only-no-ground", action="store_true", help="run every configuration with --no-ground")
    ap.add_argument("--numeric-goal", type=int, default=None,
                    help="battery: ask for this much battery left at the goal (needs goal `where`)")
    ap.add_argument("--unnamed", action="store_true", help="battery: leave out `named` (rooms up to isomorphism)")
    ap.add_argument("--far-docks", action="store_true",
                    help="battery: the only docks in the two other corners, battery N - 1 (a plan must detour)")
    ap.add_argument("--exhaust", action="store_true",
                    help="battery: a goal room no door reaches (every reachable state is expanded)")
    ap.add_argument("--repeat", type=int, default=1, help="run each configuration this often, keep the fastest")
    ap.add_argument("--max-time", type=float, default=120)
    ap.add_argument("--max-memory", type=float, default=4000, help="MB (default 4000: a search must not take the machine down)")
    ap.add_argument("--catplan", default=os.path.join(ROOT, "target", "release", "catplan"))
    ap.add_argument("--keep", default=None, help="write the .cat files and plans to this directory")
    ap.add_argument("--json", action="store_true", help="print one JSON object a run instead of a table")
    a = ap.parse_args()
    if not os.path.exists(a.catplan):
        sys.exit(f"no catplan binary at {a.catplan} (cargo build --release -p catplan)")
    tmp = a.keep or tempfile.mkdtemp()
    os.makedirs(tmp, exist_ok=True)
    chosen = sizes_of(a.sizes)
    if not a.json:
        print("| world | size | elements | configuration | status | cost | expanded | expanded/s | wall s | peak MB |")
        print("|---|---:|---:|---|---|---:|---:|---:|---:|---:|")
    for world in a.world.split(","):
        for size in chosen.get(world, WORLDS[world][1]):
            for config in a.configs.split(","):
                variants = [a.only_no_ground]
                if a.no_ground_too and WORLDS[world][2] and not a.only_no_ground:
                    variants.append(True)
                for ng in variants:
                    row = measure(a, world, size, config, ng, tmp)
                    print(json.dumps(row) if a.json else fmt(row), flush=True)


if __name__ == "__main__":
    main()
