//! Property tests: printing then parsing gives back the same text, and no input, however
//! broken, makes the lexer, parser, elaborator or renderer panic.

mod common;

use catplan_lang::ast::*;
use catplan_lang::{elaborate_file, parse, print, render, FileId, SourceMap, Span};
use common::mutate::{apply, mutation, SNIPPETS};
use proptest::prelude::*;
use proptest::test_runner::Config;

// --- Generated ASTs -------------------------------------------------------------------------

const RESERVED: [&str; 5] = ["true", "false", "and", "or", "not"];

fn ident_from(pattern: &'static str) -> impl Strategy<Value = Ident> {
    pattern
        .prop_filter("reserved word", |s| !RESERVED.contains(&s.as_str()))
        .prop_map(|text| Ident { text, span: Span::default() })
}

fn name() -> impl Strategy<Value = Ident> {
    ident_from("[a-z_][a-z0-9_]{0,5}")
}

fn type_name() -> impl Strategy<Value = Ident> {
    ident_from("[A-Z][A-Za-z0-9]{0,5}")
}

fn names() -> impl Strategy<Value = Vec<Ident>> {
    prop::collection::vec(name(), 1..4)
}

fn path() -> impl Strategy<Value = Path> {
    prop::collection::vec(name(), 1..4).prop_map(|segments| Path { segments, span: Span::default() })
}

fn lit_value() -> impl Strategy<Value = LitValue> {
    prop_oneof![
        any::<i64>().prop_map(LitValue::Int),
        any::<f64>().prop_filter("finite", |x| x.is_finite()).prop_map(LitValue::Float),
        any::<String>().prop_map(LitValue::Str),
        any::<bool>().prop_map(LitValue::Bool),
    ]
}

fn literal() -> impl Strategy<Value = Literal> {
    lit_value().prop_map(|value| Literal { value, span: Span::default() })
}

fn path_term(min_homs: usize) -> impl Strategy<Value = PathTerm> {
    let start = prop_oneof![name().prop_map(PathStart::Gen), name().prop_map(PathStart::Label)];
    (start, prop::collection::vec(name(), min_homs..3)).prop_map(|(start, homs)| PathTerm {
        start,
        homs,
        span: Span::default(),
    })
}

fn attr_var() -> impl Strategy<Value = AttrVar> {
    name().prop_map(|name| AttrVar { name, span: Span::default() })
}

fn term() -> impl Strategy<Value = Term> {
    prop_oneof![path_term(0).prop_map(Term::Path), attr_var().prop_map(Term::Var), literal().prop_map(Term::Lit)]
}

fn stmt() -> impl Strategy<Value = Stmt> {
    let field = (path(), term()).prop_map(|(path, value)| FieldEq { path, value, span: Span::default() });
    let gen = (names(), type_name(), prop::collection::vec(field, 0..3))
        .prop_map(|(names, ty, fields)| Stmt::Gen(GenDecl { names, ty, fields, span: Span::default() }));
    let eq = (term(), term()).prop_map(|(lhs, rhs)| Stmt::Eq(Equation { lhs, rhs, span: Span::default() }));
    prop_oneof![gen, eq]
}

fn body() -> impl Strategy<Value = Body> {
    prop::collection::vec(stmt(), 0..4).prop_map(|stmts| Body { stmts, span: Span::default() })
}

fn block(kinds: &'static [BlockKind]) -> impl Strategy<Value = Block> {
    (prop::sample::select(kinds), body()).prop_map(|(kind, body)| Block {
        kind,
        keyword_span: Span::default(),
        body,
        span: Span::default(),
    })
}

fn binary_op() -> impl Strategy<Value = BinaryOp> {
    use BinaryOp::*;
    prop::sample::select(vec![Or, And, Eq, Ne, Lt, Le, Gt, Ge, Add, Sub, Mul, Div])
}

fn expr() -> impl Strategy<Value = Expr> {
    let leaf =
        prop_oneof![attr_var().prop_map(Expr::Var), literal().prop_map(Expr::Lit), path_term(0).prop_map(Expr::Path),];
    leaf.prop_recursive(4, 24, 2, |inner| {
        prop_oneof![
            (prop::sample::select(vec![UnaryOp::Neg, UnaryOp::Not]), inner.clone())
                .prop_map(|(op, e)| { Expr::Unary(UnaryExpr { op, operand: Box::new(e), span: Span::default() }) }),
            (binary_op(), inner.clone(), inner).prop_map(|(op, l, r)| {
                Expr::Binary(BinaryExpr { op, lhs: Box::new(l), rhs: Box::new(r), span: Span::default() })
            }),
        ]
    })
}

fn rule_clause() -> impl Strategy<Value = RuleClause> {
    const KINDS: &[BlockKind] = &[BlockKind::Keep, BlockKind::Delete, BlockKind::Add, BlockKind::Forbid];
    prop_oneof![
        block(KINDS).prop_map(RuleClause::Block),
        expr().prop_map(|expr| RuleClause::Where(WhereClause { expr, span: Span::default() })),
        (path_term(1), expr()).prop_map(|(target, value)| RuleClause::Set(SetClause {
            target,
            value,
            span: Span::default()
        })),
        names().prop_map(|names| RuleClause::Nonmonic(NonmonicClause { names, span: Span::default() })),
    ]
}

fn cost() -> impl Strategy<Value = RuleClause> {
    let value = prop_oneof![any::<i64>().prop_map(LitValue::Int), (0.0..1e6f64).prop_map(LitValue::Float),];
    value.prop_map(|value| {
        let value = Expr::Lit(Literal { value, span: Span::default() });
        RuleClause::Cost(CostClause { value, span: Span::default() })
    })
}

fn rule() -> impl Strategy<Value = Rule> {
    let clauses = (prop::collection::vec(rule_clause(), 0..5), prop::option::of(cost())).prop_map(|(mut cs, cost)| {
        cs.extend(cost);
        cs
    });
    (name(), prop::option::of(type_name()), clauses.prop_shuffle()).prop_map(|(name, schema, clauses)| Rule {
        name,
        schema,
        clauses,
        span: Span::default(),
    })
}

fn problem() -> impl Strategy<Value = Problem> {
    const KINDS: &[BlockKind] = &[BlockKind::Avoid, BlockKind::Forbid];
    let init = name().prop_map(|instance| ProblemClause::Init(InitClause { instance, span: Span::default() }));
    let goal = block(&[BlockKind::Goal]).prop_map(ProblemClause::Block);
    let rules = names().prop_map(|names| ProblemClause::Rules(RulesClause { names, span: Span::default() }));
    let extra = prop_oneof![rules, block(KINDS).prop_map(ProblemClause::Block)];
    let named = prop::option::of(Just(ProblemClause::Named(NamedClause { span: Span::default() })));
    let clauses = (init, goal, named, prop::collection::vec(extra, 0..3)).prop_map(|(i, g, n, mut rest)| {
        rest.push(i);
        rest.push(g);
        rest.extend(n);
        rest
    });
    (name(), type_name(), clauses.prop_shuffle()).prop_map(|(name, schema, clauses)| Problem {
        name,
        schema: Some(schema),
        clauses,
        span: Span::default(),
    })
}

fn schema_decl() -> impl Strategy<Value = SchemaDecl> {
    let d = Span::default();
    prop_oneof![
        prop::collection::vec(type_name(), 1..4).prop_map(move |names| SchemaDecl::Ob(ObDecl { names, span: d })),
        (names(), type_name(), type_name()).prop_map(move |(names, dom, codom)| SchemaDecl::Hom(HomDecl {
            names,
            dom,
            codom,
            span: d
        })),
        (type_name(), prop::sample::select(PrimType::ALL.to_vec()))
            .prop_map(move |(name, prim)| { SchemaDecl::AttrType(AttrTypeDecl { name, prim, prim_span: d, span: d }) }),
        (names(), type_name(), type_name()).prop_map(move |(names, dom, codom)| SchemaDecl::Attr(AttrDecl {
            names,
            dom,
            codom,
            span: d
        })),
        (type_name(), prop::option::of(type_name()), path(), path())
            .prop_map(move |(name, domain, lhs, rhs)| { SchemaDecl::Eq(EqDecl { name, domain, lhs, rhs, span: d }) }),
        (type_name(), names()).prop_map(move |(ob, legs)| SchemaDecl::Unique(UniqueDecl { ob, legs, span: d })),
    ]
}

fn item() -> impl Strategy<Value = Item> {
    let d = Span::default();
    prop_oneof![
        any::<String>().prop_map(move |value| Item::Import(Import { path: StringLit { value, span: d }, span: d })),
        (type_name(), prop::collection::vec(type_name(), 0..3), prop::collection::vec(schema_decl(), 0..6))
            .prop_map(move |(name, extends, decls)| Item::Schema(Schema { name, extends, decls, span: d })),
        (name(), type_name(), body()).prop_map(move |(name, schema, body)| Item::Instance(Instance {
            name,
            schema: Some(schema),
            body,
            span: d
        })),
        rule().prop_map(Item::Rule),
        problem().prop_map(Item::Problem),
    ]
}

fn file() -> impl Strategy<Value = File> {
    prop::collection::vec(item(), 0..5).prop_map(|items| File { items, span: Span::default() })
}

proptest! {
    #![proptest_config(Config { cases: 512, ..Config::default() })]

    #[test]
    fn generated_files_elaborate_without_panics(ast in file()) {
        let mut sources = SourceMap::new();
        let file = sources.add("gen.cat", print(&ast));
        let _ = elaborate_file(&mut sources, file, &ast);
    }

    #[test]
    fn print_parse_print_is_stable(ast in file()) {
        let printed = print(&ast);
        let (reparsed, diags) = parse(FileId(0), &printed);
        prop_assert!(diags.is_empty(), "{printed}\n{diags:#?}");
        prop_assert_eq!(print(&reparsed), printed);
    }
}

// --- Broken inputs --------------------------------------------------------------------------

fn example_sources() -> Vec<String> {
    common::example_files().iter().map(|p| std::fs::read_to_string(p).unwrap()).collect()
}

/// Parses `src` and checks everything that comes back is well-formed and renderable.
fn check_robust(src: &str) -> Result<(), TestCaseError> {
    let mut sources = SourceMap::new();
    let file = sources.add("m.cat", src);
    let (ast, diags) = parse(file, src);
    let in_bounds = |s: Span| {
        s.start <= s.end
            && (s.end as usize) <= src.len()
            && src.is_char_boundary(s.start as usize)
            && src.is_char_boundary(s.end as usize)
    };
    for d in &diags {
        prop_assert!(in_bounds(d.primary.span), "bad primary span in {d:?}");
        for l in &d.secondary {
            prop_assert!(in_bounds(l.span), "bad secondary span in {d:?}");
        }
        let text = render(&sources, d);
        prop_assert!(text.starts_with("error[") || text.starts_with("warning["));
    }
    for item in &ast.items {
        prop_assert!(in_bounds(item.span()), "bad item span {:?}", item.span());
    }
    let _ = print(&ast);
    // Elaboration too: whatever it reports points into the file (or a file it imported).
    let (module, diags) = elaborate_file(&mut sources, file, &ast);
    for d in &diags {
        if d.primary.span.file == file {
            prop_assert!(in_bounds(d.primary.span), "bad primary span in {d:?}");
        }
        for l in d.secondary.iter().filter(|l| l.span.file == file) {
            prop_assert!(in_bounds(l.span), "bad secondary span in {d:?}");
        }
        let text = render(&sources, d);
        prop_assert!(text.starts_with("error[") || text.starts_with("warning["));
    }
    // What elaborated is usable: instances are valid C-sets and write back; rules compile,
    // match and rewrite.
    for i in &module.instances {
        prop_assert!(i.cset.validate().is_ok(), "invalid instance {}", i.name);
        let _ = catplan_lang::instance_text(&i.name, &i.schema, &i.cset);
        let _ = catplan_lang::element_names(&i.cset);
        for r in module.rules.iter().filter(|r| r.schema == i.schema) {
            for m in r.rule.compile().matches(&i.cset, 2) {
                let _ = r.rule.rewrite(&i.cset, &m);
            }
            let _ = catplan_lang::names::pattern_names(r.rule.lhs());
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(Config { cases: 1024, ..Config::default() })]

    #[test]
    fn mutated_examples_never_panic(
        which in any::<prop::sample::Index>(),
        mutations in prop::collection::vec(mutation(), 1..6),
    ) {
        let sources = example_sources();
        let mut bytes = which.get(&sources).clone().into_bytes();
        for m in &mutations {
            apply(&mut bytes, m);
        }
        check_robust(&String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn arbitrary_strings_never_panic(src in any::<String>()) {
        check_robust(&src)?;
    }

    #[test]
    fn token_soup_never_panics(parts in prop::collection::vec(prop::sample::select(SNIPPETS), 0..64)) {
        check_robust(&parts.join(" "))?;
    }
}

#[test]
fn valid_examples_are_robust_too() {
    for src in example_sources() {
        check_robust(&src).unwrap();
    }
}
