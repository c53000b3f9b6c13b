//! Derived relations: hand-worked fixpoints (transitive closure, stratified negation), the
//! diagnostics (negation through recursion, rules writing derived facts), and a property test
//! against a naive oracle.
use catplan_core::*;
use proptest::prelude::*;
use rustc_hash::FxHashSet;
use std::sync::Arc;

/// `V`, `E(src, tgt)`, and two derived relations `Path(from, to)` and `Apart(a, b)`.
fn schema() -> Arc<Schema> {
    let mut b = SchemaBuilder::new();
    let v = b.add_ob("V").unwrap();
    let e = b.add_ob("E").unwrap();
    let p = b.add_ob("Path").unwrap();
    let a = b.add_ob("Apart").unwrap();
    let s = b.add_hom("src", e, v).unwrap();
    let t = b.add_hom("tgt", e, v).unwrap();
    let f = b.add_hom("from", p, v).unwrap();
    let to = b.add_hom("to", p, v).unwrap();
    let x = b.add_hom("a", a, v).unwrap();
    let y = b.add_hom("b", a, v).unwrap();
    b.add_unique(e, vec![s, t]).unwrap();
    b.add_unique(p, vec![f, to]).unwrap();
    b.add_unique(a, vec![x, y]).unwrap();
    Arc::new(b.build())
}

fn ob(s: &Schema, n: &str) -> ObId {
    s.ob_by_name(n).unwrap()
}

/// `n` vertices and a fact of `rel` (legs `l0`, `l1`) per pair.
fn with_pairs(s: &Arc<Schema>, n: u32, rel: &str, pairs: &[(u32, u32)]) -> CSet {
    let mut x = CSet::new(s.clone());
    x.add_parts(ob(s, "V"), n);
    add_pairs(&mut x, rel, pairs);
    x
}

fn add_pairs(x: &mut CSet, rel: &str, pairs: &[(u32, u32)]) {
    let s = x.schema().clone();
    let o = ob(&s, rel);
    let legs = s.homs_out(o).to_vec();
    for &(a, b) in pairs {
        let p = x.add_part(o);
        x.set_subpart(p, legs[0], a);
        x.set_subpart(p, legs[1], b);
    }
}

fn pairs(x: &CSet, rel: &str) -> FxHashSet<(u32, u32)> {
    let s = x.schema();
    let o = ob(s, rel);
    let legs = s.homs_out(o);
    x.parts(o).map(|p| (x.subpart(p, legs[0]), x.subpart(p, legs[1]))).collect()
}

/// `Path(a, b) :- E(a, b)` and `Path(a, c) :- E(a, b), Path(b, c)`, matched non-monically
/// (a cycle reaches its own start).
fn transitive_closure(s: &Arc<Schema>) -> Vec<Derivation> {
    let base = Derivation::new("path.edge", ob(s, "Path"), with_pairs(s, 2, "E", &[(0, 1)]), vec![0, 1]).unwrap();
    let mut body = with_pairs(s, 3, "E", &[(0, 1)]);
    add_pairs(&mut body, "Path", &[(1, 2)]);
    let step = Derivation::new("path.step", ob(s, "Path"), body, vec![0, 2]).unwrap();
    vec![base.with_monic(hom::ObSet::None), step.with_monic(hom::ObSet::None)]
}

/// `Apart(a, b) :- V a, V b, not Path(a, b)`.
fn apart(s: &Arc<Schema>) -> Derivation {
    let body = with_pairs(s, 2, "E", &[]);
    let n = with_pairs(s, 2, "Path", &[(0, 1)]);
    let map = Morphism::new(&body, &n, vec![vec![0, 1], vec![], vec![], vec![]], vec![]).unwrap();
    let mut d = Derivation::new("apart", ob(s, "Apart"), body, vec![0, 1]).unwrap().with_monic(hom::ObSet::None);
    d.add_negation(n, map, hom::ObSet::None).unwrap();
    d
}

#[test]
fn transitive_closure_of_a_path_and_a_cycle() {
    let s = schema();
    let rel = DerivedRelations::new(s.clone(), transitive_closure(&s)).unwrap();
    // 0 -> 1 -> 2 -> 3, and 4 <-> 5.
    let x = with_pairs(&s, 6, "E", &[(0, 1), (1, 2), (2, 3), (4, 5), (5, 4)]);
    let y = rel.close(&x);
    y.validate().unwrap();
    let want: FxHashSet<_> =
        [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3), (4, 5), (5, 4), (4, 4), (5, 5)].into_iter().collect();
    assert_eq!(pairs(&y, "Path"), want);
    assert_eq!(rel.strata().len(), 1);
}

#[test]
fn closing_drops_stale_derived_facts() {
    let s = schema();
    let rel = DerivedRelations::new(s.clone(), transitive_closure(&s)).unwrap();
    let mut x = with_pairs(&s, 3, "E", &[(0, 1)]);
    add_pairs(&mut x, "Path", &[(2, 0), (0, 1)]);
    let y = rel.close(&x);
    assert_eq!(pairs(&y, "Path"), [(0, 1)].into_iter().collect());
}

#[test]
fn stratified_negation_reads_the_finished_lower_stratum() {
    let s = schema();
    let mut ds = transitive_closure(&s);
    ds.push(apart(&s));
    let rel = DerivedRelations::new(s.clone(), ds).unwrap();
    assert_eq!(rel.strata().len(), 2);
    let x = with_pairs(&s, 3, "E", &[(0, 1), (1, 2)]);
    let y = rel.close(&x);
    // Reachable: (0,1), (0,2), (1,2); every other ordered pair (with itself too) is apart.
    let want: FxHashSet<_> = [(0, 0), (1, 0), (1, 1), (2, 0), (2, 1), (2, 2)].into_iter().collect();
    assert_eq!(pairs(&y, "Apart"), want);
}

#[test]
fn negation_through_recursion_is_refused() {
    let s = schema();
    // Path(a, b) :- V a, V b, not Path(a, b): a relation that depends on its own absence.
    let body = with_pairs(&s, 2, "E", &[]);
    let n = with_pairs(&s, 2, "Path", &[(0, 1)]);
    let map = Morphism::new(&body, &n, vec![vec![0, 1], vec![], vec![], vec![]], vec![]).unwrap();
    let mut d = Derivation::new("bad", ob(&s, "Path"), body, vec![0, 1]).unwrap();
    d.add_negation(n, map, hom::ObSet::None).unwrap();
    let err = DerivedRelations::new(s.clone(), vec![d]).unwrap_err();
    assert_eq!(err, DerivedError::Unstratified { ob: "Path".into(), through: "Path".into() });
}

#[test]
fn a_derived_type_must_be_a_fact_and_the_head_must_fit() {
    let s = schema();
    let body = with_pairs(&s, 2, "E", &[]);
    let e = Derivation::new("v", ob(&s, "V"), body.clone(), vec![]).unwrap_err();
    assert!(matches!(e, DerivedError::NotAFact { ref ob, .. } if ob == "V"), "{e}");
    let e = Derivation::new("p", ob(&s, "Path"), body.clone(), vec![0]).unwrap_err();
    assert!(matches!(e, DerivedError::HeadArity { expected: 2, found: 1, .. }), "{e}");
    let e = Derivation::new("p", ob(&s, "Path"), body, vec![0, 5]).unwrap_err();
    assert!(matches!(e, DerivedError::HeadPart { part: 5, .. }), "{e}");
}

#[test]
fn a_rule_may_match_derived_facts_but_not_write_them() {
    let s = schema();
    let rel = DerivedRelations::new(s.clone(), transitive_closure(&s)).unwrap();
    for d in rel.derivations() {
        // A derivation's rule adds a Path: exactly what a planning rule may not do.
        let err = rel.check_rule(d.rule()).unwrap_err();
        assert!(matches!(err, DerivedError::RuleWrites { verb: "adds", .. }), "{err}");
    }
    let l = with_pairs(&s, 2, "Path", &[(0, 1)]);
    let k = with_pairs(&s, 2, "Path", &[]);
    let kl = Morphism::new(&k, &l, vec![vec![0, 1], vec![], vec![], vec![]], vec![]).unwrap();
    let deleting = Rule::new("del", l.clone(), k.clone(), k.clone(), kl, Morphism::identity(&k)).unwrap();
    let err = rel.check_rule(&deleting).unwrap_err();
    assert_eq!(err, DerivedError::RuleWrites { rule: "del".into(), ob: "Path".into(), verb: "deletes" });
    let reading = Rule::new("read", l.clone(), l.clone(), l.clone(), Morphism::identity(&l), Morphism::identity(&l));
    rel.check_rule(&reading.unwrap()).unwrap();
}

/// The naive oracle: repeat "every pair of an edge and a path" until nothing new.
fn naive_closure(edges: &[(u32, u32)]) -> FxHashSet<(u32, u32)> {
    let mut p: FxHashSet<(u32, u32)> = edges.iter().copied().collect();
    loop {
        let new: Vec<_> = edges
            .iter()
            .flat_map(|&(a, b)| p.iter().filter(move |&&(c, _)| c == b).map(move |&(_, d)| (a, d)))
            .filter(|q| !p.contains(q))
            .collect();
        if new.is_empty() {
            return p;
        }
        p.extend(new);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// The closure equals the least fixpoint of the naive oracle (every derived fact has a
    /// derivation, every derivable fact is there), closing again changes nothing, and the
    /// negated stratum is the complement.
    #[test]
    fn closure_is_the_least_fixpoint(n in 1u32..7, raw in proptest::collection::vec((0u32..7, 0u32..7), 0..14)) {
        let s = schema();
        let edges: Vec<(u32, u32)> = raw.into_iter().map(|(a, b)| (a % n, b % n)).collect::<FxHashSet<_>>().into_iter().collect();
        let mut ds = transitive_closure(&s);
        ds.push(apart(&s));
        let rel = DerivedRelations::new(s.clone(), ds).unwrap();
        let y = rel.close(&with_pairs(&s, n, "E", &edges));
        let want = naive_closure(&edges);
        prop_assert_eq!(pairs(&y, "Path"), want.clone());
        let all: FxHashSet<_> = (0..n).flat_map(|a| (0..n).map(move |b| (a, b))).collect();
        prop_assert_eq!(pairs(&y, "Apart"), all.difference(&want).copied().collect::<FxHashSet<_>>());
        let z = rel.close(&y);
        prop_assert_eq!(pairs(&z, "Path"), pairs(&y, "Path"));
        prop_assert_eq!(pairs(&z, "Apart"), pairs(&y, "Apart"));
    }
}

#[test]
fn a_rule_that_only_adds_one_fact_is_a_derivation() {
    let s = schema();
    let d = &transitive_closure(&s)[1];
    let again = Derivation::from_rule(d.rule()).unwrap();
    assert_eq!((again.ob(), again.head()), (d.ob(), d.head()));
    let rel = DerivedRelations::new(s.clone(), vec![transitive_closure(&s)[0].clone(), again]).unwrap();
    let y = rel.close(&with_pairs(&s, 3, "E", &[(0, 1), (1, 2)]));
    assert_eq!(pairs(&y, "Path"), [(0, 1), (1, 2), (0, 2)].into_iter().collect());
    // A rule that adds a vertex (something points at vertices), or adds nothing, is no derivation.
    let l = with_pairs(&s, 2, "E", &[]);
    let r = with_pairs(&s, 3, "E", &[]);
    let incl = Morphism::new(&l, &r, vec![vec![0, 1], vec![], vec![], vec![]], vec![]).unwrap();
    let vertex = Rule::new("vertex", l.clone(), l.clone(), r, Morphism::identity(&l), incl).unwrap();
    let err = Derivation::from_rule(&vertex).unwrap_err();
    assert!(matches!(err, DerivedError::NotAFact { .. }), "{err}");
    let id = Rule::new("id", l.clone(), l.clone(), l.clone(), Morphism::identity(&l), Morphism::identity(&l)).unwrap();
    let err = Derivation::from_rule(&id).unwrap_err();
    assert!(matches!(err, DerivedError::NotADerivation { .. }), "{err}");
}
