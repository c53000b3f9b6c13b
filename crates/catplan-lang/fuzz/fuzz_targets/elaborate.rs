//! Fuzzes elaboration: arbitrary bytes (read as lossy UTF-8) are parsed and elaborated (imports
//! resolved relative to the working directory), and every diagnostic is rendered. Nothing may
//! panic. Seed the corpus with the repository's `examples/**/*.cat`.

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let src = String::from_utf8_lossy(data);
    let loaded = catplan_lang::load_source("fuzz.cat", src.as_ref());
    for d in &loaded.diagnostics {
        let _ = catplan_lang::render(&loaded.sources, d);
    }
    for i in &loaded.module.instances {
        let _ = catplan_lang::instance_text(&i.name, &i.schema, &i.cset);
        for r in loaded.module.rules.iter().filter(|r| r.schema == i.schema) {
            let _ = r.rule.compile().matches(&i.cset, 4);
        }
    }
});
