//! A module: everything a `.cat` file and the files it imports declare, elaborated into
//! `catplan-core` values and looked up by name. Also the loader, which follows `import`s
//! relative to the importing file and refuses cycles.

use super::context::{quoted_list, Cx};
use super::{derived, instance, problem, rule, schema};
use crate::ast::{self, Item};
use crate::diagnostic::{codes, Diagnostic};
use crate::span::{FileId, SourceMap, Span};
use crate::suggest::did_you_mean;
use catplan_core::{CSet, Morphism, ObId, Part, Rule, Schema};
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The four kinds of named item.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum ItemKind {
    /// `schema`
    Schema,
    /// `instance`
    Instance,
    /// `rule`
    Rule,
    /// `problem`
    Problem,
}

impl ItemKind {
    /// The keyword that declares it.
    pub fn keyword(self) -> &'static str {
        match self {
            ItemKind::Schema => "schema",
            ItemKind::Instance => "instance",
            ItemKind::Rule => "rule",
            ItemKind::Problem => "problem",
        }
    }
}

/// A named item that elaborated without errors, and where it was declared.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ItemInfo {
    /// What it is.
    pub kind: ItemKind,
    /// Its name.
    pub name: String,
    /// Where its name was written (the file tells which file declared it).
    pub span: Span,
}

/// A schema: the ontology states are typed by.
#[derive(Clone, Debug)]
pub struct SchemaDef {
    /// Its name.
    pub name: String,
    /// The schemas it extends, by name.
    pub extends: Vec<String>,
    /// The schema.
    pub schema: Arc<Schema>,
    /// Its derived relations (`derived R { ... }`, its own and those of the schemas it
    /// extends), stratified.
    pub derived: Arc<catplan_core::DerivedRelations>,
    /// Where its name was written.
    pub span: Span,
}

/// An instance: a C-set given by a presentation; its generators' parts carry their names.
#[derive(Clone, Debug)]
pub struct InstanceDef {
    /// Its name.
    pub name: String,
    /// Its schema's name.
    pub schema: String,
    /// The C-set; each generator's part is labelled with the generator's name.
    pub cset: CSet,
    /// The generators: name, object type and part (two generators equated share a part).
    pub generators: Vec<(String, ObId, Part)>,
    /// Where its name was written.
    pub span: Span,
}

/// A rule: a DPO rule `I <- K -> O` with its conditions, and the names of its generators.
///
/// The parts of `rule.lhs` (I), `rule.glue` (K), `rule.rhs` (O) and of each NAC pattern that
/// come from generators are labelled with the generators' names.
#[derive(Clone, Debug)]
pub struct RuleDef {
    /// Its name.
    pub name: String,
    /// Its schema's name.
    pub schema: String,
    /// The rule, ready to match and apply.
    pub rule: Rule,
    /// The generators of `keep`, in order.
    pub keep: Vec<String>,
    /// The generators of `delete`, in order.
    pub delete: Vec<String>,
    /// The generators of `add`, in order.
    pub add: Vec<String>,
    /// The generators of each `forbid` block, in order.
    pub forbid: Vec<Vec<String>>,
    /// Per object type, per part of `rule.lhs`: a term that names it (`loaf`, `loaf.loaf_is`).
    pub lhs_terms: Vec<Vec<String>>,
    /// For each NAC of `rule.nacs`, in order, where its `forbid` block was written. A block
    /// may give several NACs: the pattern as written, where the generators it declares are new
    /// elements, and one per way the elements it only implies may coincide with matched ones
    /// (so `forbid { x : On { below = to } }` catches whatever lies on `to`).
    pub nac_spans: Vec<Span>,
    /// Where each `where` guard (in order) was written.
    pub guard_spans: Vec<Span>,
    /// Where its `cost` expression was written, if the cost reads the match (`cost ?d`).
    pub cost_span: Option<Span>,
    /// Where its name was written.
    pub span: Span,
}

impl RuleDef {
    /// The precondition's generators in the order a plan step names them: kept, then deleted;
    /// of generators an equation makes one element, the first (whose name the part carries).
    pub fn generator_order(&self) -> Vec<String> {
        self.keep.iter().chain(&self.delete).filter(|n| self.rule.lhs().find_label(n).is_some()).cloned().collect()
    }

    /// Each precondition generator (kept, then deleted) with the name of the element `m` matched
    /// it to, `names` being the state's element names ([`crate::element_names`]).
    pub fn bindings(&self, names: &[Vec<String>], m: &catplan_core::Match) -> Vec<(String, String)> {
        self.generator_order()
            .into_iter()
            .filter_map(|g| {
                let (o, p) = self.rule.lhs().find_label(&g)?;
                let img = m.at(o, p);
                Some((g, names[o.idx()][img as usize].clone()))
            })
            .collect()
    }
}

/// A pin: the pattern part `(ob, part)` must be the initial element labelled with the string.
pub type Pin = (ObId, Part, String);

/// A pattern of a problem (goal, avoid, forbid) with its pins to initial elements.
///
/// Each `@label` of the text is a generator of the pattern (named `@label`, of the labelled
/// element's type) and a pin of its part.
#[derive(Clone, Debug)]
pub struct Pattern {
    /// The pattern, elaborated; generator parts are labelled with their names.
    pub cset: CSet,
    /// The pinned parts.
    pub pins: Vec<Pin>,
}

/// A `forbid` block of a problem: the goal extended by a forbidden pattern.
#[derive(Clone, Debug)]
pub struct ForbidDecl {
    /// The goal presentation plus the block's, elaborated (`F`).
    pub pattern: Pattern,
    /// How the goal pattern sits inside it, `G -> F`.
    pub map: Morphism,
}

/// A problem, as plain data: names of the items it uses, and its patterns.
#[derive(Clone, Debug)]
pub struct ProblemDecl {
    /// Its name.
    pub name: String,
    /// Its schema's name.
    pub schema: String,
    /// The initial instance's name.
    pub init: String,
    /// The rules' names, in order.
    pub rules: Vec<String>,
    /// Whether the problem says `named`: every label of the initial state then identifies its
    /// element, so states with the same facts about differently named elements are different
    /// (PDDL's objects; [`catplan_plan::Problem::named_elements`]). Otherwise only the goal's
    /// pins tell states apart.
    pub named: bool,
    /// The goal pattern and its pins.
    pub goal: Pattern,
    /// The `forbid` blocks: patterns the final state must not contain alongside the goal (a
    /// block may give several, one per way the elements it only implies may coincide with the
    /// goal's, as for the NACs of a rule).
    pub forbid: Vec<ForbidDecl>,
    /// The `avoid` blocks: patterns the states along a plan must not contain.
    pub avoid: Vec<Pattern>,
    /// The `where` conditions on the values the goal pattern binds (`?e >= 1`).
    pub guards: Vec<catplan_core::Expr>,
    /// Where its name was written.
    pub span: Span,
}

/// Everything a file and its imports declare, elaborated; look items up by name.
#[derive(Clone, Debug, Default)]
pub struct Module {
    /// The schemas.
    pub schemas: Vec<SchemaDef>,
    /// The instances.
    pub instances: Vec<InstanceDef>,
    /// The rules.
    pub rules: Vec<RuleDef>,
    /// The problems.
    pub problems: Vec<ProblemDecl>,
    /// Every item that elaborated, in source order (imported files first).
    pub items: Vec<ItemInfo>,
}

impl Module {
    /// The schema named `name`.
    pub fn schema(&self, name: &str) -> Option<&SchemaDef> {
        self.schemas.iter().find(|s| s.name == name)
    }
    /// The instance named `name`.
    pub fn instance(&self, name: &str) -> Option<&InstanceDef> {
        self.instances.iter().find(|s| s.name == name)
    }
    /// The rule named `name`.
    pub fn rule(&self, name: &str) -> Option<&RuleDef> {
        self.rules.iter().find(|s| s.name == name)
    }
    /// The problem named `name`.
    pub fn problem(&self, name: &str) -> Option<&ProblemDecl> {
        self.problems.iter().find(|s| s.name == name)
    }
    /// The item named `name`, of any kind.
    pub fn item(&self, name: &str) -> Option<&ItemInfo> {
        self.items.iter().find(|i| i.name == name)
    }
    /// The names of the items of one kind, in source order.
    pub fn names(&self, kind: ItemKind) -> Vec<&str> {
        self.items.iter().filter(|i| i.kind == kind).map(|i| i.name.as_str()).collect()
    }
}

/// A loaded file: its sources (the file and everything it imports), the module and every
/// diagnostic (parse and elaboration, of all files), sorted by file and position.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The text of every file read.
    pub sources: SourceMap,
    /// The file that was loaded.
    pub root: FileId,
    /// What it declares.
    pub module: Module,
    /// Everything reported.
    pub diagnostics: Vec<Diagnostic>,
}

/// Reads, parses and elaborates the file at `path` and everything it imports.
///
/// # Errors
/// Only when `path` itself cannot be read; every other problem is a diagnostic (a file that
/// is not UTF-8 is one, at its first bad byte, and nothing else of it is checked).
pub fn load(path: impl AsRef<Path>) -> std::io::Result<Loaded> {
    let path = path.as_ref();
    let bytes = std::fs::read(path)?;
    let mut sources = SourceMap::new();
    let (root, bad) = crate::text::add_bytes(&mut sources, path.to_string_lossy(), bytes);
    if let Some(d) = bad {
        return Ok(Loaded { sources, root, module: Module::default(), diagnostics: vec![d] });
    }
    Ok(load_added(sources, root))
}

/// Parses and elaborates `text` as the file `name` (imports are resolved relative to it).
pub fn load_source(name: impl Into<String>, text: impl Into<String>) -> Loaded {
    let mut sources = SourceMap::new();
    let root = sources.add(name, text.into());
    load_added(sources, root)
}

/// Parses and elaborates the file `root` of `sources`.
fn load_added(mut sources: SourceMap, root: FileId) -> Loaded {
    let text = sources.get(root).map(|f| f.text().to_string()).unwrap_or_default();
    let (ast, mut diagnostics) = crate::parse(root, &text);
    let (module, more) = elaborate_file(&mut sources, root, &ast);
    diagnostics.extend(more);
    sort(&mut diagnostics);
    Loaded { sources, root, module, diagnostics }
}

/// Elaborates a parsed file: reads, parses and elaborates its imports (relative to the file's
/// name in `sources`; each file once, cycles refused), then every item.
///
/// Returns the module and the diagnostics of elaboration and of the imported files' parsing
/// (the caller has the root file's parse diagnostics already).
pub fn elaborate_file(sources: &mut SourceMap, file: FileId, ast: &ast::File) -> (Module, Vec<Diagnostic>) {
    let mut loader = Loader { sources, files: Vec::new(), stack: Vec::new(), done: HashSet::new(), diags: Vec::new() };
    let root_path = loader.sources.get(file).map(|f| PathBuf::from(f.name()));
    loader.visit(file, ast.clone(), root_path);
    let Loader { sources, files, diags: mut diagnostics, .. } = loader;
    let mut cx = Cx::new(sources);
    let module = elaborate_items(&mut cx, &files);
    diagnostics.extend(cx.diags);
    sort(&mut diagnostics);
    (module, diagnostics)
}

fn sort(diagnostics: &mut [Diagnostic]) {
    diagnostics.sort_by_key(|d| (d.primary.span.file.0, d.primary.span.start));
}

/// Follows imports depth first, collecting files in dependency order.
struct Loader<'a> {
    sources: &'a mut SourceMap,
    /// Parsed files, each after the files it imports.
    files: Vec<(FileId, ast::File)>,
    /// The files being visited (for cycles), by canonical path.
    stack: Vec<PathBuf>,
    /// Files already visited, by canonical path.
    done: HashSet<PathBuf>,
    diags: Vec<Diagnostic>,
}

impl Loader<'_> {
    fn visit(&mut self, file: FileId, ast: ast::File, path: Option<PathBuf>) {
        let canonical = path.as_ref().and_then(|p| std::fs::canonicalize(p).ok());
        if let Some(c) = &canonical {
            self.done.insert(c.clone());
            self.stack.push(c.clone());
        }
        let dir = path.as_ref().and_then(|p| p.parent().map(Path::to_path_buf)).unwrap_or_default();
        for item in &ast.items {
            if let Item::Import(import) = item {
                self.import(import, &dir);
            }
        }
        if canonical.is_some() {
            self.stack.pop();
        }
        self.files.push((file, ast));
    }

    fn import(&mut self, import: &ast::Import, dir: &Path) {
        let target = normalize(&dir.join(&import.path.value));
        let canonical = match std::fs::canonicalize(&target) {
            Ok(c) => c,
            Err(e) => {
                let d = unreadable(import, &e)
                    .with_note(format!("imports are resolved relative to the importing file: {}", target.display()));
                self.diags.push(d);
                return;
            }
        };
        if let Some(at) = self.stack.iter().position(|p| *p == canonical) {
            let mut chain: Vec<String> = self.stack[at..].iter().map(|p| file_name(p)).collect();
            chain.push(file_name(&canonical));
            let d = Diagnostic::error(
                codes::IMPORT_CYCLE,
                format!("import cycle: {}", chain.join(" imports ")),
                import.span,
                "this import closes the cycle",
            )
            .with_help("move what both files need into a third file that both import");
            self.diags.push(d);
            return;
        }
        if self.done.contains(&canonical) {
            return;
        }
        let bytes = match std::fs::read(&canonical) {
            Ok(b) => b,
            Err(e) => {
                self.diags.push(unreadable(import, &e));
                return;
            }
        };
        let (id, bad) = crate::text::add_bytes(self.sources, target.to_string_lossy(), bytes);
        if let Some(d) = bad {
            self.diags.push(d.with_secondary(import.path.span, "imported here"));
            return;
        }
        let text = self.sources.get(id).map(|f| f.text().to_string()).unwrap_or_default();
        let (ast, diags) = crate::parse(id, &text);
        self.diags.extend(diags);
        self.visit(id, ast, Some(target));
    }
}

/// `a/b/../c` as `a/c`, without touching the file system (for the names in messages).
fn normalize(p: &Path) -> PathBuf {
    use std::path::Component;
    let mut out: Vec<Component> = Vec::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(out.last(), Some(Component::Normal(_))) => {
                out.pop();
            }
            c => out.push(c),
        }
    }
    if out.is_empty() {
        PathBuf::from(".")
    } else {
        out.iter().collect()
    }
}

/// The error for an imported file that cannot be read.
fn unreadable(import: &ast::Import, e: &std::io::Error) -> Diagnostic {
    Diagnostic::error(
        codes::IMPORT_UNREADABLE,
        format!("cannot read `{}`: {}", import.path.value, io_reason(e)),
        import.path.span,
        "imported here",
    )
}

fn io_reason(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "no such file".into(),
        std::io::ErrorKind::PermissionDenied => "permission denied".into(),
        _ => {
            let s = e.to_string();
            s.split(" (os error").next().unwrap_or(&s).to_lowercase()
        }
    }
}

fn file_name(p: &Path) -> String {
    p.file_name().map_or_else(|| p.display().to_string(), |n| n.to_string_lossy().into_owned())
}

/// The items of all files by name, for resolving references in any order.
pub(crate) struct Items<'a> {
    /// Each named item's kind and AST, in source order (imports first), first declaration only.
    pub by_name: HashMap<&'a str, (ItemKind, &'a Item)>,
    /// Names declared but not elaborated (already reported): references to them stay quiet.
    pub failed: HashSet<String>,
    /// Schemas with declarations that did not parse: unknown names over them stay quiet.
    pub incomplete: HashSet<String>,
}

impl<'a> Items<'a> {
    /// The kind of the item named `name`, if any.
    pub fn kind(&self, name: &str) -> Option<ItemKind> {
        self.by_name.get(name).map(|(k, _)| *k)
    }

    /// Every declared name of one kind, for "did you mean".
    pub fn names_of(&self, kind: ItemKind) -> Vec<&'a str> {
        let mut v: Vec<&str> = self.by_name.iter().filter(|(_, (k, _))| *k == kind).map(|(n, _)| *n).collect();
        v.sort_unstable();
        v
    }

    /// Reports a reference to an item of kind `want` named by `name` that is not one, unless
    /// it names an item that failed. `code` is the "unknown" code for that kind.
    pub fn report_unknown(&self, cx: &mut Cx<'_>, name: &ast::Ident, want: ItemKind, code: &'static str) {
        if self.failed.contains(&name.text) {
            return;
        }
        let w = want.keyword();
        let d = match self.kind(&name.text) {
            Some(k) => Diagnostic::error(
                code,
                format!(
                    "`{}` is {} {}, not {} {w}",
                    name.text,
                    super::context::article(k.keyword()),
                    k.keyword(),
                    super::context::article(w)
                ),
                name.span,
                format!("not {} {w}", super::context::article(w)),
            ),
            None => {
                let d = Diagnostic::error(
                    code,
                    format!("unknown {w} `{}`", name.text),
                    name.span,
                    format!("no {w} of this name"),
                );
                let names = self.names_of(want);
                match did_you_mean(&name.text, &names) {
                    Some(s) => d.with_help(format!("did you mean `{s}`?")),
                    None if names.is_empty() => d.with_note(format!("no {w} is declared here or in an imported file")),
                    None => d.with_note(format!("the {w}s here are {}", quoted_list(&names))),
                }
            }
        };
        cx.report(d);
    }
}

/// Elaborates the items of `files` (in dependency order): schemas, then instances, rules and
/// problems, so that items may refer to one another in any order.
fn elaborate_items(cx: &mut Cx<'_>, files: &[(FileId, ast::File)]) -> Module {
    let all: Vec<&Item> = files.iter().flat_map(|(_, f)| f.items.iter()).collect();
    let mut items = Items { by_name: HashMap::new(), failed: HashSet::new(), incomplete: HashSet::new() };
    let mut order: HashMap<String, usize> = HashMap::new();
    let mut unique: Vec<&Item> = Vec::new();
    for item in &all {
        let (Some(name), Some(kind)) = (item.name(), kind_of(item)) else { continue };
        if let Some((k, first)) = items.by_name.get(name.text.as_str()) {
            let first_span = first.name().map_or(first.span(), |n| n.span);
            let d = Diagnostic::error(
                codes::DUPLICATE_ITEM,
                format!("`{}` is declared twice", name.text),
                name.span,
                format!("a second {}", kind.keyword()),
            )
            .with_secondary(
                first_span,
                format!("first declared here, as {} {}", super::context::article(k.keyword()), k.keyword()),
            )
            .with_help("schemas, instances, rules and problems share one namespace; rename one of them");
            cx.report(d);
            continue;
        }
        order.insert(name.text.clone(), order.len());
        items.by_name.insert(name.text.as_str(), (kind, item));
        unique.push(item);
    }
    let mut module = Module::default();
    schema::elaborate_all(cx, &mut items, &unique, &mut module);
    derived::elaborate_all(cx, &items, &unique, &mut module);
    for item in &unique {
        if let Item::Instance(i) = item {
            match instance::elaborate(cx, &items, &module, i) {
                Some(def) => module.instances.push(def),
                None => {
                    items.failed.insert(i.name.text.clone());
                }
            }
        }
    }
    let problems: Vec<&ast::Problem> =
        unique.iter().filter_map(|i| if let Item::Problem(p) = i { Some(p) } else { None }).collect();
    for item in &unique {
        if let Item::Rule(r) = item {
            match rule::elaborate(cx, &items, &module, r, &problems) {
                Some(def) if !derived::rule_writes_derived(cx, &module, &def) => module.rules.push(def),
                Some(_) => {
                    items.failed.insert(r.name.text.clone());
                }
                None => {
                    items.failed.insert(r.name.text.clone());
                }
            }
        }
    }
    for p in &problems {
        match problem::elaborate(cx, &items, &module, p) {
            Some(def) => module.problems.push(def),
            None => {
                items.failed.insert(p.name.text.clone());
            }
        }
    }
    let mut infos: Vec<ItemInfo> = Vec::new();
    infos.extend(module.schemas.iter().map(|s| ItemInfo {
        kind: ItemKind::Schema,
        name: s.name.clone(),
        span: s.span,
    }));
    infos.extend(module.instances.iter().map(|s| ItemInfo {
        kind: ItemKind::Instance,
        name: s.name.clone(),
        span: s.span,
    }));
    infos.extend(module.rules.iter().map(|s| ItemInfo { kind: ItemKind::Rule, name: s.name.clone(), span: s.span }));
    infos.extend(module.problems.iter().map(|s| ItemInfo {
        kind: ItemKind::Problem,
        name: s.name.clone(),
        span: s.span,
    }));
    infos.sort_by_key(|i| order.get(&i.name).copied().unwrap_or(usize::MAX));
    module.items = infos;
    module
}

fn kind_of(item: &Item) -> Option<ItemKind> {
    match item {
        Item::Schema(_) => Some(ItemKind::Schema),
        Item::Instance(_) => Some(ItemKind::Instance),
        Item::Rule(_) => Some(ItemKind::Rule),
        Item::Problem(_) => Some(ItemKind::Problem),
        Item::Import(_) | Item::Error(_) => None,
    }
}

/// Resolves the schema annotation of an instance, rule or problem (`: Kitchen`), reporting
/// an unknown one. `None` when missing (the parser reported it) or unknown.
pub(crate) fn schema_ref<'m>(
    cx: &mut Cx<'_>,
    items: &Items<'_>,
    module: &'m Module,
    name: Option<&ast::Ident>,
) -> Option<&'m SchemaDef> {
    let name = name?;
    match module.schema(&name.text) {
        Some(s) => Some(s),
        None => {
            items.report_unknown(cx, name, ItemKind::Schema, codes::UNKNOWN_SCHEMA);
            None
        }
    }
}
