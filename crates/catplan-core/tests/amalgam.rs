//! Amalgamated rewriting: rules with `forall` blocks, on graphs (hand-worked examples and
//! properties against the plain DPO step).
mod common;
use catplan_core::*;
use common::*;
use proptest::prelude::*;
use std::sync::Arc;

/// The rule that keeps one vertex `v` and does nothing else.
fn keep_vertex(g: &Arc<Schema>) -> Rule {
    let v = graph(g, 1, &[]);
    let id = gmap(&v, &v, &[0], &[]);
    Rule::new("at", v.clone(), v.clone(), v, id.clone(), id).unwrap()
}

/// The block "for every edge `v -> w`: delete it, add `w -> v`" over [`keep_vertex`]
/// (`v` is vertex 0 everywhere).
fn reverse_out_edges(g: &Arc<Schema>) -> Rule {
    let mut rule = keep_vertex(g);
    attach_at_vertex_0(&mut rule, reverse_block(g));
    rule
}

/// The block rule "delete the edge `0 -> 1`, add `1 -> 0`".
fn reverse_block(g: &Arc<Schema>) -> Rule {
    let (lb, kb, rb) = (graph(g, 2, &[(0, 1)]), graph(g, 2, &[]), graph(g, 2, &[(1, 0)]));
    let (l, r) = (gmap(&kb, &lb, &[0, 1], &[]), gmap(&kb, &rb, &[0, 1], &[]));
    Rule::new("block", lb, kb, rb, l, r).unwrap()
}

/// Adds `block` to a rule over one vertex `v`, which is the block's vertex 0.
fn attach_at_vertex_0(rule: &mut Rule, block: Rule) {
    let v = rule.lhs().clone();
    let (l, k, r) =
        (gmap(&v, block.lhs(), &[0], &[]), gmap(&v, block.glue(), &[0], &[]), gmap(&v, block.rhs(), &[0], &[]));
    rule.add_forall(block, l, k, r).unwrap();
}

fn at_vertex(rule: &Rule, x: &CSet, v: u32) -> Match {
    Match { morphism: gmap(rule.lhs(), x, &[v], &[]) }
}

#[test]
fn every_out_edge_is_reversed_in_one_step() {
    // Worked by hand: a star 0 -> 1, 0 -> 2, 0 -> 3 with 2 -> 3 beside it. At v = 0 the block
    // has three extensions (w = 1, 2, 3); the amalgamated rule deletes the three edges out of
    // 0 and adds 1 -> 0, 2 -> 0, 3 -> 0; 2 -> 3 is not touched.
    let g = graph_schema();
    let rule = reverse_out_edges(&g);
    let x = graph(&g, 4, &[(0, 1), (0, 2), (2, 3), (0, 3)]);
    let out = rule.rewrite(&x, &at_vertex(&rule, &x, 0)).unwrap();
    out.state.validate().unwrap();
    let expected = graph(&g, 4, &[(1, 0), (2, 0), (2, 3), (3, 0)]);
    assert!(is_isomorphic(&out.state, &expected, false), "{:?}", out.state);
    assert_eq!(out.deleted.len(), 3);
    assert_eq!(out.added.len(), 3);
    // The compiled rule's rewrite is the same rewrite.
    let compiled = rule.compile();
    let m = compiled.first_match(&x).unwrap();
    assert_eq!(m.at(ObId(0), 0), 0);
    let again = compiled.rewrite(&x, &m).unwrap();
    assert!(is_isomorphic(&again.state, &expected, false));
}

#[test]
fn no_extension_is_the_base_rule_alone() {
    let g = graph_schema();
    let rule = reverse_out_edges(&g);
    let x = graph(&g, 3, &[(1, 0), (1, 2)]);
    let out = rule.rewrite(&x, &at_vertex(&rule, &x, 0)).unwrap();
    assert!(is_isomorphic(&out.state, &x, false));
    assert!(out.deleted.is_empty() && out.added.is_empty());
}

/// Over [`keep_vertex`]: for every pair of edges `v -> w`, `v -> u` (any, equal or not),
/// delete the first and keep the second.
fn delete_first_of_pairs(g: &Arc<Schema>) -> Rule {
    let mut rule = keep_vertex(g);
    let lb = graph(g, 3, &[(0, 1), (0, 2)]);
    let kb = graph(g, 3, &[(0, 2)]);
    let block = Rule::new(
        "pairs",
        lb.clone(),
        kb.clone(),
        kb.clone(),
        gmap(&kb, &lb, &[0, 1, 2], &[1]),
        Morphism::identity(&kb),
    );
    let mut block = block.unwrap();
    block.monic = ObSet::None;
    let v = graph(g, 1, &[]);
    rule.add_forall(block, gmap(&v, &lb, &[0], &[]), gmap(&v, &kb, &[0], &[]), gmap(&v, &kb, &[0], &[])).unwrap();
    rule
}

#[test]
fn copies_that_reach_one_element_delete_it_once_and_deletion_wins() {
    // Each out-edge is the first edge of some pair (deleted) and the second of others (kept):
    // every out-edge of 0 goes, once, and nothing else.
    let g = graph_schema();
    let rule = delete_first_of_pairs(&g);
    let x = graph(&g, 3, &[(0, 1), (0, 2), (1, 2)]);
    let out = rule.rewrite(&x, &at_vertex(&rule, &x, 0)).unwrap();
    out.state.validate().unwrap();
    assert!(is_isomorphic(&out.state, &graph(&g, 3, &[(1, 2)]), false));
    assert_eq!(out.deleted.len(), 2);
}

#[test]
fn the_whole_amalgamated_rule_meets_the_dangling_condition() {
    // "For every edge v -> w, delete w and the edge": w = 1 also has an edge from 2, which
    // would dangle. The error names it.
    let g = graph_schema();
    let mut rule = keep_vertex(&g);
    let lb = graph(&g, 2, &[(0, 1)]);
    let kb = graph(&g, 1, &[]);
    let block =
        Rule::new("drop", lb.clone(), kb.clone(), kb.clone(), gmap(&kb, &lb, &[0], &[]), Morphism::identity(&kb))
            .unwrap();
    let v = graph(&g, 1, &[]);
    rule.add_forall(block, gmap(&v, &lb, &[0], &[]), gmap(&v, &kb, &[0], &[]), gmap(&v, &kb, &[0], &[])).unwrap();
    let ok = graph(&g, 3, &[(0, 1), (0, 2)]);
    let out = rule.rewrite(&ok, &at_vertex(&rule, &ok, 0)).unwrap();
    assert!(is_isomorphic(&out.state, &graph(&g, 1, &[]), false));
    let bad = graph(&g, 3, &[(0, 1), (2, 1)]);
    match rule.rewrite(&bad, &at_vertex(&rule, &bad, 0)) {
        Err(RewriteError::Gluing { violations, .. }) => {
            assert!(matches!(violations[..], [Violation::Dangling { .. }]), "{violations:?}")
        }
        other => panic!("expected a dangling violation, got {other:?}"),
    }
}

#[test]
fn a_block_nac_filters_extensions() {
    // Reverse the out-edges of v except those to a vertex with a loop.
    let g = graph_schema();
    let mut rule = keep_vertex(&g);
    let mut block = reverse_block(&g);
    let n = graph(&g, 2, &[(0, 1), (1, 1)]);
    let lb = block.lhs().clone();
    block.add_nac(n.clone(), gmap(&lb, &n, &[0, 1], &[0])).unwrap();
    attach_at_vertex_0(&mut rule, block);
    let x = graph(&g, 3, &[(0, 1), (0, 2), (2, 2)]);
    let out = rule.rewrite(&x, &at_vertex(&rule, &x, 0)).unwrap();
    assert!(is_isomorphic(&out.state, &graph(&g, 3, &[(1, 0), (0, 2), (2, 2)]), false));
}

#[test]
fn a_block_must_extend_the_base() {
    // The block's glue drops the base's kept vertex: the K square does not commute.
    let g = graph_schema();
    let mut rule = keep_vertex(&g);
    let lb = graph(&g, 2, &[]);
    let kb = graph(&g, 2, &[]);
    let block =
        Rule::new("b", lb.clone(), kb.clone(), kb.clone(), gmap(&kb, &lb, &[1, 0], &[]), Morphism::identity(&kb))
            .unwrap();
    let v = graph(&g, 1, &[]);
    let err = rule
        .add_forall(block, gmap(&v, &lb, &[0], &[]), gmap(&v, &kb, &[0], &[]), gmap(&v, &kb, &[0], &[]))
        .unwrap_err();
    assert!(matches!(err, RuleError::BadBlock(_)), "{err}");
    assert!(rule.blocks().is_empty());
}

/// The rule "reverse an edge a -> b", with a block that adds nothing to it when `trivial`.
fn reverse_edge(g: &Arc<Schema>, trivial: bool) -> Rule {
    let l = graph(g, 2, &[(0, 1)]);
    let k = graph(g, 2, &[]);
    let r = graph(g, 2, &[(1, 0)]);
    let (kl, kr) = (gmap(&k, &l, &[0, 1], &[]), gmap(&k, &r, &[0, 1], &[]));
    let mut rule = Rule::new("reverse", l.clone(), k.clone(), r.clone(), kl.clone(), kr.clone()).unwrap();
    rule.monic = ObSet::None;
    if trivial {
        let block = rule.clone();
        let (il, ik, ir) = (Morphism::identity(&l), Morphism::identity(&k), Morphism::identity(&r));
        rule.add_forall(block, il, ik, ir).unwrap();
    }
    rule
}

fn arb_graph(max_v: u32, max_e: usize) -> impl Strategy<Value = (u32, Vec<(u32, u32)>)> {
    (1..=max_v).prop_flat_map(move |n| (Just(n), proptest::collection::vec((0..n, 0..n), 0..=max_e)))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A block that adds nothing (its pattern is the base's) has exactly one extension, and the
    /// amalgamated rewrite, built through the match's image, is the plain DPO rewrite.
    #[test]
    fn an_empty_block_rewrites_as_the_plain_rule(gx in arb_graph(4, 6)) {
        let g = graph_schema();
        let x = graph(&g, gx.0, &gx.1);
        let (plain, quantified) = (reverse_edge(&g, false), reverse_edge(&g, true));
        let (cp, cq) = (plain.compile(), quantified.compile());
        let (mp, mq) = (cp.matches(&x, 100), cq.matches(&x, 100));
        prop_assert_eq!(&mp, &mq);
        for m in &mp {
            let a = cp.rewrite(&x, m);
            let b = cq.rewrite(&x, m);
            match (a, b) {
                (Ok(a), Ok(b)) => {
                    b.state.validate().unwrap();
                    prop_assert!(is_isomorphic(&a.state, &b.state, false));
                    prop_assert_eq!(a.deleted.len(), b.deleted.len());
                    prop_assert_eq!(a.added.len(), b.added.len());
                }
                (a, b) => prop_assert!(a.is_err() && b.is_err(), "{:?} vs {:?}", a.err(), b.err()),
            }
        }
    }

    /// Every extension is found: after reversing the out-edges of `v`, `v`'s only out-edges
    /// are its loops, and it gained one in-edge per edge it had to another vertex.
    #[test]
    fn every_extension_is_rewritten(gx in arb_graph(5, 8), pick in 0u32..5) {
        let g = graph_schema();
        let x = graph(&g, gx.0, &gx.1);
        let v = pick % gx.0;
        let rule = reverse_out_edges(&g);
        let out = rule.rewrite(&x, &at_vertex(&rule, &x, v)).unwrap();
        out.state.validate().unwrap();
        let (e, src, tgt) = (ObId(1), g.hom_by_name("src").unwrap(), g.hom_by_name("tgt").unwrap());
        let count = |y: &CSet, f: &dyn Fn(u32, u32) -> bool| {
            y.parts(e).filter(|&i| f(y.subpart(i, src), y.subpart(i, tgt))).count()
        };
        let outs = count(&x, &|a, b| a == v && b != v);
        let loops = count(&x, &|a, b| a == v && b == v);
        let ins = count(&x, &|a, b| a != v && b == v);
        prop_assert_eq!(out.state.n_parts(e), x.n_parts(e));
        prop_assert_eq!(count(&out.state, &|a, _| a == v), loops);
        prop_assert_eq!(count(&out.state, &|a, b| a != v && b == v), ins + outs);
        prop_assert_eq!(out.deleted.len(), outs);
    }
}
