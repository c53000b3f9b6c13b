//! The symmetries a [`RigidSeed`] keeps of the part of a world no rule changes: every
//! automorphism but the identity, as group theory counts them, or none kept where there are
//! more than [`MAX_SYMMETRIES`]. The state store tests mirror-image states by them.
mod common;
use catplan_core::iso::{RigidSeed, MAX_SYMMETRIES};
use catplan_core::schema::examples;
use catplan_core::*;
use common::*;
use std::sync::Arc;

fn symmetric_schema() -> Arc<Schema> {
    Arc::new(examples::symmetric_graph())
}

/// The number of non-identity symmetries the seed of a graph (all of it rigid) keeps.
fn kept(x: &CSet) -> Option<usize> {
    let seed = RigidSeed::new(x, true, &[true, true]).expect("a seed");
    seed.symmetries().map(<[_]>::len)
}

#[test]
fn a_directed_cycle_has_its_rotations() {
    let g = graph_schema();
    assert_eq!(kept(&cycle(&g, 4)), Some(3));
    assert_eq!(kept(&cycle(&g, 7)), Some(6));
}

#[test]
fn an_undirected_square_has_the_dihedral_group() {
    // Rotations and reflections of a square: the dihedral group of order 8.
    let g = symmetric_schema();
    assert_eq!(kept(&symmetric(&g, 4, &[(0, 1), (1, 2), (2, 3), (3, 0)])), Some(7));
}

#[test]
fn a_path_has_its_reversal_only_when_undirected() {
    assert_eq!(kept(&path(&graph_schema(), 3)), Some(0));
    assert_eq!(kept(&symmetric(&symmetric_schema(), 3, &[(0, 1), (1, 2)])), Some(1));
}

#[test]
fn a_complete_graph_has_too_many_to_keep() {
    // K5 has 5! = 120 automorphisms, more than are kept.
    let g = symmetric_schema();
    let edges: Vec<(u32, u32)> = (0..5).flat_map(|a| (a + 1..5).map(move |b| (a, b))).collect();
    const { assert!(120 > MAX_SYMMETRIES) };
    assert_eq!(kept(&symmetric(&g, 5, &edges)), None);
}

#[test]
fn every_kept_symmetry_is_an_automorphism() {
    let g = symmetric_schema();
    let x = symmetric(&g, 4, &[(0, 1), (1, 2), (2, 3), (3, 0)]);
    let seed = RigidSeed::new(&x, true, &[true, true]).unwrap();
    for sigma in seed.symmetries().unwrap() {
        let m = Morphism::new(&x, &x, sigma.clone(), Vec::new()).expect("a natural map");
        assert!(m.is_iso(&x));
    }
}
