//! What the world-store tests share: `.cat` text loaded from a scratch file, a file's rules,
//! and a state's rows in a comparable form.
#![allow(dead_code)]

use catplan_core::CSet;
use catplan_db::RuleSet;
use catplan_lang::Loaded;

/// Loads `.cat` text written to a scratch file `name.cat`; it must have no errors.
pub fn load_text(name: &str, text: &str) -> Loaded {
    // (A file per call: tests run in parallel, and two writing one file made one of them read
    // it half-written.)
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("catplan-db-cat-{}-{call}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.cat"));
    std::fs::write(&path, text).unwrap();
    let loaded = catplan_lang::load(path.to_str().unwrap()).unwrap();
    assert!(!catplan_lang::has_errors(&loaded.diagnostics), "{:?}", loaded.diagnostics);
    loaded
}

/// The rules of a loaded file, with their generators' print order and the derived relations
/// of the first schema.
pub fn rules(l: &Loaded) -> RuleSet {
    let rs = RuleSet::new(
        l.module.rules.iter().map(|r| r.rule.clone()).collect(),
        l.module.rules.iter().map(|r| r.generator_order()).collect(),
    );
    match l.module.schemas.first() {
        Some(s) => rs.with_derived(s.derived.clone()),
        None => rs,
    }
}

/// Every element of a state as `Type name: field=value ...`, sorted: equal for equal worlds.
pub fn rows(x: &CSet) -> Vec<String> {
    let s = x.schema();
    let mut out = Vec::new();
    for o in s.obs() {
        for p in x.parts(o) {
            let mut line = format!("{} {}:", s.ob_name(o), x.name(o, p).unwrap_or_default());
            for &h in s.homs_out(o) {
                let c = s.hom(h).codom;
                line.push_str(&format!(" {}={}", s.hom(h).name, x.name(c, x.subpart(p, h)).unwrap_or_default()));
            }
            for &a in s.attrs_of(o) {
                line.push_str(&format!(" {}={}", s.attr(a).name, x.attr(p, a)));
            }
            out.push(line);
        }
    }
    out.sort();
    out
}
