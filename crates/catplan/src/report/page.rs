//! The report's HTML: one file, its styles and its script inline, pictures as inline SVG.

use crate::format::svg::esc;
use catplan_plan::{SearchResult, Status};
use serde_json::Value as Json;
use std::fmt::Write;

/// One position of the stepper: a heading, a line of text and pictures with captions.
pub struct Frame {
    /// Short title for the stepper (`Step 1 of 3`).
    pub title: String,
    /// The heading.
    pub heading: String,
    /// A sentence on what happens.
    pub summary: String,
    /// Captioned SVG pictures.
    pub figures: Vec<(String, String)>,
}

/// What the page shows.
pub struct Page<'a> {
    pub problem: String,
    pub schema_name: String,
    pub init: String,
    pub result: &'a SearchResult,
    pub steps: Vec<String>,
    pub trace_error: Option<String>,
    pub frames: Vec<Frame>,
    pub schema: Option<String>,
    pub rules: Vec<(String, String)>,
}

const STYLE: &str = r#"
:root { --fg:#1f2328; --muted:#59636e; --line:#d0d7de; --bg:#f6f8fa; --accent:#0969da; }
* { box-sizing: border-box; }
body { margin: 0; font: 15px/1.45 "DejaVu Sans", Verdana, Helvetica, Arial, sans-serif; color: var(--fg); background: #fff; }
header { padding: 18px 28px 10px; border-bottom: 1px solid var(--line); background: var(--bg); }
h1 { margin: 0 0 4px; font-size: 22px; }
h2 { font-size: 18px; margin: 22px 0 8px; }
h3 { font-size: 15px; margin: 16px 0 6px; }
main { padding: 4px 28px 40px; }
code { font-family: "DejaVu Sans Mono", Menlo, Consolas, monospace; font-size: 13.5px; }
.status { display: inline-block; padding: 2px 10px; border-radius: 12px; font-weight: bold; font-size: 13px; }
.status.solved { background: #dafbe1; color: #1a7f37; }
.status.unsolvable, .status.limit { background: #ffebe9; color: #cf222e; }
.facts { color: var(--muted); margin: 6px 0 0; }
#stepper { position: sticky; top: 0; z-index: 2; display: flex; gap: 12px; align-items: center; flex-wrap: wrap;
  padding: 10px 0; background: #fff; border-bottom: 1px solid var(--line); }
#stepper button { font: inherit; padding: 4px 14px; border: 1px solid var(--line); border-radius: 6px; background: var(--bg); cursor: pointer; }
#stepper button:disabled { opacity: .45; cursor: default; }
#slider { flex: 1 1 240px; max-width: 520px; }
#position { font-weight: bold; min-width: 9em; }
.legend { display: flex; gap: 16px; flex-wrap: wrap; color: var(--muted); font-size: 13px; }
.swatch { display: inline-block; width: 12px; height: 12px; border-radius: 2px; border: 2px solid; vertical-align: -1px; margin-right: 5px; }
.sw-matched { background: #ddf4ff; border-color: #0969da; }
.sw-deleted { background: #ffebe9; border-color: #cf222e; }
.sw-added { background: #dafbe1; border-color: #1a7f37; }
.sw-goal { background: #fff8c5; border-color: #9a6700; }
#steps { margin: 8px 0 0; padding-left: 2.2em; }
#steps li { padding: 2px 6px; border-radius: 4px; cursor: pointer; }
#steps li.current { background: #ddf4ff; }
#steps a { color: inherit; text-decoration: none; }
.frame h2 { margin-top: 16px; }
.summary { color: var(--muted); margin: 0 0 10px; }
.figures { display: flex; gap: 14px; flex-wrap: wrap; align-items: flex-start; }
.figures figure { flex: 1 1 0; min-width: min(100%, 340px); }
figure { margin: 0; padding: 8px; border: 1px solid var(--line); border-radius: 8px; max-width: 100%; overflow-x: auto; }
figcaption { font-weight: bold; color: var(--muted); font-size: 13px; margin: 0 0 4px 4px; text-transform: uppercase; letter-spacing: .04em; }
svg.catplan { display: block; max-width: 100%; height: auto; }
figure.wide svg.catplan { max-width: none; }
.node { transition: opacity .2s; }
table.stats { border-collapse: collapse; font-size: 14px; }
table.stats td, table.stats th { padding: 3px 14px 3px 0; text-align: left; border-bottom: 1px solid #eaeef2; }
table.stats td.num { text-align: right; font-variant-numeric: tabular-nums; }
.error { color: #cf222e; font-weight: bold; }
.rule { margin-bottom: 16px; }
"#;

const SCRIPT: &str = r#"
(function () {
  var frames = Array.prototype.slice.call(document.querySelectorAll('section.frame'));
  var items = Array.prototype.slice.call(document.querySelectorAll('#steps li'));
  var slider = document.getElementById('slider');
  var prev = document.getElementById('prev');
  var next = document.getElementById('next');
  var position = document.getElementById('position');
  var current = 0;
  function show(i) {
    i = Math.max(0, Math.min(frames.length - 1, i | 0));
    current = i;
    frames.forEach(function (f, k) { f.hidden = k !== i; });
    items.forEach(function (li) { li.classList.toggle('current', Number(li.dataset.frame) === i); });
    slider.value = String(i);
    prev.disabled = i === 0;
    next.disabled = i === frames.length - 1;
    position.textContent = frames[i].dataset.title;
    document.body.dataset.frame = String(i);
    try { history.replaceState(null, '', '#step=' + i); } catch (e) { /* file: URLs in some browsers */ }
  }
  prev.addEventListener('click', function () { show(current - 1); });
  next.addEventListener('click', function () { show(current + 1); });
  slider.addEventListener('input', function () { show(Number(slider.value)); });
  items.forEach(function (li) {
    li.addEventListener('click', function (e) { e.preventDefault(); show(Number(li.dataset.frame)); });
  });
  document.addEventListener('keydown', function (e) {
    if (e.target && e.target.tagName === 'INPUT') { return; }
    if (e.key === 'ArrowLeft') { show(current - 1); }
    if (e.key === 'ArrowRight') { show(current + 1); }
  });
  var m = /step=(\d+)/.exec(location.hash);
  show(m ? Number(m[1]) : 0);
})();
"#;

fn num(v: &Json) -> String {
    match v {
        Json::Number(n) => match n.as_f64() {
            Some(f) if n.is_f64() => {
                if f >= 100.0 {
                    format!("{f:.0}")
                } else {
                    format!("{f:.3}")
                }
            }
            _ => n.to_string(),
        },
        Json::Null => "–".into(),
        Json::Array(a) => a.iter().map(num).collect::<Vec<_>>().join(" / "),
        other => other.to_string(),
    }
}

/// Pictures wider than this (px) scroll instead of shrinking.
const WIDE: f64 = 2400.0;

/// The `width` of an SVG document's root element.
fn svg_width(svg: &str) -> f64 {
    svg.find(" width=\"")
        .and_then(|i| {
            let rest = &svg[i + 8..];
            rest[..rest.find('"')?].parse().ok()
        })
        .unwrap_or(400.0)
}

/// The page.
pub fn html(p: &Page) -> String {
    let r = p.result;
    let mut out = String::with_capacity(64 * 1024);
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
         <title>catplan report: {}</title><style>{STYLE}</style></head><body>",
        esc(&p.problem)
    );
    let (status_class, status_text) = match r.status {
        Status::Solved => {
            let n = r.steps.len();
            ("solved", format!("solved: {n} step{}, cost {}", if n == 1 { "" } else { "s" }, r.cost.unwrap_or(0.0)))
        }
        Status::Unsolvable => ("unsolvable", "unsolvable: no plan exists".to_string()),
        Status::Limit => (
            "limit",
            format!(
                "no plan found: stopped by the {} limit",
                r.limit.map_or("resource".to_string(), |l| serde_json::to_value(l)
                    .ok()
                    .and_then(|v| v.as_str().map(str::to_string))
                    .unwrap_or_default())
            ),
        ),
    };
    let _ = write!(
        out,
        "<header><h1>Plan for problem <code>{}</code></h1><span class=\"status {status_class}\" id=\"status\">{}</span>\
         <p class=\"facts\">schema <code>{}</code> · initial state <code>{}</code> · {} expanded, {} generated, {:.3} s</p></header><main>",
        esc(&p.problem),
        esc(&status_text),
        esc(&p.schema_name),
        esc(&p.init),
        r.stats.expanded,
        r.stats.generated,
        r.stats.time_secs
    );
    if let Some(e) = &p.trace_error {
        let _ = write!(out, "<p class=\"error\">The plan could not be replayed: {}</p>", esc(e));
    }
    // The plan.
    out.push_str("<h2>The plan</h2>");
    if p.steps.is_empty() {
        let what = if r.solved() { "The goal holds in the initial state: nothing to do." } else { "No plan." };
        let _ = write!(out, "<p>{what}</p>");
    } else {
        out.push_str("<ol id=\"steps\">");
        for (i, s) in p.steps.iter().enumerate() {
            let _ =
                write!(out, "<li data-frame=\"{n}\"><a href=\"#step={n}\"><code>{}</code></a></li>", esc(s), n = i + 1);
        }
        out.push_str("</ol>");
    }
    // The stepper and its frames.
    let last = p.frames.len().saturating_sub(1);
    let _ = write!(
        out,
        "<h2>Step through</h2><div id=\"stepper\"><button id=\"prev\" type=\"button\">◀ Previous</button>\
         <input id=\"slider\" type=\"range\" min=\"0\" max=\"{last}\" step=\"1\" value=\"0\" aria-label=\"step\">\
         <button id=\"next\" type=\"button\">Next ▶</button><span id=\"position\"></span>\
         <span class=\"legend\"><span><i class=\"swatch sw-matched\"></i>matched</span>\
         <span><i class=\"swatch sw-deleted\"></i>deleted</span><span><i class=\"swatch sw-added\"></i>added</span>\
         <span><i class=\"swatch sw-goal\"></i>goal</span></span></div>"
    );
    for (i, f) in p.frames.iter().enumerate() {
        let _ = write!(
            out,
            "<section class=\"frame\" id=\"frame-{i}\" data-frame=\"{i}\" data-title=\"{}\"{}><h2>{}</h2><p class=\"summary\">{}</p><div class=\"figures\">",
            esc(&f.title),
            if i == 0 { "" } else { " hidden" },
            esc(&f.heading),
            esc(&f.summary)
        );
        for (caption, svg) in &f.figures {
            // Side by side while each keeps 60% of its size, else one under the other; very
            // wide pictures keep their size and scroll sideways rather than shrink to nothing.
            let w = svg_width(svg);
            let _ = write!(
                out,
                "<figure data-role=\"{}\"{} style=\"min-width: min(100%, {:.0}px)\"><figcaption>{}</figcaption>{svg}</figure>",
                esc(caption),
                if w > WIDE { " class=\"wide\"" } else { "" },
                w * 0.6,
                esc(caption)
            );
        }
        out.push_str("</div></section>");
    }
    // The problem.
    out.push_str("<h2 id=\"problem\">The problem</h2>");
    if let Some(s) = &p.schema {
        let _ = write!(out, "<h3>Schema <code>{}</code></h3><figure>{s}</figure>", esc(&p.schema_name));
    }
    for (name, svg) in &p.rules {
        let _ = write!(out, "<h3>Rule <code>{}</code></h3><figure class=\"rule\">{svg}</figure>", esc(name));
    }
    // Statistics.
    out.push_str("<h2 id=\"stats\">Search statistics</h2><table class=\"stats\" id=\"stats-table\">");
    let _ = write!(out, "<tr><th>status</th><td class=\"num\">{}</td></tr>", esc(&status_text));
    if let Ok(Json::Object(m)) = serde_json::to_value(&r.stats) {
        for (k, v) in m {
            let _ =
                write!(out, "<tr><th>{}</th><td class=\"num\">{}</td></tr>", esc(&k.replace('_', " ")), esc(&num(&v)));
        }
    }
    out.push_str("</table></main>");
    let _ = writeln!(out, "<script>{SCRIPT}</script></body></html>");
    out
}
