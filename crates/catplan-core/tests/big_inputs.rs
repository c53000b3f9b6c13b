//! Big inputs on a small stack: a hom search over a 10,000-part pattern, an isomorphism test
//! between 5,000-element states and a schema with a 10,000-type chain. Each runs on a thread
//! with a 256 KiB stack, so a recursion whose depth grows with the input would overflow it.

mod common;

use catplan_core::hom::{count_homomorphisms, homomorphism, HomOptions};
use catplan_core::iso::{is_isomorphic, isomorphism};
use catplan_core::schema::SchemaBuilder;
use common::{cycle, graph, graph_schema, path};

/// Runs `f` on a thread with a 256 KiB stack and returns its result.
fn on_small_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new().stack_size(256 * 1024).spawn(f).expect("spawn").join().expect("no overflow")
}

#[test]
fn a_ten_thousand_part_pattern_maps_into_a_bigger_graph() {
    let found = on_small_stack(|| {
        let s = graph_schema();
        // 5,000 vertices and 4,999 edges: 9,999 parts, each its own step of the search.
        let pattern = path(&s, 5_000);
        let monic = homomorphism(&pattern, &path(&s, 5_010), &HomOptions::monic());
        let into_cycle = homomorphism(&pattern, &cycle(&s, 5_000), &HomOptions::monic());
        (monic.map(|m| m.is_monic()), into_cycle.is_some())
    });
    assert_eq!(found, (Some(true), true));
}

#[test]
fn a_path_of_ten_thousand_parts_wraps_around_a_cycle() {
    let n = on_small_stack(|| {
        let s = graph_schema();
        count_homomorphisms(&path(&s, 5_001), &cycle(&s, 7), &HomOptions::default())
    });
    // One map per image of the first vertex.
    assert_eq!(n, 7);
}

/// A directed cycle of `n` vertices whose vertex and edge ids are shuffled.
fn shuffled_cycle(s: &std::sync::Arc<catplan_core::Schema>, n: u32) -> catplan_core::CSet {
    let perm = |i: u32| (i * 7919 + 13) % n;
    let edges: Vec<(u32, u32)> = (0..n).map(|i| perm(i * 3 % n)).map(|i| (perm(i), perm((i + 1) % n))).collect();
    graph(s, n, &edges)
}

#[test]
fn five_thousand_element_states_are_compared_for_isomorphism() {
    let (same, different) = on_small_stack(|| {
        let s = graph_schema();
        let (a, b) = (cycle(&s, 2_500), shuffled_cycle(&s, 2_500));
        let iso = isomorphism(&a, &b, false).map(|m| m.is_iso(&b));
        (iso, is_isomorphic(&a, &path(&s, 2_500), false))
    });
    assert_eq!(same, Some(true));
    assert!(!different);
}

#[test]
fn a_loop_through_ten_thousand_types_is_found() {
    let cyc = on_small_stack(|| {
        let mut b = SchemaBuilder::new();
        let obs: Vec<_> = (0..10_000).map(|i| b.add_ob(&format!("T{i}")).unwrap()).collect();
        for i in 0..obs.len() {
            b.add_hom(&format!("f{i}"), obs[i], obs[(i + 1) % obs.len()]).unwrap();
        }
        let s = b.current().clone();
        s.find_loop_from(obs[0]).map(|c| c.len())
    });
    assert_eq!(cyc, Some(10_000));
}

#[test]
fn a_limit_of_ten_thousand_factors_is_computed() {
    let sizes = on_small_stack(|| {
        let s = graph_schema();
        // A vertex with a loop is terminal among graphs: the product of any number of them is one.
        let point = cycle(&s, 1);
        let factors: Vec<&catplan_core::CSet> = vec![&point; 10_000];
        let l = catplan_core::limit::limit(&factors, &[]).expect("a limit");
        let two = catplan_core::limit::limit(&[&cycle(&s, 2), &cycle(&s, 3)], &[]).expect("a product");
        (l.apex.size(), l.legs.len(), two.apex.size())
    });
    // C2 x C3 = C6: 6 vertices and 6 edges.
    assert_eq!(sizes, (2, 10_000, 12));
}

#[test]
fn naming_a_hundred_thousand_parts_takes_linear_time() {
    // A state read back from a database names every part afresh; each name is its own base.
    let s = graph_schema();
    let mut x = catplan_core::CSet::new(s.clone());
    let v = s.ob_by_name("V").unwrap();
    x.add_parts(v, 100_000);
    let t = std::time::Instant::now();
    for p in x.parts(v) {
        x.set_name(v, p, &format!("v{p}.is"));
    }
    let secs = t.elapsed().as_secs_f64();
    assert_eq!(x.name(v, 99_999).as_deref(), Some("v99999.is"));
    assert_eq!(x.find_name(v, "v5.is"), Some(5));
    // Quadratic interning (a linear scan of the bases per name) takes minutes here.
    assert!(secs < 5.0, "naming 100,000 parts took {secs:.1} s");
}
