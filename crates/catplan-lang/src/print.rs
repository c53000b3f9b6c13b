//! The pretty-printer: an AST back to canonical `.cat` text.
//!
//! Canonical means: two-space indentation, one declaration, statement or clause a line, a
//! blank line between items, and parentheses in expressions only where precedence needs them.
//! Parsing the output gives back the same AST up to spans, so `print(parse(print(ast)))` is
//! `print(ast)`. Comments are not kept. `Error` nodes print as `# <error>` comment lines.

use crate::ast::*;
use std::fmt::Write;

/// Returns the file as canonical `.cat` text.
pub fn print(file: &File) -> String {
    let mut p = Printer::default();
    for (i, item) in file.items.iter().enumerate() {
        if i > 0 {
            p.out.push('\n');
        }
        p.item(item);
    }
    p.out
}

/// Returns an expression as text, with parentheses only where needed.
pub fn print_expr(expr: &Expr) -> String {
    let mut out = String::new();
    write_expr(&mut out, expr, 0);
    out
}

/// Returns a term as text.
pub fn print_term(term: &Term) -> String {
    match term {
        Term::Path(p) => path_term(p),
        Term::Var(v) => format!("?{}", v.name.text),
        Term::Lit(l) => literal(&l.value),
        Term::Error(_) => "<error>".to_string(),
    }
}

#[derive(Default)]
struct Printer {
    out: String,
    indent: usize,
}

impl Printer {
    fn line(&mut self, text: &str) {
        for _ in 0..self.indent {
            self.out.push_str("  ");
        }
        self.out.push_str(text);
        self.out.push('\n');
    }

    /// Prints `head {`, the contents at one more level of indentation, then `}`.
    fn braced(&mut self, head: &str, contents: impl FnOnce(&mut Printer)) {
        self.line(&format!("{head} {{"));
        self.indent += 1;
        contents(self);
        self.indent -= 1;
        self.line("}");
    }

    fn item(&mut self, item: &Item) {
        match item {
            Item::Import(i) => self.line(&format!("import {}", string(&i.path.value))),
            Item::Schema(s) => self.schema(s),
            Item::Instance(i) => {
                let head = format!("instance {}{}", i.name.text, annotation(&i.schema));
                self.braced(&head, |p| p.stmts(&i.body));
            }
            Item::Rule(r) => {
                let head = format!("rule {}{}", r.name.text, annotation(&r.schema));
                self.braced(&head, |p| r.clauses.iter().for_each(|c| p.rule_clause(c)));
            }
            Item::Problem(pr) => {
                let head = format!("problem {}{}", pr.name.text, annotation(&pr.schema));
                self.braced(&head, |p| pr.clauses.iter().for_each(|c| p.problem_clause(c)));
            }
            Item::Error(_) => self.line("# <error>"),
        }
    }

    fn schema(&mut self, s: &Schema) {
        let mut head = format!("schema {}", s.name.text);
        if !s.extends.is_empty() {
            let _ = write!(head, " extends {}", names(&s.extends));
        }
        self.braced(&head, |p| {
            for d in &s.decls {
                match d {
                    SchemaDecl::Derived(dd) => {
                        let head = format!("derived {}", dd.relation.text);
                        p.braced(&head, |p| dd.clauses.iter().for_each(|c| p.rule_clause(c)));
                    }
                    other => p.line(&schema_decl(other)),
                }
            }
        });
    }

    fn stmts(&mut self, body: &Body) {
        for stmt in &body.stmts {
            self.line(&stmt_text(stmt));
        }
    }

    fn block(&mut self, block: &Block) {
        if block.body.stmts.is_empty() {
            self.line(&format!("{} {{ }}", block.kind.keyword()));
            return;
        }
        self.braced(block.kind.keyword(), |p| p.stmts(&block.body));
    }

    fn rule_clause(&mut self, clause: &RuleClause) {
        match clause {
            RuleClause::Block(b) => self.block(b),
            RuleClause::Where(w) => self.line(&format!("where {}", print_expr(&w.expr))),
            RuleClause::Set(s) => self.line(&format!("set {} = {}", path_term(&s.target), print_expr(&s.value))),
            RuleClause::Nonmonic(n) => self.line(&format!("nonmonic {}", names(&n.names))),
            RuleClause::Cost(c) => self.line(&format!("cost {}", print_expr(&c.value))),
            RuleClause::Forall(f) => self.braced("forall", |p| f.clauses.iter().for_each(|c| p.rule_clause(c))),
            RuleClause::Error(_) => self.line("# <error>"),
        }
    }

    fn problem_clause(&mut self, clause: &ProblemClause) {
        match clause {
            ProblemClause::Init(i) => self.line(&format!("init {}", i.instance.text)),
            ProblemClause::Rules(r) => self.line(&format!("rules {}", names(&r.names))),
            ProblemClause::Block(b) => self.block(b),
            ProblemClause::Named(_) => self.line("named"),
            ProblemClause::Where(w) => self.line(&format!("where {}", print_expr(&w.expr))),
            ProblemClause::Error(_) => self.line("# <error>"),
        }
    }
}

fn annotation(schema: &Option<Ident>) -> String {
    schema.as_ref().map_or(String::new(), |s| format!(" : {}", s.text))
}

fn names(idents: &[Ident]) -> String {
    let texts: Vec<&str> = idents.iter().map(|i| i.text.as_str()).collect();
    texts.join(", ")
}

fn path(p: &Path) -> String {
    let texts: Vec<&str> = p.segments.iter().map(|i| i.text.as_str()).collect();
    texts.join(".")
}

fn schema_decl(decl: &SchemaDecl) -> String {
    match decl {
        SchemaDecl::Ob(o) => format!("ob {}", names(&o.names)),
        SchemaDecl::Hom(h) => format!("hom {} : {} -> {}", names(&h.names), h.dom.text, h.codom.text),
        SchemaDecl::AttrType(a) => format!("attrtype {} = {}", a.name.text, a.prim.name()),
        SchemaDecl::Attr(a) => format!("attr {} : {} -> {}", names(&a.names), a.dom.text, a.codom.text),
        SchemaDecl::Eq(e) => {
            let domain = e.domain.as_ref().map_or(String::new(), |d| format!(" {}:", d.text));
            format!("eq {}:{domain} {} = {}", e.name.text, path(&e.lhs), path(&e.rhs))
        }
        SchemaDecl::Unique(u) => format!("unique {}({})", u.ob.text, names(&u.legs)),
        SchemaDecl::Derived(d) => format!("derived {} {{ ... }}", d.relation.text),
        SchemaDecl::Error(_) => "# <error>".to_string(),
    }
}

fn stmt_text(stmt: &Stmt) -> String {
    match stmt {
        Stmt::Gen(g) => {
            let mut text = format!("{} : {}", names(&g.names), g.ty.text);
            if !g.fields.is_empty() {
                let fields: Vec<String> =
                    g.fields.iter().map(|f| format!("{} = {}", path(&f.path), print_term(&f.value))).collect();
                let _ = write!(text, " {{ {} }}", fields.join(", "));
            }
            text
        }
        Stmt::Eq(e) => format!("{} = {}", print_term(&e.lhs), print_term(&e.rhs)),
        Stmt::Error(_) => "# <error>".to_string(),
    }
}

fn path_term(p: &PathTerm) -> String {
    let mut text = match &p.start {
        PathStart::Gen(g) => g.text.clone(),
        PathStart::Label(l) => format!("@{}", l.text),
    };
    for hom in &p.homs {
        text.push('.');
        text.push_str(&hom.text);
    }
    text
}

/// Returns a literal as it would be written; floats always show a `.` or an exponent.
fn literal(value: &LitValue) -> String {
    match value {
        LitValue::Str(s) => string(s),
        LitValue::Int(n) => n.to_string(),
        LitValue::Float(x) => format!("{x:?}"),
        LitValue::Bool(b) => b.to_string(),
    }
}

/// Returns `s` as a string literal with the language's escapes.
fn string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            '\0' => out.push_str("\\0"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{{{:x}}}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// Binding strengths on a doubled scale, so that `not` fits between `and` and comparisons.
const NOT: u8 = 5;
const UNARY: u8 = 12;
const ATOM: u8 = 14;

/// Returns the binding strength of a binary operator on the doubled scale.
fn strength(op: BinaryOp) -> u8 {
    op.precedence() * 2
}

/// Writes `expr`, parenthesised if it binds less tightly than `min`.
fn write_expr(out: &mut String, expr: &Expr, min: u8) {
    let parens = expr_strength(expr) < min;
    if parens {
        out.push('(');
    }
    match expr {
        Expr::Var(v) => {
            let _ = write!(out, "?{}", v.name.text);
        }
        Expr::Lit(l) => out.push_str(&literal(&l.value)),
        Expr::Path(p) => out.push_str(&path_term(p)),
        Expr::Unary(u) => write_unary(out, u),
        Expr::Binary(b) => write_binary(out, b),
        Expr::Error(_) => out.push_str("<error>"),
    }
    if parens {
        out.push(')');
    }
}

fn write_unary(out: &mut String, u: &UnaryExpr) {
    match u.op {
        UnaryOp::Neg => {
            out.push('-');
            write_expr(out, &u.operand, UNARY);
        }
        UnaryOp::Not => {
            out.push_str("not ");
            write_expr(out, &u.operand, NOT);
        }
    }
}

fn write_binary(out: &mut String, b: &BinaryExpr) {
    let s = strength(b.op);
    // Left-associative; comparisons do not chain, so both their sides need a tighter operator.
    let lhs_min = if b.op.is_comparison() { s + 1 } else { s };
    write_expr(out, &b.lhs, lhs_min);
    let _ = write!(out, " {} ", b.op.symbol());
    write_expr(out, &b.rhs, s + 1);
}

/// Returns how tightly an expression binds.
fn expr_strength(expr: &Expr) -> u8 {
    match expr {
        Expr::Binary(b) => strength(b.op),
        Expr::Unary(UnaryExpr { op: UnaryOp::Not, .. }) => NOT,
        Expr::Unary(_) => UNARY,
        // A negative number reads like a unary minus.
        Expr::Lit(Literal { value: LitValue::Int(n), .. }) if *n < 0 => UNARY,
        Expr::Lit(Literal { value: LitValue::Float(x), .. }) if x.is_sign_negative() => UNARY,
        _ => ATOM,
    }
}
