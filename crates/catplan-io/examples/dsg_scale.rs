//! Times the library's Spark-DSG import (JSON -> C-set) and export (C-set -> JSON) on files
//! made by `bench/gen_dsg.py`: `cargo run --release -p catplan-io --example dsg_scale -- FILE...`.
//! (The CLI's import also writes the `.cat` text; its export first elaborates that text.)

use catplan_io::spark_dsg::{export, import, import_file, summary, ONTOLOGY, SCHEMA};
use std::time::Instant;

fn main() {
    let loaded = catplan_lang::load_source("dsg.cat", ONTOLOGY);
    let schema = loaded.module.schema(SCHEMA).expect("the ontology").schema.clone();
    // `--import-only FILE`: only JSON -> C-set, from the text read whole; `--stream-only FILE`:
    // the same streamed from the file (peak memory measured from outside: `/usr/bin/time -f %M`).
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let [flag, path] = args.as_slice() {
        let x = match flag.as_str() {
            "--import-only" => import(&schema, &std::fs::read_to_string(path).expect("readable")),
            "--stream-only" => import_file(&schema, std::path::Path::new(path)),
            _ => return eprintln!("usage: dsg_scale [--import-only | --stream-only] FILE | FILE..."),
        };
        return println!("{}", summary(&x.expect("a scene graph")));
    }
    println!("| file | what | import (JSON -> C-set) | .cat text | export (C-set -> JSON) |");
    println!("|---|---|---|---|---|");
    for path in std::env::args().skip(1) {
        let text = std::fs::read_to_string(&path).expect("readable");
        let t0 = Instant::now();
        let x = import(&schema, &text).expect("a scene graph");
        let t1 = Instant::now();
        let cat = catplan_lang::instance_text("scene", SCHEMA, &x);
        let t2 = Instant::now();
        let out = export(&x).expect("exportable");
        let t3 = Instant::now();
        assert!(out.len() > text.len() / 2 && !cat.is_empty());
        let ms = |a: Instant, b: Instant| format!("{:.0} ms", (b - a).as_secs_f64() * 1e3);
        println!("| {path} | {} | {} | {} | {} |", summary(&x), ms(t0, t1), ms(t1, t2), ms(t2, t3));
    }
}
