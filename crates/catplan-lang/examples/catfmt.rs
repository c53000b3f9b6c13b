//! Prints a `.cat` file in canonical form, or its diagnostics: `cargo run --example catfmt FILE`.

use catplan_lang::{parse, print, render_all, SourceMap};

fn main() {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: catfmt FILE.cat");
        std::process::exit(2);
    };
    let src = match std::fs::read_to_string(&path) {
        Ok(src) => src,
        Err(e) => {
            eprintln!("{path}: {e}");
            std::process::exit(1);
        }
    };
    let mut sources = SourceMap::new();
    let file = sources.add(path.clone(), src.clone());
    let (ast, diagnostics) = parse(file, &src);
    if diagnostics.is_empty() {
        print!("{}", print(&ast));
    } else {
        eprint!("{}", render_all(&sources, &diagnostics));
        std::process::exit(1);
    }
}
