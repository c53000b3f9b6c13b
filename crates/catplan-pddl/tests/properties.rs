//! Property tests: no input makes the parsers panic, errors point inside the input, and
//! writing a tree then parsing the text gives the tree back.

use catplan_pddl::*;
use proptest::prelude::*;

/// Real files to mutate.
const SEEDS: &[&str] = &[
    include_str!("data/depots/domain.pddl"),
    include_str!("data/depots/p01-2crates.pddl"),
    include_str!("data/blocksworld/domain.pddl"),
    include_str!("data/visitall/p01-2x2.pddl"),
    include_str!("data/syntax/features-domain.pddl"),
    include_str!("data/syntax/features-problem.pddl"),
];

/// Characters that matter to PDDL syntax, plus a few that do not.
const ALPHABET: &[char] =
    &['(', ')', '(', ')', ' ', '\n', '\t', ';', '?', ':', '-', '=', 'a', 'x', '1', '.', 'é', '\u{0}', '\u{feff}'];

const WORDS: &[&str] = &[
    "and",
    "or",
    "not",
    "when",
    "forall",
    "exists",
    "either",
    "define",
    "domain",
    "problem",
    ":action",
    ":parameters",
    ":effect",
    ":precondition",
    ":types",
    ":init",
    ":goal",
    ":derived",
    ":metric",
    "increase",
    "(total-cost)",
    "(=",
    "at",
    "10",
    "- t",
    "?x",
];

/// Checks the invariants of a parse error against its input.
fn check_error(src: &str, err: &ParseError) {
    assert!(err.span.start <= err.span.end);
    assert!(err.span.end <= src.len(), "{err:?} past the end of {src:?}");
    let at = LineIndex::new(src).line_col(err.span.start);
    assert_eq!((at.line, at.column), (err.line, err.column));
    assert!(!err.message.is_empty());
    assert!(!err.message.ends_with('.'));
}

/// Runs every parser on `src`; none may panic.
fn parse_everything(src: &str) {
    for result in [
        parse_file(src).map(|_| ()),
        parse_domain(src).map(|_| ()),
        parse_problem(src).map(|_| ()),
        parse_plan(src).map(|_| ()),
        tokenize(src).map(|_| ()),
    ] {
        if let Err(e) = result {
            check_error(src, &e);
        }
    }
    if let Ok(file) = parse_file(src) {
        // What parses must also survive the round trip.
        match file {
            PddlFile::Domain(d) => {
                let again = parse_domain(&write_domain(&d)).unwrap();
                assert_eq!(again.without_spans(), d.without_spans());
            }
            PddlFile::Problem(p) => {
                let again = parse_problem(&write_problem(&p)).unwrap();
                assert_eq!(again.without_spans(), p.without_spans());
            }
        }
    }
}

#[derive(Clone, Debug)]
enum Edit {
    Delete(usize, usize),
    Insert(usize, String),
    Duplicate(usize, usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), 1..20usize).prop_map(|(at, n)| Edit::Delete(at, n)),
        (
            any::<usize>(),
            prop_oneof![
                prop::collection::vec(prop::sample::select(ALPHABET), 1..4)
                    .prop_map(|cs| cs.into_iter().collect::<String>()),
                prop::sample::select(WORDS).prop_map(|w| format!(" {w} ")),
            ]
        )
            .prop_map(|(at, s)| Edit::Insert(at, s)),
        (any::<usize>(), 1..40usize).prop_map(|(at, n)| Edit::Duplicate(at, n)),
    ]
}

fn mutate(src: &str, edits: &[Edit]) -> String {
    let mut chars: Vec<char> = src.chars().collect();
    for e in edits {
        let len = chars.len().max(1);
        match e {
            Edit::Delete(at, n) => {
                let at = at % len;
                let end = (at + n).min(chars.len());
                if at < end {
                    chars.drain(at..end);
                }
            }
            Edit::Insert(at, s) => {
                let at = at % (chars.len() + 1);
                chars.splice(at..at, s.chars());
            }
            Edit::Duplicate(at, n) => {
                let at = at % len;
                let end = (at + n).min(chars.len());
                let copy: Vec<char> = chars.get(at..end).unwrap_or(&[]).to_vec();
                chars.splice(at..at, copy);
            }
        }
    }
    chars.into_iter().collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn arbitrary_strings_do_not_panic(src in any::<String>()) {
        parse_everything(&src);
    }

    #[test]
    fn pddl_like_strings_do_not_panic(
        parts in prop::collection::vec(
            prop_oneof![
                prop::sample::select(ALPHABET).prop_map(String::from),
                prop::sample::select(WORDS).prop_map(|w| format!("{w} ")),
            ],
            0..80,
        )
    ) {
        let src = format!("(define (domain d) {}", parts.concat());
        parse_everything(&src);
        let src = format!("(define (problem p) (:domain d) {}", parts.concat());
        parse_everything(&src);
    }

    #[test]
    fn mutated_files_do_not_panic(
        seed in 0..SEEDS.len(),
        edits in prop::collection::vec(edit(), 1..6),
    ) {
        parse_everything(&mutate(SEEDS[seed], &edits));
    }
}

// ----- Round trip of generated trees ---------------------------------------------------------

/// Words that would change meaning if used as a name.
const RESERVED: &[&str] = &[
    "and",
    "or",
    "not",
    "imply",
    "exists",
    "forall",
    "when",
    "preference",
    "assign",
    "increase",
    "decrease",
    "scale-up",
    "scale-down",
    "either",
];

fn name() -> impl Strategy<Value = Name> {
    "[a-zA-Z][a-zA-Z0-9_-]{0,5}"
        .prop_filter("reserved word", |s| !RESERVED.contains(&s.to_lowercase().as_str()))
        .prop_map(|s| Name::new(s, Span::default()))
}

fn ty() -> impl Strategy<Value = Type> {
    prop_oneof![
        3 => Just(Type::Name(Name::new("object", Span::default()))),
        3 => name().prop_map(Type::Name),
        1 => prop::collection::vec(name(), 1..3).prop_map(|types| Type::Either {
            types,
            span: Span::default()
        }),
    ]
}

fn typed_names() -> impl Strategy<Value = Vec<TypedName>> {
    prop::collection::vec((name(), ty()).prop_map(|(name, ty)| TypedName { name, ty }), 0..4)
}

fn term() -> impl Strategy<Value = Term> {
    prop_oneof![name().prop_map(Term::Name), name().prop_map(Term::Variable)]
}

fn atom_with(terms: BoxedStrategy<Term>) -> BoxedStrategy<Atom> {
    (name(), prop::collection::vec(terms, 0..3))
        .prop_map(|(predicate, args)| Atom { predicate, args, span: Span::default() })
        .boxed()
}

fn atom() -> impl Strategy<Value = Atom> {
    atom_with(term().boxed())
}

fn number() -> impl Strategy<Value = Number> {
    "[0-9]{1,3}(\\.[0-9]{1,2})?".prop_map(|s| Number::new(s, Span::default()).unwrap())
}

fn function_term() -> impl Strategy<Value = FunctionTerm> {
    (name(), prop::collection::vec(term(), 0..2)).prop_map(|(name, args)| FunctionTerm {
        name,
        args,
        span: Span::default(),
    })
}

fn num_expr() -> impl Strategy<Value = NumExpr> {
    let leaf = prop_oneof![number().prop_map(NumExpr::Number), function_term().prop_map(NumExpr::Function),];
    leaf.prop_recursive(3, 8, 3, |inner| {
        (
            prop::sample::select(
                &[ArithmeticOp::Add, ArithmeticOp::Subtract, ArithmeticOp::Multiply, ArithmeticOp::Divide][..],
            ),
            prop::collection::vec(inner, 1..3),
        )
            .prop_map(|(op, args)| NumExpr::Arithmetic { op, args, span: Span::default() })
    })
}

fn condition() -> impl Strategy<Value = Condition> {
    let s = Span::default();
    let leaf = prop_oneof![
        4 => atom().prop_map(Condition::Atom),
        1 => (term(), term()).prop_map(move |(left, right)| Condition::Equality { left, right, span: s }),
        1 => (
            prop::sample::select(&[
                Comparison::Equal,
                Comparison::Less,
                Comparison::LessEqual,
                Comparison::Greater,
                Comparison::GreaterEqual,
            ][..]),
            num_expr(),
            num_expr(),
        )
            .prop_map(move |(op, left, right)| Condition::Comparison { op, left, right, span: s }),
        1 => Just(Condition::Unsupported(Unsupported {
            kind: UnsupportedKind::Preference,
            text: "(preference p (q ?x))".to_string(),
            span: s,
        })),
    ];
    leaf.prop_recursive(4, 24, 4, move |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(move |parts| Condition::And { parts, span: s }),
            prop::collection::vec(inner.clone(), 0..4).prop_map(move |parts| Condition::Or { parts, span: s }),
            inner.clone().prop_map(move |c| Condition::Not { condition: Box::new(c), span: s }),
            (inner.clone(), inner.clone()).prop_map(move |(a, b)| Condition::Imply {
                antecedent: Box::new(a),
                consequent: Box::new(b),
                span: s
            }),
            (typed_names(), inner.clone()).prop_map(move |(variables, b)| Condition::Exists {
                variables,
                body: Box::new(b),
                span: s
            }),
            (typed_names(), inner).prop_map(move |(variables, b)| Condition::Forall {
                variables,
                body: Box::new(b),
                span: s
            }),
        ]
    })
}

fn effect() -> impl Strategy<Value = Effect> {
    let s = Span::default();
    let leaf = prop_oneof![
        3 => atom().prop_map(Effect::Add),
        2 => atom().prop_map(move |atom| Effect::Delete { atom, span: s }),
        1 => (
            prop::sample::select(&[
                NumericOp::Assign,
                NumericOp::Increase,
                NumericOp::Decrease,
                NumericOp::ScaleUp,
                NumericOp::ScaleDown,
            ][..]),
            function_term(),
            num_expr(),
        )
            .prop_map(move |(op, target, value)| Effect::Numeric { op, target, value, span: s }),
    ];
    leaf.prop_recursive(3, 16, 4, move |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(move |parts| Effect::And { parts, span: s }),
            (typed_names(), inner.clone()).prop_map(move |(variables, b)| Effect::Forall {
                variables,
                body: Box::new(b),
                span: s
            }),
            (condition(), inner).prop_map(move |(condition, e)| Effect::When {
                condition,
                effect: Box::new(e),
                span: s
            }),
        ]
    })
}

fn action() -> impl Strategy<Value = Action> {
    (name(), typed_names(), prop::option::of(condition()), prop::option::of(effect())).prop_map(
        |(name, parameters, precondition, effect)| Action {
            name,
            parameters,
            precondition,
            effect,
            span: Span::default(),
        },
    )
}

fn domain() -> impl Strategy<Value = Domain> {
    let s = Span::default();
    let predicate =
        (name(), typed_names()).prop_map(move |(name, parameters)| PredicateDecl { name, parameters, span: s });
    let function =
        (name(), typed_names(), prop_oneof![Just(Type::Name(Name::new("number", s))), name().prop_map(Type::Name)])
            .prop_map(move |(name, parameters, ty)| FunctionDecl { name, parameters, ty, span: s });
    let unsupported = prop::sample::select(
        &[
            (UnsupportedKind::DurativeAction, "(:durative-action m\n  :parameters ()\n  :duration (= ?duration 1))"),
            (UnsupportedKind::Constraints, "(:constraints (always (p)))"),
        ][..],
    )
    .prop_map(move |(kind, text)| Unsupported { kind, text: text.to_string(), span: s });
    (
        name(),
        prop::collection::vec(name(), 0..3),
        typed_names(),
        typed_names(),
        prop::collection::vec(predicate, 0..4),
        prop::collection::vec(function, 0..3),
        prop::collection::vec(action(), 0..3),
        prop::collection::vec(unsupported, 0..2),
    )
        .prop_map(move |(name, requirements, types, constants, predicates, functions, actions, unsupported)| {
            Domain {
                name,
                requirements,
                types,
                constants,
                predicates,
                functions,
                actions,
                derived: Vec::new(),
                unsupported,
                span: s,
            }
        })
}

fn problem() -> impl Strategy<Value = Problem> {
    let s = Span::default();
    let ground_atom = atom_with(name().prop_map(Term::Name).boxed());
    let ground_function = (name(), prop::collection::vec(name().prop_map(Term::Name), 0..2))
        .prop_map(move |(name, args)| FunctionTerm { name, args, span: s });
    let init = prop_oneof![
        4 => ground_atom.clone().prop_map(InitElement::Atom),
        1 => ground_atom.prop_map(move |atom| InitElement::Not { atom, span: s }),
        1 => (ground_function, number()).prop_map(move |(function, value)| InitElement::FunctionValue {
            function,
            value,
            span: s
        }),
        1 => Just(InitElement::Unsupported(Unsupported {
            kind: UnsupportedKind::TimedInitialLiteral,
            text: "(at 10 (p a))".to_string(),
            span: s,
        })),
    ];
    let metric = (prop::sample::select(&[Optimization::Minimize, Optimization::Maximize][..]), num_expr())
        .prop_map(move |(optimization, expr)| Metric { optimization, expr, span: s });
    (
        name(),
        name(),
        prop::collection::vec(name(), 0..3),
        typed_names(),
        prop::collection::vec(init, 0..5),
        prop::option::of(condition()),
        prop::option::of(metric),
        prop::bool::ANY,
    )
        .prop_map(move |(name, domain, requirements, objects, init, goal, metric, length)| Problem {
            name,
            domain,
            requirements,
            objects,
            init,
            goal,
            metric,
            unsupported: if length {
                vec![Unsupported { kind: UnsupportedKind::Length, text: "(:length (:serial 5))".to_string(), span: s }]
            } else {
                Vec::new()
            },
            span: s,
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn domains_round_trip(domain in domain()) {
        let text = write_domain(&domain);
        let parsed = parse_domain(&text).map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        prop_assert_eq!(parsed.without_spans(), domain, "{}", text);
        // Writing is a fixed point after one round.
        prop_assert_eq!(write_domain(&parsed), text);
    }

    #[test]
    fn problems_round_trip(problem in problem()) {
        let text = write_problem(&problem);
        let parsed = parse_problem(&text).map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        prop_assert_eq!(parsed.without_spans(), problem, "{}", text);
        prop_assert_eq!(write_problem(&parsed), text);
    }

    #[test]
    fn plans_round_trip(
        steps in prop::collection::vec((name(), prop::collection::vec(name(), 0..4)), 0..6),
        cost in prop::option::of((0..1000u64, prop::bool::ANY)),
    ) {
        let plan = Plan {
            steps: steps
                .iter()
                .map(|(a, args)| {
                    let args: Vec<&str> = args.iter().map(Name::original).collect();
                    PlanStep::new(a.original(), &args)
                })
                .collect(),
            cost: cost.map(|(value, unit)| PlanCost {
                value,
                kind: if unit { CostKind::Unit } else { CostKind::General },
            }),
        };
        let text = write_plan(&plan);
        let parsed = parse_plan(&text).map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        prop_assert_eq!(write_plan(&parsed), text);
        prop_assert_eq!(parsed.steps.len(), plan.steps.len());
        prop_assert_eq!(parsed.cost, plan.cost);
    }
}
