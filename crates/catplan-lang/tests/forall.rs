//! `forall` blocks in rules: they parse, print back, elaborate into the core's blocks, and
//! mistakes are reported with their codes (E0115, E0252).

use catplan_lang::{load_source, render_all};

const LIGHTS: &str = "schema Lights {
  ob Room, Lamp, On, In
  hom lamp : On -> Lamp
  hom in_lamp : In -> Lamp
  hom in_room : In -> Room
  unique On(lamp)
}

instance start : Lights {
  r, s : Room
  a, b, c : Lamp
  ia : In { in_lamp = a, in_room = r }
  ib : In { in_lamp = b, in_room = r }
  ic : In { in_lamp = c, in_room = s }
}
";

fn codes(text: &str) -> Vec<&'static str> {
    load_source("t.cat", text).diagnostics.iter().map(|d| d.code).collect()
}

#[test]
fn a_forall_block_switches_on_every_lamp_of_a_room() {
    let text = format!(
        "{LIGHTS}
rule switch : Lights {{
  keep {{ room : Room }}
  forall {{
    keep {{ l : Lamp; i : In {{ in_lamp = l, in_room = room }} }}
    add  {{ o : On {{ lamp = l }} }}
  }}
}}
"
    );
    let l = load_source("t.cat", &text);
    assert!(l.diagnostics.is_empty(), "{}", render_all(&l.sources, &l.diagnostics));
    let def = l.module.rule("switch").unwrap();
    assert_eq!(def.rule.blocks().len(), 1);
    let x = &l.module.instance("start").unwrap().cset;
    let m = def.rule.compile().matches(x, 10);
    assert_eq!(m.len(), 2, "one match per room");
    // Room r has two lamps: one step switches both on.
    let on = l.module.schema("Lights").unwrap().schema.ob_by_name("On").unwrap();
    let counts: Vec<u32> = m.iter().map(|m| def.rule.rewrite(x, m).unwrap().state.n_parts(on)).collect();
    assert_eq!(counts, vec![2, 1]);
}

#[test]
fn cost_and_nested_forall_are_not_part_of_a_block() {
    for inner in ["cost 2", "nonmonic l", "forall { keep { m : Lamp } }"] {
        let text = format!("{LIGHTS}\nrule r : Lights {{\n  keep {{ room : Room }}\n  forall {{\n    keep {{ l : Lamp }}\n    {inner}\n  }}\n}}\n");
        assert!(codes(&text).contains(&"E0115"), "{inner}: {:?}", codes(&text));
    }
}

#[test]
fn a_block_that_merges_the_rules_generators_is_refused() {
    // The block's equation makes the rule's two rooms one: the rule's pattern does not sit in
    // the block's.
    let text = format!(
        "{LIGHTS}\nrule r : Lights {{\n  keep {{ x, y : Room }}\n  forall {{\n    keep {{ l : Lamp; x = y }}\n  }}\n}}\n"
    );
    let c = codes(&text);
    assert_eq!(c, vec!["E0252"], "{c:?}");
}

#[test]
fn a_forall_block_prints_back() {
    let text = format!("{LIGHTS}\nrule r : Lights {{\n  keep {{ room : Room }}\n  forall {{\n    keep {{ l : Lamp }}\n    add {{ o : On {{ lamp = l }} }}\n  }}\n}}\n");
    let (file, diags) = catplan_lang::parse(catplan_lang::span::FileId(0), &text);
    assert!(diags.is_empty());
    let printed = catplan_lang::print::print(&file);
    assert!(printed.contains("forall {"), "{printed}");
    let (again, d2) = catplan_lang::parse(catplan_lang::span::FileId(0), &printed);
    assert!(d2.is_empty(), "{printed}");
    assert_eq!(catplan_lang::print::print(&again), printed);
}
