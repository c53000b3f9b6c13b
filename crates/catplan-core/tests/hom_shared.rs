//! Regression: parts allowed to share an image (`HomOptions::shared`, a rule's `nonmonic`)
//! used to be refused by the monic search's shortcut "the pattern has more parts than the
//! target", which ignored them.
mod common;
use catplan_core::*;
use common::*;

#[test]
fn shared_parts_fit_into_fewer_parts() {
    let g = graph_schema();
    let two = graph(&g, 2, &[]);
    let one = graph(&g, 1, &[]);
    let v = g.ob_by_name("V").unwrap();
    assert_eq!(count_homomorphisms(&two, &one, &HomOptions::monic()), 0);
    let opts = HomOptions { shared: vec![(v, 0, 1)], ..HomOptions::monic() };
    assert_eq!(count_homomorphisms(&two, &one, &opts), 1);
    // Into two vertices: the two injective maps and the two that share.
    assert_eq!(count_homomorphisms(&two, &two, &opts), 4);
}
