//! Pictures drawn by Graphviz (`--renderer graphviz`): styled DOT in the same look as the
//! built-in SVG pictures (elements grouped by type in clusters, attributes inline, a rule's
//! deleted parts red and added parts green), run through Debian's `dot` program; and turning
//! SVG into PNG with whatever rasterizer the machine has.

use super::dot::{digraph, element_id, element_label, hom_edges, q, schema_homs};
use super::svg::{rule_diagram, schema_layers, Mark};
use catplan_core::{CSet, Rule, Schema};
use catplan_lang::element_names;
use std::fmt::Write;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const HEAD: &str = "  newrank=true;\n  fontname=\"DejaVu Sans\";\n  node [shape=box, style=\"rounded,filled\", fillcolor=\"#ffffff\", color=\"#5b82b5\", fontname=\"DejaVu Sans\", fontsize=12];\n  edge [fontname=\"DejaVu Sans\", fontsize=10, color=\"#59636e\", fontcolor=\"#424a53\"];\n";

/// A schema: object types (with attributes) as boxes, morphisms as arrows.
pub fn schema_dot(name: &str, s: &Schema) -> String {
    digraph(name, &titled(HEAD, &format!("schema {name}")), |out| {
        for o in s.obs() {
            let mut label = s.ob_name(o).to_string();
            for &a in s.attrs_of(o) {
                let _ = write!(label, "\n{} : {}", s.attr(a).name, s.attrtype(s.attr(a).codom).name);
            }
            let _ = writeln!(out, "  {} [label={}];", q(s.ob_name(o)), q(&label));
        }
        schema_homs(out, s);
    })
}

/// The statements `head`, then a title at the top of the picture.
fn titled(head: &str, title: &str) -> String {
    format!("{head}  label={};\n  labelloc=t;\n", q(title))
}

/// A state's category of elements, one cluster per object type.
pub fn state_dot(name: &str, x: &CSet) -> String {
    let names = element_names(x);
    digraph(name, HEAD, |out| cset_clusters(out, x, &names, "", &|_, _| Mark::Plain))
}

/// A rule as three clusters `I`, `K`, `O`, deleted parts red, added parts green.
pub fn rule_dot(name: &str, r: &Rule) -> String {
    digraph(name, &titled(&format!("{HEAD}  compound=true;\n"), &format!("rule {name}")), |out| rule_clusters(out, r))
}

fn rule_clusters(out: &mut String, r: &Rule) {
    let rd = rule_diagram(r);
    let d = &rd.diagram;
    let titles = ["I: keep + delete", "K: keep", "O: keep + add"];
    for (i, v) in rd.views.iter().enumerate() {
        let tag = ["I", "K", "O"][i];
        let _ = writeln!(out, "  subgraph cluster_{tag} {{\n    label={};\n    color=\"#d0d7de\";", q(titles[i]));
        for (b, n) in d.nodes.iter().enumerate() {
            if !v.visible[b] {
                continue;
            }
            let (title, lines) = v.text[b].clone().unwrap_or_else(|| (n.title.clone(), n.lines.clone()));
            let mut label = title;
            for l in lines {
                let _ = write!(label, "\n{l}");
            }
            let group = n.group.map(|g| d.groups[g].title.clone()).unwrap_or_default();
            let _ = writeln!(
                out,
                "    {} [label={}{}];",
                q(&format!("{tag}:{b}")),
                q(&format!("{label}\n({group})")),
                mark_style(v.marks[b])
            );
        }
        for &(e, mark) in &v.edges {
            let ed = &d.edges[e];
            let _ = writeln!(
                out,
                "    {} -> {} [label={}{}];",
                q(&format!("{tag}:{}", ed.from)),
                q(&format!("{tag}:{}", ed.to)),
                q(&ed.label),
                edge_style(mark)
            );
        }
        out.push_str("  }\n");
    }
}

fn mark_style(m: Mark) -> &'static str {
    match m {
        Mark::Plain => "",
        Mark::Matched => ", fillcolor=\"#ddf4ff\", color=\"#0969da\", penwidth=2",
        Mark::Deleted => ", fillcolor=\"#ffebe9\", color=\"#cf222e\", penwidth=2",
        Mark::Added => ", fillcolor=\"#dafbe1\", color=\"#1a7f37\", penwidth=2",
        Mark::Goal => ", fillcolor=\"#fff8c5\", color=\"#9a6700\", penwidth=2",
    }
}

fn edge_style(m: Mark) -> &'static str {
    match m {
        Mark::Plain => "",
        Mark::Matched => ", color=\"#0969da\", penwidth=2",
        Mark::Deleted => ", color=\"#cf222e\", fontcolor=\"#cf222e\", penwidth=2",
        Mark::Added => ", color=\"#1a7f37\", fontcolor=\"#1a7f37\", penwidth=2",
        Mark::Goal => ", color=\"#9a6700\", penwidth=2",
    }
}

const FILLS: [&str; 8] = ["#eef4fb", "#fdf3e6", "#edf7ed", "#f5effa", "#fbefef", "#eaf6f6", "#f8f5e4", "#f0f1f4"];

fn cset_clusters(
    out: &mut String,
    x: &CSet,
    names: &[Vec<String>],
    prefix: &str,
    mark: &dyn Fn(catplan_core::ObId, u32) -> Mark,
) {
    let s = x.schema();
    let layers = schema_layers(s);
    let id = |o: catplan_core::ObId, p: u32| element_id(s, prefix, o, p);
    for o in s.obs() {
        if x.n_parts(o) == 0 {
            continue;
        }
        let _ = writeln!(
            out,
            "  subgraph {} {{\n    label={};\n    style=\"rounded,filled\";\n    fillcolor={};\n    color=\"#d0d7de\";",
            q(&format!("cluster_{prefix}{}", s.ob_name(o))),
            q(s.ob_name(o)),
            q(FILLS[o.idx() % FILLS.len()])
        );
        for p in x.parts(o) {
            let label = element_label(x, o, p, names[o.idx()][p as usize].clone());
            let _ = writeln!(out, "    {} [label={}{}];", id(o, p), q(&label), mark_style(mark(o, p)));
        }
        out.push_str("  }\n");
    }
    // Same layer for all elements of types on one schema layer.
    let mut by_layer: Vec<Vec<String>> = Vec::new();
    for o in s.obs() {
        let l = layers[o.idx()];
        if by_layer.len() <= l {
            by_layer.resize(l + 1, Vec::new());
        }
        by_layer[l].extend(x.parts(o).map(|p| id(o, p)));
    }
    for l in by_layer.iter().filter(|l| l.len() > 1) {
        let _ = writeln!(out, "  {{ rank=same; {} }}", l.join("; "));
    }
    hom_edges(out, x, prefix, "  ");
}

/// Where a program is on `PATH`.
pub fn which(program: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path).map(|d| d.join(program)).find(|p| p.is_file())
}

/// Runs Graphviz's `dot -T<format>` on DOT text.
///
/// # Errors
/// When `dot` is not installed or fails.
pub fn run_dot(dot: &str, format: &str) -> Result<Vec<u8>, String> {
    let Some(bin) = which("dot") else {
        return Err("Graphviz's `dot` is not installed (Debian: apt-get install graphviz); \
             leave out `--renderer graphviz` to use catplan's own renderer"
            .into());
    };
    let mut child = Command::new(bin)
        .arg(format!("-T{format}"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot run dot: {e}"))?;
    let mut stdin = child.stdin.take().expect("piped");
    let text = dot.to_string();
    let writer = std::thread::spawn(move || stdin.write_all(text.as_bytes()));
    let out = child.wait_with_output().map_err(|e| format!("dot failed: {e}"))?;
    let _ = writer.join();
    if !out.status.success() {
        return Err(format!("dot failed: {}", String::from_utf8_lossy(&out.stderr).trim()));
    }
    Ok(out.stdout)
}

/// The Chromium (or Chrome) binary, if one is installed.
pub fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("CATPLAN_CHROMIUM").map(PathBuf::from).filter(|p| p.is_file()) {
        return Some(p);
    }
    ["chromium", "chromium-browser", "google-chrome", "google-chrome-stable"].iter().find_map(|b| which(b))
}

/// The flags that make headless Chromium work in a container and stay off the network.
pub const CHROMIUM_FLAGS: [&str; 9] = [
    "--headless",
    "--disable-dev-shm-usage",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
];

/// A fresh, empty directory under the system's temporary directory.
pub fn scratch_dir(tag: &str) -> std::io::Result<PathBuf> {
    use std::sync::atomic::{AtomicU64, Ordering};
    static N: AtomicU64 = AtomicU64::new(0);
    let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.subsec_nanos());
    let d = std::env::temp_dir().join(format!(
        "catplan-{tag}-{}-{nanos}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::create_dir_all(&d)?;
    Ok(d)
}

/// Turns an SVG picture of the given size into PNG (at twice the resolution): with
/// `rsvg-convert` when installed, else with headless Chromium.
///
/// # Errors
/// When neither is installed, or the program fails.
pub fn svg_to_png(svg: &str, width: f64, height: f64) -> Result<Vec<u8>, String> {
    let dir = scratch_dir("png").map_err(|e| format!("cannot make a temporary directory: {e}"))?;
    let result = rasterize_in(&dir, svg, width, height);
    let _ = std::fs::remove_dir_all(&dir);
    result
}

fn rasterize_in(dir: &Path, svg: &str, width: f64, height: f64) -> Result<Vec<u8>, String> {
    let input = dir.join("picture.svg");
    let output = dir.join("picture.png");
    std::fs::write(&input, svg).map_err(|e| e.to_string())?;
    if let Some(rsvg) = which("rsvg-convert") {
        let st = Command::new(rsvg)
            .args(["--zoom", "2", "-o"])
            .arg(&output)
            .arg(&input)
            .stderr(Stdio::null())
            .status()
            .map_err(|e| format!("cannot run rsvg-convert: {e}"))?;
        if st.success() {
            return std::fs::read(&output).map_err(|e| e.to_string());
        }
    }
    let Some(chrome) = chromium() else {
        return Err("PNG needs a rasterizer: install librsvg2-bin (rsvg-convert) or chromium, or Graphviz \
             and add `--renderer graphviz`; `--to svg` needs nothing"
            .into());
    };
    let profile = dir.join("profile");
    let mut child = Command::new(chrome)
        .args(CHROMIUM_FLAGS)
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg("--hide-scrollbars")
        .arg("--force-device-scale-factor=2")
        .arg(format!("--window-size={},{}", width.ceil() as u32, height.ceil() as u32))
        .arg(format!("--screenshot={}", output.display()))
        .arg(format!("file://{}", input.display()))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .map_err(|e| format!("cannot run chromium: {e}"))?;
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    loop {
        match child.try_wait() {
            Ok(Some(_)) => break,
            Ok(None) if std::time::Instant::now() < deadline => {
                std::thread::sleep(std::time::Duration::from_millis(50))
            }
            _ => {
                let _ = child.kill();
                let _ = child.wait();
                return Err("chromium did not finish within 60 s".into());
            }
        }
    }
    std::fs::read(&output).map_err(|e| format!("chromium wrote no screenshot: {e}"))
}
