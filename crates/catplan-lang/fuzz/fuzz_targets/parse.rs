//! Fuzzes the whole front end: arbitrary bytes (read as lossy UTF-8) are parsed, every
//! diagnostic is rendered and the AST is printed. Nothing may panic.

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let src = String::from_utf8_lossy(data);
    let mut sources = catplan_lang::SourceMap::new();
    let file = sources.add("fuzz.cat", src.as_ref());
    let (ast, diagnostics) = catplan_lang::parse(file, &src);
    for d in &diagnostics {
        let _ = catplan_lang::render(&sources, d);
    }
    let _ = catplan_lang::print(&ast);
});
