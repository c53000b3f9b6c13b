//! Planning domains built in Rust with the builder (the .cat language is not ready yet):
//! the paper's kitchen (growable), blocksworld in two modellings, the Tower of Hanoi, and a
//! small graph domain whose rules create anonymous elements. Shared by tests and benches.
#![allow(dead_code)]

use catplan_core::{Schema, SchemaBuilder, Value, ValueType};
use catplan_plan::builder::{instance, Block, GoalBuilder, RuleBuilder};
use catplan_plan::{plan, validate, Algorithm, HeuristicKind, Problem, SearchConfig, SearchResult, Status};
use std::sync::Arc;

/// Assembles a problem, printing generators in the order the rule builder declared them.
pub fn problem(s: &Arc<Schema>, init: Block, rules: Vec<RuleBuilder>, goal: GoalBuilder) -> Problem {
    let init = instance(s, &init).unwrap();
    let built: Vec<_> = rules.iter().map(|r| r.build().unwrap()).collect();
    let mut p = Problem::new(s.clone(), init, built, goal.build().unwrap()).unwrap();
    for (i, r) in rules.iter().enumerate() {
        p = p.with_generator_order(i, r.generator_order()).unwrap();
    }
    p
}

/// Runs a search and, whenever it finds a plan, checks that the plan validates and that its
/// cost is the sum of its rules' costs.
pub fn solve(p: &Problem, cfg: &SearchConfig) -> SearchResult {
    let r = plan(p, cfg).unwrap();
    if r.status == Status::Solved {
        let found = r.plan().unwrap();
        let v = validate(p, &found.steps).unwrap_or_else(|e| {
            panic!("{:?}/{:?}: plan does not validate: {e}\n{found}", cfg.algorithm, cfg.heuristic)
        });
        assert!((v.plan.cost - found.cost).abs() < 1e-9);
        // The printed form validates too.
        let printed = catplan_plan::parse_plan(&found.to_string()).unwrap();
        validate(p, &printed).unwrap_or_else(|e| panic!("printed plan does not validate: {e}\n{found}"));
    }
    r
}

/// A configuration.
pub fn cfg(a: Algorithm, h: HeuristicKind) -> SearchConfig {
    SearchConfig::new(a, h)
}

// ----------------------------------------------------------------------------------------
// The kitchen (DESIGN §4).

/// The kitchen schema of the paper in the authors' modelling.
pub fn kitchen_schema() -> Arc<Schema> {
    let mut b = SchemaBuilder::new();
    let thing = b.add_ob("Thing").unwrap();
    let loaf = b.add_ob("BreadLoaf").unwrap();
    let slice = b.add_ob("BreadSlice").unwrap();
    let counter = b.add_ob("Countertop").unwrap();
    let stool = b.add_ob("Stool").unwrap();
    let inon = b.add_ob("InOn").unwrap();
    b.add_hom("loaf_is", loaf, thing).unwrap();
    b.add_hom("slice_of", slice, loaf).unwrap();
    b.add_hom("counter_is", counter, thing).unwrap();
    b.add_hom("stool_is", stool, thing).unwrap();
    let above = b.add_hom("above", inon, thing).unwrap();
    let below = b.add_hom("below", inon, thing).unwrap();
    let name = b.add_attrtype("Name", ValueType::String).unwrap();
    b.add_attr("name", thing, name).unwrap();
    b.add_unique(inon, vec![above, below]).unwrap();
    Arc::new(b.build())
}

/// The move rule of DESIGN §4.
pub fn kitchen_move(s: &Arc<Schema>) -> RuleBuilder {
    RuleBuilder::new(s, "move")
        .keep("loaf", "BreadLoaf")
        .keep("from", "Thing")
        .keep("to", "Thing")
        .delete("r", "InOn")
        .eq("r.above", "loaf")
        .eq("r.below", "from")
        .add("r2", "InOn")
        .eq("r2.above", "loaf")
        .eq("r2.below", "to")
        .forbid(Block::new().gen("x", "InOn").eq("x.below", "loaf"))
}

/// A kitchen with `counters` countertops, `stools` stools and `loaves` loaves of `slices`
/// slices each, every loaf on the first counter; the goal: the loaf `bread` on some stool.
/// The paper's instance is `kitchen(1, 1, 1, 3)`.
pub fn kitchen(counters: usize, stools: usize, loaves: usize, slices: usize) -> Problem {
    let s = kitchen_schema();
    let mut b = Block::new();
    for c in 0..counters {
        let n = if c == 0 { "counter".to_string() } else { format!("counter{c}") };
        b = b.gen(&n, "Countertop").value(&format!("{n}.counter_is.name"), Value::str(&n));
    }
    for t in 0..stools {
        let n = if t == 0 { "stool".to_string() } else { format!("stool{t}") };
        b = b.gen(&n, "Stool").value(&format!("{n}.stool_is.name"), Value::str(&n));
    }
    for l in 0..loaves {
        let n = if l == 0 { "bread".to_string() } else { format!("bread{l}") };
        b = b.gen(&n, "BreadLoaf").value(&format!("{n}.loaf_is.name"), Value::str(&n));
        for k in 0..slices {
            let sn = if l == 0 { format!("s{k}") } else { format!("s{l}_{k}") };
            b = b.gen(&sn, "BreadSlice").eq(&format!("{sn}.slice_of"), &n);
        }
        let r = if l == 0 { "r".to_string() } else { format!("r{l}") };
        b = b.gen(&r, "InOn").eq(&format!("{r}.above"), &n).eq(&format!("{r}.below"), "counter");
    }
    let goal = GoalBuilder::new(
        &s,
        Block::new()
            .gen("loaf", "BreadLoaf")
            .value("loaf.loaf_is.name", Value::str("bread"))
            .gen("s", "Stool")
            .gen("r", "InOn")
            .eq("r.above", "loaf")
            .eq("r.below", "s"),
    );
    problem(&s, b, vec![kitchen_move(&s)], goal)
}

// ----------------------------------------------------------------------------------------
// Blocksworld.

/// Blocksworld with STRIPS facts as relation objects: On, OnTable, Clear, Holding, HandEmpty.
pub fn blocks_schema() -> Arc<Schema> {
    let mut b = SchemaBuilder::new();
    let block = b.add_ob("Block").unwrap();
    let on = b.add_ob("On").unwrap();
    let ontable = b.add_ob("OnTable").unwrap();
    let clear = b.add_ob("Clear").unwrap();
    let holding = b.add_ob("Holding").unwrap();
    b.add_ob("HandEmpty").unwrap();
    let top = b.add_hom("top", on, block).unwrap();
    let bottom = b.add_hom("bottom", on, block).unwrap();
    let t = b.add_hom("table_of", ontable, block).unwrap();
    let c = b.add_hom("clear_of", clear, block).unwrap();
    let h = b.add_hom("held", holding, block).unwrap();
    b.add_unique(on, vec![top, bottom]).unwrap();
    b.add_unique(ontable, vec![t]).unwrap();
    b.add_unique(clear, vec![c]).unwrap();
    b.add_unique(holding, vec![h]).unwrap();
    Arc::new(b.build())
}

/// The four STRIPS actions.
pub fn blocks_rules(s: &Arc<Schema>) -> Vec<RuleBuilder> {
    vec![
        RuleBuilder::new(s, "pickup")
            .keep("x", "Block")
            .delete("c", "Clear")
            .eq("c.clear_of", "x")
            .delete("t", "OnTable")
            .eq("t.table_of", "x")
            .delete("e", "HandEmpty")
            .add("h", "Holding")
            .eq("h.held", "x"),
        RuleBuilder::new(s, "putdown")
            .keep("x", "Block")
            .delete("h", "Holding")
            .eq("h.held", "x")
            .add("c", "Clear")
            .eq("c.clear_of", "x")
            .add("t", "OnTable")
            .eq("t.table_of", "x")
            .add("e", "HandEmpty"),
        RuleBuilder::new(s, "stack")
            .keep("x", "Block")
            .keep("y", "Block")
            .delete("h", "Holding")
            .eq("h.held", "x")
            .delete("c", "Clear")
            .eq("c.clear_of", "y")
            .add("o", "On")
            .eq("o.top", "x")
            .eq("o.bottom", "y")
            .add("cx", "Clear")
            .eq("cx.clear_of", "x")
            .add("e", "HandEmpty"),
        RuleBuilder::new(s, "unstack")
            .keep("x", "Block")
            .keep("y", "Block")
            .delete("o", "On")
            .eq("o.top", "x")
            .eq("o.bottom", "y")
            .delete("c", "Clear")
            .eq("c.clear_of", "x")
            .delete("e", "HandEmpty")
            .add("h", "Holding")
            .eq("h.held", "x")
            .add("cy", "Clear")
            .eq("cy.clear_of", "y"),
    ]
}

/// Blocksworld without Clear and HandEmpty: those are negative conditions (NACs) — nothing on
/// the block, nothing held.
pub fn blocks_nac_schema() -> Arc<Schema> {
    let mut b = SchemaBuilder::new();
    let block = b.add_ob("Block").unwrap();
    let on = b.add_ob("On").unwrap();
    let ontable = b.add_ob("OnTable").unwrap();
    let holding = b.add_ob("Holding").unwrap();
    b.add_hom("top", on, block).unwrap();
    b.add_hom("bottom", on, block).unwrap();
    b.add_hom("table_of", ontable, block).unwrap();
    b.add_hom("held", holding, block).unwrap();
    Arc::new(b.build())
}

/// The actions with NACs for the negative conditions.
pub fn blocks_nac_rules(s: &Arc<Schema>) -> Vec<RuleBuilder> {
    let nothing_on = |v: &str| Block::new().gen("above_it", "On").eq("above_it.bottom", v);
    let hand_full = || Block::new().gen("held_one", "Holding");
    vec![
        RuleBuilder::new(s, "pickup")
            .keep("x", "Block")
            .delete("t", "OnTable")
            .eq("t.table_of", "x")
            .add("h", "Holding")
            .eq("h.held", "x")
            .forbid(nothing_on("x"))
            .forbid(hand_full()),
        RuleBuilder::new(s, "putdown")
            .keep("x", "Block")
            .delete("h", "Holding")
            .eq("h.held", "x")
            .add("t", "OnTable")
            .eq("t.table_of", "x"),
        RuleBuilder::new(s, "stack")
            .keep("x", "Block")
            .keep("y", "Block")
            .delete("h", "Holding")
            .eq("h.held", "x")
            .add("o", "On")
            .eq("o.top", "x")
            .eq("o.bottom", "y")
            .forbid(nothing_on("y")),
        RuleBuilder::new(s, "unstack")
            .keep("x", "Block")
            .keep("y", "Block")
            .delete("o", "On")
            .eq("o.top", "x")
            .eq("o.bottom", "y")
            .add("h", "Holding")
            .eq("h.held", "x")
            .forbid(nothing_on("x"))
            .forbid(hand_full()),
    ]
}

/// A blocksworld problem: `towers` lists each tower bottom-up; `goal` lists `(top, bottom)`
/// pairs that must be On. With `nac` the NAC modelling is used.
pub fn blocks(towers: &[&[&str]], goal: &[(&str, &str)], nac: bool) -> Problem {
    let s = if nac { blocks_nac_schema() } else { blocks_schema() };
    let mut b = Block::new();
    for t in towers {
        for x in *t {
            b = b.gen(x, "Block");
        }
    }
    for t in towers {
        let bottom = t[0];
        b = b.gen(&format!("table_{bottom}"), "OnTable").eq(&format!("table_{bottom}.table_of"), bottom);
        for w in t.windows(2) {
            let n = format!("on_{}_{}", w[1], w[0]);
            b = b.gen(&n, "On").eq(&format!("{n}.top"), w[1]).eq(&format!("{n}.bottom"), w[0]);
        }
        if !nac {
            let top = t[t.len() - 1];
            b = b.gen(&format!("clear_{top}"), "Clear").eq(&format!("clear_{top}.clear_of"), top);
        }
    }
    if !nac {
        b = b.gen("hand", "HandEmpty");
    }
    let mut g = Block::new();
    let mut pinned: Vec<String> = Vec::new();
    for (i, (top, bottom)) in goal.iter().enumerate() {
        for x in [top, bottom] {
            if !pinned.iter().any(|p| p == x) {
                g = g.gen(x, "Block");
                pinned.push(x.to_string());
            }
        }
        let n = format!("goal_on{i}");
        g = g.gen(&n, "On").eq(&format!("{n}.top"), top).eq(&format!("{n}.bottom"), bottom);
    }
    let refs: Vec<&str> = pinned.iter().map(String::as_str).collect();
    let goal = GoalBuilder::new(&s, g).pin_same(&refs);
    let rules = if nac { blocks_nac_rules(&s) } else { blocks_rules(&s) };
    problem(&s, b, rules, goal)
}

/// The Sussman anomaly: C on A, B on the table; goal A on B on C. Optimal length 6.
pub fn sussman(nac: bool) -> Problem {
    blocks(&[&["a", "c"], &["b"]], &[("a", "b"), ("b", "c")], nac)
}

/// Reversing a tower of `n` blocks (`b0` at the bottom) to `b0` on top; optimal length
/// `2n` for n >= 2 (every block moves once, by two actions).
pub fn reverse_tower(n: usize, nac: bool) -> Problem {
    let names: Vec<String> = (0..n).map(|i| format!("b{i}")).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let goal: Vec<(&str, &str)> = (0..n - 1).map(|i| (refs[i], refs[i + 1])).collect();
    blocks(&[&refs], &goal, nac)
}

// ----------------------------------------------------------------------------------------
// The Tower of Hanoi.

/// Discs and pegs are Things; On and Smaller are relations on Things.
pub fn hanoi_schema() -> Arc<Schema> {
    let mut b = SchemaBuilder::new();
    let thing = b.add_ob("Thing").unwrap();
    let disc = b.add_ob("Disc").unwrap();
    let peg = b.add_ob("Peg").unwrap();
    let on = b.add_ob("On").unwrap();
    let smaller = b.add_ob("Smaller").unwrap();
    b.add_hom("disc_is", disc, thing).unwrap();
    b.add_hom("peg_is", peg, thing).unwrap();
    b.add_hom("above", on, thing).unwrap();
    b.add_hom("below", on, thing).unwrap();
    b.add_hom("small", smaller, thing).unwrap();
    b.add_hom("big", smaller, thing).unwrap();
    Arc::new(b.build())
}

/// Tower of Hanoi with `n` discs (`d1` smallest) on peg `p1`; goal: all on `p3`. Optimal
/// length `2^n - 1`.
pub fn hanoi(n: usize) -> Problem {
    let s = hanoi_schema();
    let mv = RuleBuilder::new(&s, "move")
        .keep("d", "Disc")
        .keep("from", "Thing")
        .keep("to", "Thing")
        .keep("s", "Smaller")
        .eq("s.small", "d")
        .eq("s.big", "to")
        .delete("o", "On")
        .eq("o.above", "d")
        .eq("o.below", "from")
        .add("o2", "On")
        .eq("o2.above", "d")
        .eq("o2.below", "to")
        .forbid(Block::new().gen("x", "On").eq("x.below", "d"))
        .forbid(Block::new().gen("y", "On").eq("y.below", "to"))
        // Negative conditions match monically, so the disc we move from, sitting on the
        // target, needs a condition of its own.
        .forbid(Block::new().gen("y2", "On").eq("y2.above", "from").eq("y2.below", "to"));
    let discs: Vec<String> = (1..=n).map(|i| format!("d{i}")).collect();
    let pegs = ["p1", "p2", "p3"];
    let mut b = Block::new();
    for d in &discs {
        b = b.gen(d, "Disc");
    }
    for p in pegs {
        b = b.gen(p, "Peg");
    }
    let mut k = 0;
    for i in 0..n {
        for j in i + 1..n {
            let m = format!("sm{k}");
            k += 1;
            b = b.gen(&m, "Smaller").eq(&format!("{m}.small"), &discs[i]).eq(&format!("{m}.big"), &discs[j]);
        }
        for p in pegs {
            let m = format!("sm{k}");
            k += 1;
            b = b.gen(&m, "Smaller").eq(&format!("{m}.small"), &discs[i]).eq(&format!("{m}.big"), p);
        }
    }
    for i in 0..n {
        let below = if i + 1 < n { discs[i + 1].as_str() } else { "p1" };
        let o = format!("on{i}");
        b = b.gen(&o, "On").eq(&format!("{o}.above"), &discs[i]).eq(&format!("{o}.below"), below);
    }
    let mut g = Block::new();
    let mut pins: Vec<&str> = Vec::new();
    for d in &discs {
        g = g.gen(d, "Disc");
        pins.push(d);
    }
    g = g.gen("p3", "Peg");
    pins.push("p3");
    for i in 0..n {
        let below = if i + 1 < n { discs[i + 1].as_str() } else { "p3" };
        let o = format!("g{i}");
        g = g.gen(&o, "On").eq(&format!("{o}.above"), &discs[i]).eq(&format!("{o}.below"), below);
    }
    problem(&s, b, vec![mv], GoalBuilder::new(&s, g).pin_same(&pins))
}

// ----------------------------------------------------------------------------------------
// A graph domain whose rules create anonymous elements.

/// Nodes and edges; `link(x, y)` adds an edge unless one exists, `unlink` removes one. The
/// goal: a directed triangle on the labelled nodes. Every state is a set of edges; reached in
/// different orders the edges have different ids, so only isomorphism sees them as one state.
pub fn triangle(n_nodes: usize) -> Problem {
    let mut b = SchemaBuilder::new();
    let v = b.add_ob("Node").unwrap();
    let e = b.add_ob("Edge").unwrap();
    b.add_hom("src", e, v).unwrap();
    b.add_hom("tgt", e, v).unwrap();
    let s = Arc::new(b.build());
    let link = RuleBuilder::new(&s, "link")
        .keep("x", "Node")
        .keep("y", "Node")
        .add("e", "Edge")
        .eq("e.src", "x")
        .eq("e.tgt", "y")
        .forbid(Block::new().gen("old", "Edge").eq("old.src", "x").eq("old.tgt", "y"));
    let unlink = RuleBuilder::new(&s, "unlink")
        .keep("x", "Node")
        .keep("y", "Node")
        .delete("e", "Edge")
        .eq("e.src", "x")
        .eq("e.tgt", "y")
        .cost(2.0);
    let names: Vec<String> = (0..n_nodes).map(|i| format!("n{i}")).collect();
    let mut init = Block::new();
    for n in &names {
        init = init.gen(n, "Node");
    }
    let g = Block::new()
        .gens(&["n0", "n1", "n2"], "Node")
        .gen("e01", "Edge")
        .eq("e01.src", "n0")
        .eq("e01.tgt", "n1")
        .gen("e12", "Edge")
        .eq("e12.src", "n1")
        .eq("e12.tgt", "n2")
        .gen("e20", "Edge")
        .eq("e20.src", "n2")
        .eq("e20.tgt", "n0");
    problem(&s, init, vec![link, unlink], GoalBuilder::new(&s, g).pin_same(&["n0", "n1", "n2"]))
}

/// All searches with a heuristic each: (search, heuristic).
pub fn all_configs() -> Vec<(Algorithm, HeuristicKind)> {
    use Algorithm::*;
    use HeuristicKind::*;
    vec![
        (Bfs, Blind),
        (Ucs, Blind),
        (Astar, Blind),
        (Astar, HMax),
        (Astar, GoalCount),
        (Astar, HAdd),
        (Astar, HFF),
        (Wastar, HFF),
        (Gbfs, GoalCount),
        (Gbfs, HAdd),
        (Gbfs, HFF),
        (LazyGbfs, HFF),
        (LazyGbfs, HAdd),
        (LazyGbfs, GoalCount),
        (Dfs, Blind),
    ]
}
