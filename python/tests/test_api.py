"""The Python API on the shipped examples: loading, worlds as data, matching, rewriting,
planning, validation and errors."""

import json
import os
import signal
import threading
import time

import pytest

import catplan
from conftest import EXAMPLES, hanoi_text

KITCHEN = EXAMPLES / "kitchen" / "kitchen.cat"


def test_kitchen_plans_the_papers_step():
    m = catplan.load(str(KITCHEN))
    assert set(m.schemas) == {"Kitchen"} and set(m.problems) == {"serve"}
    plan = m.problems["serve"].plan()
    # The default search is satisficing: it does not claim optimality; optimal=True does.
    assert plan.status == "solved" and not plan.optimal and plan.cost == 1.0
    assert m.problems["serve"].plan(optimal=True).optimal
    assert [str(s) for s in plan.steps] == ["move(loaf=bread, from=counter, to=stool)"]
    step = plan.steps[0]
    assert step.rule == "move"
    assert step.bindings == {"loaf": "bread", "from": "counter", "to": "stool", "r": "r"}
    assert plan.stats["expanded"] >= 1
    assert m.problems["serve"].validate(plan) == {"steps": 1, "cost": 1.0}


def test_load_accepts_a_path_object_and_text():
    assert "serve" in catplan.load(KITCHEN).problems
    assert "serve" in catplan.load(KITCHEN.read_text()).problems


def test_hanoi_is_solved_optimally():
    m = catplan.load(str(EXAMPLES / "hanoi" / "hanoi.cat"))
    p = m.problems["solve"]
    plan = p.plan(search="astar", heuristic="hmax")
    assert (plan.status, plan.cost, plan.optimal, len(plan)) == ("solved", 7.0, True, 7)
    assert p.validate(plan)["cost"] == 7.0


def test_blocksworld_with_a_greedy_search():
    m = catplan.load(str(EXAMPLES / "blocksworld" / "blocksworld.cat"))
    p = m.problems["sussman"]
    plan = p.plan(search="gbfs", heuristic="hff")
    assert plan.status == "solved" and not plan.optimal
    assert p.validate(plan)["steps"] == len(plan.steps)
    optimal = p.plan(search="astar", heuristic="hmax")
    assert optimal.cost <= plan.cost


def test_a_plan_of_another_problem_is_invalid():
    kitchen = catplan.load(str(KITCHEN)).problems["serve"]
    hanoi = catplan.load(str(EXAMPLES / "hanoi" / "hanoi.cat")).problems["solve"]
    with pytest.raises(catplan.InvalidPlanError):
        hanoi.validate(kitchen.plan())


def test_tables_show_names_targets_and_values():
    tables = catplan.load(str(KITCHEN)).instances["start"].tables()
    loaves = tables["BreadLoaf"]
    assert loaves == [{"_name": "bread", "loaf_is": "bread"}]
    assert {r["_name"]: r["name"] for r in tables["Thing"]} == {"bread": "bread", "counter": "counter", "stool": "stool"}
    assert [r["slice_of"] for r in tables["BreadSlice"]] == ["bread"] * 3
    assert tables["InOn"] == [{"_name": "r", "above": "bread", "below": "counter"}]


def kitchen_tables(on: str):
    """The kitchen as a perception pipeline would report it: the loaf lies on `on`."""
    return {
        "Thing": [{"_name": n, "name": n} for n in ("bread", "counter", "stool")],
        "BreadLoaf": [{"_name": "bread", "loaf_is": "bread"}],
        "BreadSlice": [{"_name": f"s{i}", "slice_of": "bread"} for i in range(2)],
        "Countertop": [{"_name": "counter", "counter_is": "counter"}],
        "Stool": [{"_name": "stool", "stool_is": "stool"}],
        "InOn": [{"_name": "r", "above": "bread", "below": on}],
    }


def test_a_world_built_from_python_data_plans():
    m = catplan.load(str(KITCHEN))
    world = catplan.Instance.build(m.schemas["Kitchen"], kitchen_tables("counter"))
    assert len(world) == 10 - 1  # two slices instead of three
    assert world.tables()["InOn"] == [{"_name": "r", "above": "bread", "below": "counter"}]
    problem = m.problems["serve"].with_initial(world)
    plan = problem.plan()
    assert [str(s) for s in plan.steps] == ["move(loaf=bread, from=counter, to=stool)"]
    assert problem.validate(plan)["steps"] == 1
    # Already on the stool: the empty plan.
    done = m.problems["serve"].with_initial(catplan.Instance.build(m.schemas["Kitchen"], kitchen_tables("stool")))
    assert done.plan().status == "solved" and len(done.plan()) == 0


def test_building_a_world_names_what_is_wrong():
    schema = catplan.load(str(KITCHEN)).schemas["Kitchen"]
    bad = kitchen_tables("counter")
    bad["InOn"][0]["below"] = "table"
    with pytest.raises(catplan.Error, match="`InOn` r: `below`: no `Thing` row 'table'"):
        catplan.Instance.build(schema, bad)
    with pytest.raises(catplan.Error, match="no object type `Table`"):
        catplan.Instance.build(schema, {"Table": []})
    missing = kitchen_tables("counter")
    del missing["BreadLoaf"][0]["loaf_is"]
    with pytest.raises(catplan.Error, match="`loaf_is` is missing"):
        catplan.Instance.build(schema, missing)
    wrong = kitchen_tables("counter")
    wrong["Thing"][0]["name"] = 3
    with pytest.raises(catplan.Error, match="expected a String value"):
        catplan.Instance.build(schema, wrong)


def test_matches_and_apply():
    m = catplan.load(str(KITCHEN))
    move, start = m.rules["move"], m.instances["start"]
    found = move.matches(start)
    # The loaf on the counter can go to the stool (or stay on the counter: `from` and `to` are
    # distinct elements under monic matching, so only the stool).
    assert [x.bindings for x in found] == [{"loaf": "bread", "from": "counter", "to": "stool", "r": "r"}]
    after = move.apply(start, found[0])
    assert [(r["above"], r["below"]) for r in after.tables()["InOn"]] == [("bread", "stool")]
    by_name = move.apply(start, {"to": "stool"})
    assert by_name.tables()["InOn"] == after.tables()["InOn"]
    with pytest.raises(catplan.RewriteError, match="does not map into the state"):
        move.apply(after, {"from": "counter"})


def test_a_gluing_failure_raises_rewrite_error_with_the_explanation():
    text = KITCHEN.read_text() + "\nrule eat : Kitchen { delete { loaf : BreadLoaf } }\n"
    m = catplan.load(text)
    with pytest.raises(catplan.RewriteError, match="gluing") as e:
        m.rules["eat"].apply(m.instances["start"], {"loaf": "bread"})
    assert "slice_of" in str(e.value) or "above" in str(e.value)
    assert m.rules["eat"].matches(m.instances["start"]) == []


def test_catlab_json_round_trip():
    d = EXAMPLES / "kitchen" / "json"
    x = catplan.from_catlab_json(str(d / "schema.json"), str(d / "start.json"))
    again = catplan.from_catlab_json(x.schema.to_catlab_json(), x.to_catlab_json())
    assert again.tables() == x.tables()
    assert json.loads(x.to_catlab_json())["InOn"]


def test_parse_errors_carry_file_line_and_column():
    with pytest.raises(catplan.ParseError) as e:
        catplan.load("schema S {\n  ob A\n  hom f : A\n}\n")
    err = e.value
    assert isinstance(err, catplan.Error)
    assert str(err).startswith("<string>:3:12: error[E0102]: expected `->`")
    assert "hom name : Domain -> Codomain" in str(err)
    assert (err.line, err.column, err.code) == (3, 12, "E0102")


def test_elaboration_errors_carry_the_diagnostic():
    with pytest.raises(catplan.ElaborationError) as e:
        catplan.load("schema S {\n  ob A\n}\ninstance i : S {\n  x : B\n}\n")
    assert str(e.value).startswith("<string>:5:7: error[E0202]")
    assert e.value.line == 5


def test_a_missing_file_is_a_catplan_error():
    with pytest.raises(catplan.Error, match="no/such.cat: cannot read"):
        catplan.load("no/such.cat")


def test_bad_options_are_catplan_errors():
    p = catplan.load(str(KITCHEN)).problems["serve"]
    with pytest.raises(catplan.Error, match="unknown search `best`"):
        p.plan(search="best")
    with pytest.raises(catplan.Error, match="max_time"):
        p.plan(max_time=-1)


SWITCHES_DOMAIN = """(define (domain switches) (:requirements :strips :typing :negative-preconditions)
  (:types switch)
  (:predicates (on ?s - switch))
  (:action turn-on :parameters (?s - switch)
    :precondition (not (on ?s)) :effect (on ?s)))"""
SWITCHES_PROBLEM = """(define (problem two) (:domain switches)
  (:objects a b - switch) (:init (on a)) (:goal (and (on a) (on b))))"""


def test_pddl_problems_plan_and_print_ground_actions():
    p = catplan.load_pddl(SWITCHES_DOMAIN, SWITCHES_PROBLEM)
    assert p.is_pddl and p.name == "two"
    plan = p.plan()
    assert p.ground_actions(plan) == [("turn-on", ["b"])]
    assert p.ipc_plan(plan).startswith("(turn-on b)\n")
    assert p.validate(plan)["steps"] == 1


def test_unsupported_pddl_is_an_elaboration_error_at_its_place():
    # A `forall` effect is a rule's forall block, also inside a `when`; a numeric effect that
    # is not a cost is not translated.
    catplan.load_pddl(SWITCHES_DOMAIN.replace(":effect (on ?s)", ":effect (forall (?t - switch) (on ?t))"), SWITCHES_PROBLEM)
    catplan.load_pddl(SWITCHES_DOMAIN.replace(":effect (on ?s)", ":effect (when (on ?s) (forall (?t - switch) (on ?t)))"),
                      SWITCHES_PROBLEM)
    domain = SWITCHES_DOMAIN.replace("(:predicates (on ?s - switch))", "(:predicates (on ?s - switch)) (:functions (fuel))")
    domain = domain.replace(":effect (on ?s)", ":effect (when (on ?s) (increase (fuel) 1))")
    with pytest.raises(catplan.ElaborationError, match=r"<domain>:5:\d+: numeric effects"):
        catplan.load_pddl(domain, SWITCHES_PROBLEM)
    with pytest.raises(catplan.ParseError, match=r"<problem>:"):
        catplan.load_pddl(SWITCHES_DOMAIN, "(define (problem")


def test_limits_stop_a_search():
    p = catplan.load(hanoi_text(14)).problems["solve"]
    plan = p.plan(search="bfs", max_time=0.3)
    assert (plan.status, plan.limit, plan.cost, plan.steps) == ("limit", "time", None, [])


def test_the_gil_is_released_while_planning():
    p = catplan.load(hanoi_text(14)).problems["solve"]
    done = threading.Event()
    worker = threading.Thread(target=lambda: (p.plan(search="bfs", max_time=1.0), done.set()))
    count = 0
    start = time.monotonic()
    worker.start()
    while not done.is_set() and time.monotonic() - start < 10:
        count += 1
    worker.join()
    # With the GIL held by the search, this loop would not have run while it searched.
    assert count > 10_000


def test_ctrl_c_stops_a_search_cleanly():
    p = catplan.load(hanoi_text(14)).problems["solve"]
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        p.plan(search="bfs", max_time=60)
    assert time.monotonic() - start < 10
    # The problem is still usable.
    assert p.plan(search="bfs", max_time=0.2).status == "limit"


BAKERY = """
schema Bakery {
  ob Loaf, Toasted
  hom toasted : Toasted -> Loaf
  unique Toasted(toasted)
}
instance morning : Bakery { a, b, c : Loaf }
rule toast : Bakery {
  keep   { loaf : Loaf }
  add    { t : Toasted { toasted = loaf } }
  forbid { done : Toasted { toasted = loaf } }
}
problem four : Bakery {
  init  morning
  rules toast
  goal  { w, x, y, z : Loaf }
}
problem three : Bakery {
  init  morning
  rules toast
  goal  { x, y, z : Toasted }
}
"""


def test_unsolvable_and_state_limits():
    m = catplan.load(BAKERY)
    gone = m.problems["four"].plan()
    assert (gone.status, gone.limit, gone.cost, gone.optimal, bool(gone)) == ("unsolvable", None, None, False, False)
    stopped = m.problems["three"].plan(search="bfs", max_states=2)
    assert (stopped.status, stopped.limit) == ("limit", "states")
    solved = m.problems["three"].plan(search="bfs")
    assert solved.status == "solved" and solved.cost == 3.0 and len(solved) == 3
