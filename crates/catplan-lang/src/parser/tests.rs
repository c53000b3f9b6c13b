//! Unit tests of the parser: the shape of the AST, and recovery from mistakes.

use crate::ast::*;
use crate::diagnostic::codes;
use crate::span::FileId;

fn parse_ok(src: &str) -> File {
    let (file, diags) = crate::parse(FileId(0), src);
    assert!(diags.is_empty(), "unexpected diagnostics: {diags:#?}");
    file
}

fn codes_of(src: &str) -> Vec<&'static str> {
    crate::parse(FileId(0), src).1.into_iter().map(|d| d.code).collect()
}

fn texts(idents: &[Ident]) -> Vec<&str> {
    idents.iter().map(|i| i.text.as_str()).collect()
}

fn only<T: Clone>(items: &[T]) -> T {
    assert_eq!(items.len(), 1);
    items[0].clone()
}

fn schema(src: &str) -> Schema {
    match only(&parse_ok(src).items) {
        Item::Schema(s) => s,
        other => panic!("not a schema: {other:?}"),
    }
}

fn rule(src: &str) -> Rule {
    match only(&parse_ok(src).items) {
        Item::Rule(r) => r,
        other => panic!("not a rule: {other:?}"),
    }
}

fn where_expr(src: &str) -> String {
    let r = rule(&format!("rule r {{ where {src} }}"));
    let printed = crate::print::print_expr(r.guards().next().unwrap());
    printed
}

#[test]
fn schema_declarations() {
    let s = schema(
        "schema S extends A, B {\n ob X, Y\n hom f, g : X -> Y\n attrtype N = Int\n attr n : X -> N\n \
         eq E: f.h = g\n eq F: X: f = g\n unique X(f, g)\n}",
    );
    assert_eq!(s.name.text, "S");
    assert_eq!(texts(&s.extends), ["A", "B"]);
    assert_eq!(s.decls.len(), 7);
    let SchemaDecl::Hom(h) = &s.decls[1] else { panic!() };
    assert_eq!((texts(&h.names), h.dom.text.as_str(), h.codom.text.as_str()), (vec!["f", "g"], "X", "Y"));
    let SchemaDecl::AttrType(a) = &s.decls[2] else { panic!() };
    assert_eq!(a.prim, PrimType::Int);
    let SchemaDecl::Eq(e) = &s.decls[4] else { panic!() };
    assert_eq!((e.domain.is_none(), texts(&e.lhs.segments), texts(&e.rhs.segments)), (true, vec!["f", "h"], vec!["g"]));
    let SchemaDecl::Eq(e) = &s.decls[5] else { panic!() };
    assert_eq!(e.domain.as_ref().unwrap().text, "X");
    let SchemaDecl::Unique(u) = &s.decls[6] else { panic!() };
    assert_eq!((u.ob.text.as_str(), texts(&u.legs)), ("X", vec!["f", "g"]));
}

#[test]
fn spans_point_at_names() {
    let src = "schema Kitchen {\n  ob Thing\n}";
    let s = schema(src);
    assert_eq!(&src[s.name.span.range()], "Kitchen");
    let SchemaDecl::Ob(o) = &s.decls[0] else { panic!() };
    assert_eq!(&src[o.span.range()], "ob Thing");
    assert_eq!(&src[s.span.range()], src);
}

#[test]
fn instance_statements() {
    let src = "instance i : S {\n a, b : X { f = c, g.n = \"s\" }\n a.f.n = 3; b.w = ?v\n c = @lab.f\n x.k = -2.5\n y.t = true\n}";
    let Item::Instance(i) = only(&parse_ok(src).items) else { panic!() };
    assert_eq!(i.schema.unwrap().text, "S");
    assert_eq!(i.body.stmts.len(), 6);
    let Stmt::Gen(g) = &i.body.stmts[0] else { panic!() };
    assert_eq!(texts(&g.names), ["a", "b"]);
    assert_eq!(g.fields.len(), 2);
    assert_eq!(texts(&g.fields[1].path.segments), ["g", "n"]);
    assert!(matches!(&g.fields[1].value, Term::Lit(Literal { value: LitValue::Str(s), .. }) if s == "s"));
    let Stmt::Eq(e) = &i.body.stmts[2] else { panic!() };
    assert!(matches!(&e.rhs, Term::Var(v) if v.name.text == "v"));
    let Stmt::Eq(e) = &i.body.stmts[3] else { panic!() };
    let Term::Path(p) = &e.rhs else { panic!() };
    assert!(matches!(&p.start, PathStart::Label(l) if l.text == "lab"));
    assert_eq!(texts(&p.homs), ["f"]);
    let Stmt::Eq(e) = &i.body.stmts[4] else { panic!() };
    assert!(matches!(e.rhs, Term::Lit(Literal { value: LitValue::Float(x), .. }) if x == -2.5));
    let Stmt::Eq(e) = &i.body.stmts[5] else { panic!() };
    assert!(matches!(e.rhs, Term::Lit(Literal { value: LitValue::Bool(true), .. })));
}

#[test]
fn fields_may_be_split_over_lines() {
    let src = "instance i : S {\n r : InOn {\n  above = a\n  below = b,\n }\n}";
    let Item::Instance(i) = only(&parse_ok(src).items) else { panic!() };
    let Stmt::Gen(g) = &i.body.stmts[0] else { panic!() };
    assert_eq!(g.fields.len(), 2);
}

#[test]
fn rule_clauses_in_any_order() {
    let r = rule(
        "rule r : S { cost 2.5\n set x.c = ?c + 1\n keep { x : X { c = ?c } }\n where ?c > 0\n \
         nonmonic x, y\n forbid { a : A }\n forbid { b : B }\n add { x.f = y.f }\n delete { }\n}",
    );
    assert_eq!(r.schema.as_ref().unwrap().text, "S");
    assert!(matches!(r.cost().unwrap(), Expr::Lit(Literal { value: LitValue::Float(c), .. }) if *c == 2.5));
    assert_eq!(r.blocks(BlockKind::Forbid).count(), 2);
    assert_eq!(r.stmts(BlockKind::Keep).count(), 1);
    assert_eq!(r.stmts(BlockKind::Add).count(), 1);
    assert_eq!(r.blocks(BlockKind::Delete).count(), 1);
    assert_eq!(texts(&r.nonmonic().cloned().collect::<Vec<_>>()), ["x", "y"]);
    let set = r.sets().next().unwrap();
    assert_eq!(texts(&set.target.homs), ["c"]);
    assert_eq!(crate::print::print_expr(&set.value), "?c + 1");
}

#[test]
fn rule_without_schema_keeps_none() {
    assert!(rule("rule r { keep { x : X } }").schema.is_none());
}

#[test]
fn expression_precedence() {
    assert_eq!(where_expr("?a + ?b * ?c - 1"), "?a + ?b * ?c - 1");
    assert_eq!(where_expr("(?a + ?b) * ?c"), "(?a + ?b) * ?c");
    assert_eq!(where_expr("?a - (?b - ?c)"), "?a - (?b - ?c)");
    assert_eq!(where_expr("((?a))"), "?a");
    assert_eq!(where_expr("not ?a > 1 and ?b or ?c"), "not ?a > 1 and ?b or ?c");
    assert_eq!(where_expr("not (?a and ?b)"), "not (?a and ?b)");
    assert_eq!(where_expr("-(?a + 1) * -2"), "-(?a + 1) * -2");
    assert_eq!(where_expr("(x.battery >= 10) == true"), "(x.battery >= 10) == true");
    assert_eq!(where_expr("@rover.battery != \"x\""), "@rover.battery != \"x\"");
}

#[test]
fn binary_tree_shape() {
    let r = rule("rule r { where ?a or ?b and ?c }");
    let Expr::Binary(b) = r.guards().next().unwrap() else { panic!() };
    assert_eq!(b.op, BinaryOp::Or);
    assert!(matches!(&*b.rhs, Expr::Binary(inner) if inner.op == BinaryOp::And));
    let r = rule("rule r { where -3 }");
    assert!(matches!(r.guards().next().unwrap(), Expr::Lit(Literal { value: LitValue::Int(-3), .. })));
}

#[test]
fn problem_clauses() {
    let src =
        "problem p : S {\n init i\n rules a, b\n rules c\n goal { x : X }\n avoid { y : Y }\n forbid { z : Z }\n}";
    let Item::Problem(p) = only(&parse_ok(src).items) else { panic!() };
    assert_eq!(p.init().unwrap().text, "i");
    assert_eq!(texts(&p.rules().cloned().collect::<Vec<_>>()), ["a", "b", "c"]);
    assert!(p.goal().is_some());
    assert_eq!(p.blocks(BlockKind::Avoid).count(), 1);
    assert_eq!(p.blocks(BlockKind::Forbid).count(), 1);
}

#[test]
fn named_is_a_bare_clause() {
    let Item::Problem(p) = only(&parse_ok("problem p : S {\n init i\n goal { x : X }\n}").items) else { panic!() };
    assert!(!p.named());
    for src in [
        "problem p : S {\n init i\n named\n goal { x : X }\n}",
        "problem p : S { init i; named; goal { x : X } }",
        "problem p : S { init i\n goal { x : X }\n named }",
        "problem p : S {\n named goal { x : X }\n init i\n}",
    ] {
        let Item::Problem(p) = only(&parse_ok(src).items) else { panic!() };
        assert!(p.named(), "{src}");
        assert_eq!(p.init().unwrap().text, "i");
        assert!(p.goal().is_some());
        let ProblemClause::Named(n) = p.clauses.iter().find(|c| matches!(c, ProblemClause::Named(_))).unwrap() else {
            panic!()
        };
        assert_eq!(&src[n.span.start as usize..n.span.end as usize], "named");
    }
    // Still a plain name elsewhere, in a goal too.
    let src = "schema S { ob named }\nproblem p : S {\n init i\n goal {\n named : named\n named.f = x\n }\n}";
    let Item::Problem(p) = &parse_ok(src).items[1] else { panic!() };
    assert!(!p.named());
    assert_eq!(p.goal().unwrap().body.stmts.len(), 2);
}

#[test]
fn import_item() {
    let f = parse_ok("import \"lib/kitchen.cat\"\nschema S { }");
    let Item::Import(i) = &f.items[0] else { panic!() };
    assert_eq!(i.path.value, "lib/kitchen.cat");
    assert_eq!(f.items.len(), 2);
}

#[test]
fn keywords_are_contextual() {
    let src = "schema S { ob keep, rule }\ninstance i : S {\n keep : keep\n rule : rule\n cost.f = add\n}";
    let f = parse_ok(src);
    assert_eq!(f.items.len(), 2);
}

#[test]
fn literals_cannot_name_generators() {
    assert_eq!(codes_of("instance i : S { true : T }"), [codes::UNEXPECTED_TOKEN]);
    assert_eq!(codes_of("instance i : S { a, false : T }"), [codes::UNEXPECTED_TOKEN]);
}

#[test]
fn integer_extremes() {
    let src = "instance i : S { a.n = -9223372036854775808; b.n = 9223372036854775807 }";
    assert_eq!(parse_ok(src).items.len(), 1);
    assert_eq!(codes_of("instance i : S { a.n = 9223372036854775808 }"), [codes::INTEGER_TOO_LARGE]);
}

// --- Recovery -------------------------------------------------------------------------------

#[test]
fn several_errors_in_one_file() {
    let src = "schema S {\n hom f : A\n hom g : A -> B\n ob 3\n}\nrule r { kep { } cost }\ninstance i : S { x :: A }";
    assert_eq!(
        codes_of(src),
        [
            codes::UNEXPECTED_TOKEN,
            codes::UNEXPECTED_TOKEN,
            codes::UNKNOWN_RULE_CLAUSE,
            codes::UNEXPECTED_TOKEN,
            codes::UNEXPECTED_TOKEN
        ]
    );
    let (file, _) = crate::parse(FileId(0), src);
    assert_eq!(file.items.len(), 3);
    let Item::Schema(s) = &file.items[0] else { panic!() };
    assert!(matches!(s.decls[..], [SchemaDecl::Error(_), SchemaDecl::Hom(_), SchemaDecl::Error(_)]));
}

#[test]
fn missing_close_brace_ends_at_next_item() {
    let src = "schema S {\n ob A\ninstance i : S {\n a : A\n}\n";
    let (file, diags) = crate::parse(FileId(0), src);
    assert_eq!(diags.len(), 1);
    assert_eq!(diags[0].code, codes::UNCLOSED_DELIMITER);
    assert_eq!(file.items.len(), 2);
    assert!(matches!(file.items[1], Item::Instance(_)));
}

#[test]
fn missing_close_brace_in_rule_block_ends_at_next_clause() {
    let src = "rule r {\n keep { x : X\n delete { y : Y }\n cost 1\n}";
    let (file, diags) = crate::parse(FileId(0), src);
    assert_eq!(diags.len(), 1, "{diags:#?}");
    let Item::Rule(r) = &file.items[0] else { panic!() };
    assert_eq!(r.clauses.len(), 3);
}

#[test]
fn missing_close_brace_in_fields_ends_at_line() {
    let src = "instance i : S {\n r : R { a = b\n s : S\n}";
    let (file, diags) = crate::parse(FileId(0), src);
    assert_eq!(codes_of(src), [codes::UNCLOSED_DELIMITER]);
    let Item::Instance(i) = &file.items[0] else { panic!() };
    assert_eq!(i.body.stmts.len(), 2);
    assert_eq!(diags[0].primary.span.range(), 24..25);
}

#[test]
fn missing_separator_reports_once() {
    assert_eq!(codes_of("instance i : S { a : A b : B }"), [codes::MISSING_SEPARATOR]);
    assert_eq!(codes_of("instance i : S { a : A B }"), [codes::MISSING_SEPARATOR]);
    assert_eq!(codes_of("instance i : S { r : R { a = b c = d } }"), [codes::MISSING_SEPARATOR]);
}

#[test]
fn top_level_junk_is_skipped() {
    assert_eq!(codes_of("schema S { ob A }\n}\n"), [codes::UNMATCHED_CLOSE]);
    let src = "shema S { ob A }\n}\nschema T { }";
    assert_eq!(codes_of(src), [codes::EXPECTED_ITEM]);
    let (file, diags) = crate::parse(FileId(0), src);
    assert_eq!(diags[0].help.as_deref(), Some("did you mean `schema`?"));
    assert!(matches!(file.items[..], [Item::Error(_), Item::Schema(_)]));
}

#[test]
fn problem_checks() {
    assert_eq!(codes_of("problem p : S { rules a }"), [codes::MISSING_CLAUSE, codes::MISSING_CLAUSE]);
    assert_eq!(codes_of("problem p : S { init a\n init b\n goal { } }"), [codes::DUPLICATE_CLAUSE]);
    assert_eq!(codes_of("problem p : S { init a\n named\n goal { }\n named }"), [codes::DUPLICATE_CLAUSE]);
    // `named` takes nothing after it on its line.
    let (_, diags) = crate::parse(FileId(0), "problem p : S { init a\n named elements\n goal { } }");
    assert_eq!(diags.len(), 1);
    assert_eq!(diags[0].message, "expected a line break after `named`, found `elements`");
    // `name` is close to `named`.
    let (_, diags) = crate::parse(FileId(0), "problem p : S { init a\n name\n goal { } }");
    assert_eq!(diags[0].help.as_deref(), Some("did you mean `named`?"));
    assert_eq!(codes_of("problem p : S { int a\n goal { } }"), [codes::UNKNOWN_PROBLEM_CLAUSE]);
    assert_eq!(codes_of("problem p { init a\n goal { } }"), [codes::UNEXPECTED_TOKEN]);
    assert_eq!(codes_of("rule r { cost 1\n cost 2 }"), [codes::DUPLICATE_CLAUSE]);
    // The value of `init` must be on its line, so `goal` below is not taken for it.
    let (_, diags) = crate::parse(FileId(0), "problem p : S { init\n goal { } }");
    assert_eq!(diags.len(), 1);
    assert_eq!(diags[0].message, "expected the name of the initial instance, found end of line");
}

#[test]
fn expression_mistakes() {
    assert_eq!(codes_of("rule r { where ?a = 1 }"), [codes::ASSIGN_IN_EXPR]);
    assert_eq!(codes_of("rule r { where ?a < ?b < ?c }"), [codes::CHAINED_COMPARISON]);
    assert_eq!(codes_of("rule r { where (?a < ?b }"), [codes::UNCLOSED_DELIMITER]);
    assert_eq!(codes_of("rule r { where }"), [codes::UNEXPECTED_TOKEN]);
    assert_eq!(codes_of("rule r { set ?b = 1 }"), [codes::UNEXPECTED_TOKEN]);
}

#[test]
fn schema_mistakes() {
    assert_eq!(codes_of("schema S { attrtype N = Strin }"), [codes::UNKNOWN_ATTR_TYPE]);
    assert_eq!(codes_of("schema S { homm f : A -> B }"), [codes::UNKNOWN_SCHEMA_DECL]);
    assert_eq!(codes_of("schema S { eq E: f.g: h = k }"), [codes::UNEXPECTED_TOKEN]);
    assert_eq!(codes_of("schema S { unique R(a, b }"), [codes::UNCLOSED_DELIMITER]);
}

#[test]
fn deep_nesting_is_refused_not_overflowed() {
    let deep = format!("rule r {{ where {}?a{} }}", "(".repeat(100_000), ")".repeat(100_000));
    assert_eq!(codes_of(&deep), [codes::NESTING_TOO_DEEP]);
    let negs = format!("rule r {{ where {}?a }}", "- not ".repeat(50_000));
    assert_eq!(codes_of(&negs), [codes::NESTING_TOO_DEEP]);
    let braces = format!("rule r {{ kep {}\n}}", "{".repeat(100_000));
    assert!(!codes_of(&braces).is_empty());
    let chain = format!("rule r {{ where ?a{} }}", " + ?a".repeat(100_000));
    assert_eq!(codes_of(&chain), [codes::NESTING_TOO_DEEP]);
    let fine = format!("rule r {{ where {}?a{} }}", "(".repeat(40), " + 1)".repeat(40));
    assert!(codes_of(&fine).is_empty());
}

#[test]
fn empty_and_degenerate_inputs() {
    for src in
        ["", "\n\n", "# only a comment", "}", "{", "schema", "schema S", "rule r {", "@", "\"", "problem p : S {"]
    {
        let (file, _) = crate::parse(FileId(0), src);
        assert!(file.span.end as usize <= src.len());
    }
}
