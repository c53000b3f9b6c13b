//! Writing a C-set back as a `.cat` instance that elaborates to it again (up to the ids of
//! unlabelled parts), so that a state can be saved, read and rewritten further.
//!
//! The generators are the labelled parts (under their labels), then the parts nothing points
//! at, then one part of each cycle that is still unreached. Every other part is written as the
//! shortest path that reaches it from a generator (`bread.loaf_is`). Each generator gets one
//! field per morphism or attribute value that the paths do not already say, so re-elaborating
//! the text rebuilds exactly this C-set. Attribute variables that appear once are left out (a
//! fresh variable is the default); shared ones are written `?v1`, `?v2`, ...

use crate::ast::{self, Body, FieldEq, GenDecl, Ident, Instance, Item, LitValue, Literal, PathStart, PathTerm, Stmt};
use crate::span::Span;
use catplan_core::{AttrTypeId, CSet, HomId, ObId, Part, Value};
use std::collections::{HashMap, HashSet, VecDeque};

/// How a part is reached: from the generator with this index, along these morphisms.
type Reach = (usize, Vec<HomId>);

/// Words that cannot name a generator.
const RESERVED: [&str; 5] = ["true", "false", "and", "or", "not"];

/// Returns `x` as the text of `instance NAME : SCHEMA { ... }`.
pub fn instance_text(name: &str, schema: &str, x: &CSet) -> String {
    let file = ast::File { items: vec![Item::Instance(instance(name, schema, x))], span: Span::default() };
    crate::print(&file)
}

/// Returns `x` as an instance AST (spans are all empty).
pub fn instance(name: &str, schema: &str, x: &CSet) -> Instance {
    let s = x.schema();
    let n_obs = s.n_obs();
    // Generators and their names.
    let mut gen_name: Vec<Vec<Option<String>>> = s.obs().map(|o| vec![None; x.n_parts(o) as usize]).collect();
    let mut used: HashSet<String> = HashSet::new();
    let mut order: Vec<(ObId, Part)> = Vec::new();
    for o in s.obs() {
        for p in x.parts(o) {
            if let Some(l) = x.label(o, p) {
                if is_name(l) && used.insert(l.to_string()) {
                    gen_name[o.idx()][p as usize] = Some(l.to_string());
                    order.push((o, p));
                }
            }
        }
    }
    let pointed_at = |o: ObId, p: Part| s.homs_in(o).iter().any(|&h| !x.incident(p, h).is_empty());
    for o in s.obs() {
        for p in x.parts(o) {
            if gen_name[o.idx()][p as usize].is_none() && !pointed_at(o, p) {
                let n = fresh(s.ob_name(o), p, &mut used);
                gen_name[o.idx()][p as usize] = Some(n);
                order.push((o, p));
            }
        }
    }
    // Shortest paths from the generators; cycles nobody enters get a generator of their own.
    let mut term: Vec<Vec<Option<Reach>>> = s.obs().map(|o| vec![None; x.n_parts(o) as usize]).collect();
    let mut queue: VecDeque<(ObId, Part)> = VecDeque::new();
    let mut next_gen = 0;
    loop {
        while next_gen < order.len() {
            let (o, p) = order[next_gen];
            term[o.idx()][p as usize] = Some((next_gen, Vec::new()));
            queue.push_back((o, p));
            next_gen += 1;
        }
        while let Some((o, p)) = queue.pop_front() {
            for &h in s.homs_out(o) {
                let (c, q) = (s.hom(h).codom, x.subpart(p, h));
                if q == catplan_core::UNDEF || term[c.idx()][q as usize].is_some() {
                    continue;
                }
                let (g, mut path) = term[o.idx()][p as usize].clone().expect("reached");
                path.push(h);
                term[c.idx()][q as usize] = Some((g, path));
                queue.push_back((c, q));
            }
        }
        let unreached = s.obs().find_map(|o| x.parts(o).find(|&p| term[o.idx()][p as usize].is_none()).map(|p| (o, p)));
        match unreached {
            Some((o, p)) => {
                let n = fresh(s.ob_name(o), p, &mut used);
                gen_name[o.idx()][p as usize] = Some(n);
                order.push((o, p));
            }
            None => break,
        }
    }
    // Attribute variables used more than once get names.
    let mut var_uses: HashMap<(AttrTypeId, u32), usize> = HashMap::new();
    for a in s.attrs() {
        for v in x.attr_column(a) {
            if let Value::Var(i) = v {
                *var_uses.entry((s.attr_codom(a), *i)).or_default() += 1;
            }
        }
    }
    let mut var_names: HashMap<(AttrTypeId, u32), String> = HashMap::new();
    // Fields, per generator.
    let mut fields: Vec<Vec<FieldEq>> = vec![Vec::new(); order.len()];
    let term_of = |o: ObId, p: Part| term[o.idx()][p as usize].clone().expect("every part is reached");
    for o in s.obs() {
        for p in x.parts(o) {
            let (g, path) = term_of(o, p);
            for &h in s.homs_out(o) {
                let (c, q) = (s.hom(h).codom, x.subpart(p, h));
                if q == catplan_core::UNDEF {
                    continue;
                }
                let (tg, tpath) = term_of(c, q);
                let mut here = path.clone();
                here.push(h);
                if tg == g && tpath == here {
                    continue;
                }
                let value = ast::Term::Path(path_term(&gen_ident(&order, &gen_name, tg), &names_of(x, &tpath)));
                fields[g].push(field(x, &here, None, value));
            }
            for &a in s.attrs_of(o) {
                let v = x.attr(p, a);
                let value = match v {
                    Value::Var(i) => {
                        let key = (s.attr_codom(a), *i);
                        if var_uses.get(&key).copied().unwrap_or(0) < 2 {
                            continue;
                        }
                        let k = var_names.len() + 1;
                        let name = var_names.entry(key).or_insert_with(|| format!("v{k}")).clone();
                        ast::Term::Var(ast::AttrVar { name: ident(&name), span: Span::default() })
                    }
                    Value::Str(t) => lit(LitValue::Str(t.to_string())),
                    Value::Int(i) => lit(LitValue::Int(*i)),
                    Value::Float(f) => lit(LitValue::Float(*f)),
                    Value::Bool(b) => lit(LitValue::Bool(*b)),
                };
                fields[g].push(field(x, &path, Some(s.attr(a).name.as_str()), value));
            }
        }
    }
    // One statement per run of generators of one type with the same fields.
    let _ = n_obs;
    let mut stmts: Vec<Stmt> = Vec::new();
    let printed = |f: &[FieldEq]| -> Vec<String> {
        f.iter()
            .map(|f| {
                format!(
                    "{:?}={}",
                    f.path.segments.iter().map(|i| &i.text).collect::<Vec<_>>(),
                    crate::print::print_term(&f.value)
                )
            })
            .collect()
    };
    for (gi, &(o, _)) in order.iter().enumerate() {
        let name = gen_ident(&order, &gen_name, gi);
        if let Some(Stmt::Gen(last)) = stmts.last_mut() {
            let last_fields = printed(&last.fields);
            if last.ty.text == s.ob_name(o) && last_fields == printed(&fields[gi]) {
                last.names.push(name);
                continue;
            }
        }
        stmts.push(Stmt::Gen(GenDecl {
            names: vec![name],
            ty: ident(s.ob_name(o)),
            fields: fields[gi].clone(),
            span: Span::default(),
        }));
    }
    Instance {
        name: ident(name),
        schema: Some(ident(schema)),
        body: Body { stmts, span: Span::default() },
        span: Span::default(),
    }
}

fn ident(text: &str) -> Ident {
    Ident { text: text.to_string(), span: Span::default() }
}

fn lit(value: LitValue) -> ast::Term {
    ast::Term::Lit(Literal { value, span: Span::default() })
}

fn gen_ident(order: &[(ObId, Part)], names: &[Vec<Option<String>>], g: usize) -> Ident {
    let (o, p) = order[g];
    ident(names[o.idx()][p as usize].as_deref().unwrap_or("_"))
}

fn names_of(x: &CSet, path: &[HomId]) -> Vec<String> {
    path.iter().map(|&h| x.schema().hom(h).name.clone()).collect()
}

fn path_term(start: &Ident, homs: &[String]) -> PathTerm {
    PathTerm {
        start: PathStart::Gen(start.clone()),
        homs: homs.iter().map(|h| ident(h)).collect(),
        span: Span::default(),
    }
}

/// The field `path[.attr] = value` of a generator.
fn field(x: &CSet, path: &[HomId], attr: Option<&str>, value: ast::Term) -> FieldEq {
    let mut segments: Vec<Ident> = names_of(x, path).iter().map(|n| ident(n)).collect();
    if let Some(a) = attr {
        segments.push(ident(a));
    }
    FieldEq { path: ast::Path { segments, span: Span::default() }, value, span: Span::default() }
}

/// Whether `s` can be written as a generator's name.
fn is_name(s: &str) -> bool {
    let mut chars = s.chars();
    let ok_start = chars.next().is_some_and(|c| c.is_alphabetic() || c == '_');
    ok_start && chars.all(|c| c.is_alphanumeric() || c == '_') && !RESERVED.contains(&s)
}

/// A new generator name for part `p` of an object type: `thing3`, `inon1`, ...
fn fresh(ob: &str, p: Part, used: &mut HashSet<String>) -> String {
    let base: String = ob.chars().filter(|c| c.is_alphanumeric() || *c == '_').collect::<String>().to_lowercase();
    let base = if is_name(&base) { base } else { format!("x{base}") };
    let mut name = format!("{base}{}", p + 1);
    let mut k = 2;
    while used.contains(&name) || !is_name(&name) {
        name = format!("{base}{}_{k}", p + 1);
        k += 1;
    }
    used.insert(name.clone());
    name
}
