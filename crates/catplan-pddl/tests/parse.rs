//! The parser on small inputs: the tree it builds for each construct, and the message, line
//! and column of each kind of mistake.

use catplan_pddl::*;

fn domain(src: &str) -> Domain {
    parse_domain(src).unwrap_or_else(|e| panic!("{e}\n{src}"))
}

fn problem(src: &str) -> Problem {
    parse_problem(src).unwrap_or_else(|e| panic!("{e}\n{src}"))
}

/// Parses an action body `(:action a ...)` inside a domain with no other sections.
fn action(body: &str) -> Action {
    let src = format!("(define (domain d) (:action a {body}))");
    domain(&src).actions.remove(0)
}

/// Checks that `src` fails to parse (as a domain or problem) with this kind, place and
/// message.
fn check_error(src: &str, kind: ErrorKind, line: usize, column: usize, message: &str) {
    let err = parse_file(src).expect_err(src);
    assert_eq!((err.kind, err.line, err.column, err.message.as_str()), (kind, line, column, message), "for {src}");
    let at = LineIndex::new(src).line_col(err.span.start);
    assert_eq!((at.line, at.column), (line, column));
    assert_eq!(err.to_string(), format!("line {line}, column {column}: {message}"));
}

fn names(list: &[TypedName]) -> Vec<(&str, Vec<&str>)> {
    list.iter().map(|t| (t.name.as_str(), t.ty.names().iter().map(Name::as_str).collect())).collect()
}

// ----- Trees ---------------------------------------------------------------------------------

#[test]
fn names_are_lowercased_and_keep_their_spelling() {
    let d = domain("(DEFINE (DOMAIN Blocks) (:Requirements :STRIPS) (:PREDICATES (On ?X ?y)))");
    assert_eq!(d.name.as_str(), "blocks");
    assert_eq!(d.name.original(), "Blocks");
    assert_eq!(d.requirements[0].as_str(), "strips");
    assert!(d.has_requirement(":strips"));
    let on = d.predicate("ON").unwrap();
    assert_eq!(on.parameters[0].name.original(), "X");
    assert_eq!(on.parameters[0].name.as_str(), "x");
}

#[test]
fn spans_cover_the_source_text() {
    let src = "(define (domain d)\n  (:predicates (p ?x))\n  (:action a :parameters (?x)\n    :precondition (p ?x) :effect (not (p ?x))))";
    let d = domain(src);
    let a = &d.actions[0];
    assert_eq!(a.span.slice(src), Some("(:action a :parameters (?x)\n    :precondition (p ?x) :effect (not (p ?x)))"));
    assert_eq!(a.name.span().slice(src), Some("a"));
    assert_eq!(a.parameters[0].name.span().slice(src), Some("?x"));
    assert_eq!(a.effect.as_ref().unwrap().span().slice(src), Some("(not (p ?x))"));
    assert_eq!(d.span, Span::new(0, src.len()));
    let at = LineIndex::new(src).line_col(a.precondition.as_ref().unwrap().span().start);
    assert_eq!(at, LineCol { line: 4, column: 19 });
}

#[test]
fn typed_lists_default_to_object() {
    let d = domain("(define (domain d) (:types truck crate - locatable place) (:constants a b - truck c))");
    assert_eq!(
        names(&d.types),
        [("truck", vec!["locatable"]), ("crate", vec!["locatable"]), ("place", vec!["object"])]
    );
    assert_eq!(names(&d.constants), [("a", vec!["truck"]), ("b", vec!["truck"]), ("c", vec!["object"])]);
    // The implicit type has an empty span right after the name.
    let place = &d.types[2];
    assert_eq!(place.ty.span(), Span::empty(place.name.span().end));
}

#[test]
fn either_types() {
    let d = domain("(define (domain d) (:predicates (p ?x - (either a B) ?y)))");
    let p = &d.predicates[0];
    assert_eq!(names(&p.parameters), [("x", vec!["a", "b"]), ("y", vec!["object"])]);
    assert!(matches!(p.parameters[0].ty, Type::Either { .. }));
}

#[test]
fn atoms_need_no_space_between_them() {
    let a = action(":parameters (?x ?y) :precondition (and (a ?x)(b ?y)) :effect (and(c ?x)(not(a ?x)))");
    let Some(Condition::And { parts, .. }) = &a.precondition else { panic!() };
    assert_eq!(parts.len(), 2);
    let Some(Effect::And { parts, .. }) = &a.effect else { panic!() };
    assert!(matches!(&parts[1], Effect::Delete { atom, .. } if atom.predicate.as_str() == "a"));
}

#[test]
fn empty_precondition_and_effect_are_empty_conjunctions() {
    let a = action(":parameters () :precondition () :effect ()");
    assert!(a.parameters.is_empty());
    assert!(matches!(a.precondition, Some(Condition::And { ref parts, .. }) if parts.is_empty()));
    assert!(matches!(a.effect, Some(Effect::And { ref parts, .. }) if parts.is_empty()));
    let a = action(":parameters (?x)");
    assert_eq!(a.precondition, None);
    assert_eq!(a.effect, None);
}

#[test]
fn goal_connectives() {
    let a = action(
        ":parameters (?x ?y) :precondition (and (not (= ?x ?y)) (or (p ?x) (q)) (imply (p ?x) (q)) \
         (exists (?z - t) (r ?x ?z)) (forall (?z) (not (r ?z ?y))) (= ?x c))",
    );
    let Some(Condition::And { parts, .. }) = a.precondition else { panic!() };
    assert!(matches!(&parts[0], Condition::Not { condition, .. }
        if matches!(**condition, Condition::Equality { .. })));
    assert!(matches!(&parts[1], Condition::Or { parts, .. } if parts.len() == 2));
    assert!(matches!(&parts[2], Condition::Imply { .. }));
    assert!(matches!(&parts[3], Condition::Exists { variables, .. }
        if variables[0].ty.names()[0].as_str() == "t"));
    assert!(matches!(&parts[4], Condition::Forall { .. }));
    let Condition::Equality { left, right, .. } = &parts[5] else { panic!() };
    assert!(left.is_variable());
    assert!(!right.is_variable());
    assert_eq!(right.name().as_str(), "c");
}

#[test]
fn conditional_and_universal_effects() {
    let src = "(define (domain d)\n  (:action a :parameters (?x)\n    :effect (forall (?y)\n      (when (p ?y) (and (q ?y) (not (p ?y)))))))";
    let d = domain(src);
    let Some(Effect::Forall { body, .. }) = &d.actions[0].effect else { panic!() };
    let Effect::When { condition, effect, span } = &**body else { panic!() };
    assert!(matches!(condition, Condition::Atom(_)));
    assert!(matches!(&**effect, Effect::And { parts, .. } if parts.len() == 2));
    // The translator reports "conditional effects (`when`) at line 4, column 7".
    let at = LineIndex::new(src).line_col(span.start);
    assert_eq!((at.line, at.column), (4, 7));
}

#[test]
fn action_costs() {
    let d = domain(
        "(define (domain d) (:requirements :action-costs) (:functions (total-cost) - number (len ?a ?b)) \
         (:action a :parameters (?a ?b) :effect (and (increase (total-cost) (len ?a ?b)) (increase (total-cost) 1))))",
    );
    assert_eq!(d.functions.len(), 2);
    assert_eq!(d.functions[0].ty.names()[0].as_str(), "number");
    assert_eq!(d.functions[1].parameters.len(), 2);
    let Some(Effect::And { parts, .. }) = &d.actions[0].effect else { panic!() };
    let Effect::Numeric { op, target, value, .. } = &parts[1] else { panic!() };
    assert_eq!(*op, NumericOp::Increase);
    assert_eq!(target.name.as_str(), "total-cost");
    let NumExpr::Number(n) = value else { panic!() };
    assert_eq!(n.as_integer(), Some(1));
    assert!(matches!(&parts[0], Effect::Numeric { value: NumExpr::Function(f), .. } if f.args.len() == 2));
}

#[test]
fn numeric_conditions() {
    let a = action(":precondition (and (>= (fuel) (+ 1 (* 2 (cost)))) (= (fuel) 3) (< 1 (- (fuel))))");
    let Some(Condition::And { parts, .. }) = a.precondition else { panic!() };
    assert!(matches!(
        &parts[0],
        Condition::Comparison {
            op: Comparison::GreaterEqual,
            right: NumExpr::Arithmetic { op: ArithmeticOp::Add, .. },
            ..
        }
    ));
    assert!(matches!(&parts[1], Condition::Comparison { op: Comparison::Equal, .. }));
    assert!(matches!(&parts[2], Condition::Comparison { op: Comparison::Less,
        right: NumExpr::Arithmetic { op: ArithmeticOp::Subtract, args, .. }, .. } if args.len() == 1));
}

#[test]
fn unsupported_domain_sections_keep_their_text() {
    let src = "(define (domain d) (:process p) (:durative-action m :parameters () :duration (= ?duration 1)))";
    let d = domain(src);
    let kinds: Vec<_> = d.unsupported.iter().map(|u| u.kind).collect();
    assert_eq!(kinds, [UnsupportedKind::Process, UnsupportedKind::DurativeAction]);
    assert_eq!(d.unsupported[0].text, "(:process p)");
    assert_eq!(Some(d.unsupported[1].text.as_str()), d.unsupported[1].span.slice(src));
}

#[test]
fn derived_predicates_parse_with_their_typed_head_and_condition() {
    let src = "(define (domain d) (:derived (above ?x - block ?y) (or (on ?x ?y) (exists (?z) (and (on ?x ?z) (above ?z ?y))))))";
    let d = domain(src);
    assert!(d.unsupported.is_empty());
    let [r] = d.derived.as_slice() else { panic!("one derived rule: {:?}", d.derived) };
    assert_eq!(r.head.name.as_str(), "above");
    let params: Vec<_> = r.head.parameters.iter().map(|p| (p.name.as_str(), p.ty.names()[0].as_str())).collect();
    assert_eq!(params, [("x", "block"), ("y", "object")]);
    assert!(matches!(&r.condition, Condition::Or { parts, .. } if parts.len() == 2));
    let err = catplan_pddl::parse_domain("(define (domain d) (:derived p (q)))").unwrap_err();
    assert!(err.message.contains("a derived predicate `(name ?x - type ...)`"), "{}", err.message);
}

#[test]
fn problems() {
    let p = problem(
        "(define (problem P1) (:domain D) (:objects a b - block c)\n\
         (:init (on a b) (not (on b a)) (= (total-cost) 0) (at 5 (on c a)))\n\
         (:goal (and (on b a))) (:metric minimize (total-cost)) (:constraints (always (on a b))))",
    );
    assert_eq!(p.name.original(), "P1");
    assert_eq!(p.domain.as_str(), "d");
    assert_eq!(names(&p.objects), [("a", vec!["block"]), ("b", vec!["block"]), ("c", vec!["object"])]);
    assert!(matches!(&p.init[0], InitElement::Atom(a) if a.args.len() == 2));
    assert!(matches!(&p.init[1], InitElement::Not { .. }));
    assert!(matches!(&p.init[2], InitElement::FunctionValue { value, .. } if value.text() == "0"));
    assert!(matches!(&p.init[3], InitElement::Unsupported(u) if u.kind == UnsupportedKind::TimedInitialLiteral));
    let metric = p.metric.unwrap();
    assert_eq!(metric.optimization, Optimization::Minimize);
    assert!(matches!(metric.expr, NumExpr::Function(ref f) if f.name.as_str() == "total-cost"));
    assert_eq!(p.unsupported[0].kind, UnsupportedKind::Constraints);
}

#[test]
fn at_with_an_object_is_an_ordinary_atom() {
    let p = problem("(define (problem p) (:domain d) (:init (at truck1 depot)))");
    assert!(matches!(&p.init[0], InitElement::Atom(a) if a.predicate.as_str() == "at"));
}

#[test]
fn parse_file_tells_domains_from_problems() {
    assert!(matches!(parse_file("(define (domain d))"), Ok(PddlFile::Domain(_))));
    assert!(matches!(parse_file("(define (problem p) (:domain d))"), Ok(PddlFile::Problem(_))));
}

#[test]
fn comments_and_byte_order_mark() {
    let d = domain("\u{feff}; header\n(define ; here\n (domain d) ; (:types t)\n)");
    assert!(d.types.is_empty());
}

// ----- Errors --------------------------------------------------------------------------------

#[test]
fn missing_close_of_an_action() {
    check_error(
        "(define (domain d)\n  (:action a\n    :parameters (?x)\n    :effect (not (p ?x))\n)",
        ErrorKind::Unclosed,
        5,
        2,
        "expected `)` to close `(define` opened at line 1, column 1, found end of input \
         (is `(:action` opened at line 2, column 3 missing a `)`? the `)` at line 5, column 1 closes it)",
    );
}

#[test]
fn extra_element_in_a_list() {
    check_error(
        "(define (domain d)\n (:action a :parameters (?x) :precondition (not (p ?x) (q ?x))))",
        ErrorKind::Unexpected,
        2,
        56,
        "expected `)` to close `(not` opened at line 2, column 44, found `(q ...)`",
    );
}

#[test]
fn keyword_inside_a_condition() {
    check_error(
        "(define (domain d)\n (:action a :precondition (and (p ?x) :effect (q ?x))))",
        ErrorKind::Unexpected,
        2,
        39,
        "expected a condition `(...)` or `)` to close `(and` opened at line 2, column 27, found `:effect`",
    );
}

#[test]
fn unknown_action_field() {
    check_error(
        "(define (domain d)\n (:action a :params (?x)))",
        ErrorKind::Unexpected,
        2,
        13,
        "expected `:parameters`, `:precondition` or `:effect`, or `)` to close `(:action` opened at line 2, column 2, found `:params`",
    );
}

#[test]
fn parameters_must_be_variables() {
    check_error(
        "(define (domain d) (:predicates (p x)))",
        ErrorKind::Unexpected,
        1,
        36,
        "expected a variable such as `?x` or `)` to close `(p` opened at line 1, column 33, found `x`",
    );
}

#[test]
fn dash_without_type() {
    check_error(
        "(define (domain d) (:types a - ))",
        ErrorKind::Unexpected,
        1,
        32,
        "expected a type name or `(either ...)` after `-`, found `)`",
    );
}

#[test]
fn unknown_section() {
    check_error(
        "(define (domain d) (:foo))",
        ErrorKind::Unexpected,
        1,
        21,
        "unknown domain section `:foo`: expected `:requirements`, `:types`, `:constants`, \
         `:predicates`, `:functions`, `:action`, `:derived` or `:durative-action`",
    );
}

#[test]
fn duplicates() {
    check_error(
        "(define (domain d) (:predicates) (:predicates))",
        ErrorKind::Duplicate,
        1,
        34,
        "duplicate `(:predicates` section: it may appear only once",
    );
    check_error(
        "(define (domain d) (:action a :effect () :effect ()))",
        ErrorKind::Duplicate,
        1,
        42,
        "duplicate `:effect` in `(:action a`",
    );
}

#[test]
fn missing_value() {
    check_error(
        "(define (domain d) (:action a :precondition))",
        ErrorKind::Unexpected,
        1,
        44,
        "expected a value after `:precondition`, found `)`",
    );
}

#[test]
fn variables_in_the_initial_state() {
    check_error(
        "(define (problem p) (:domain d) (:init (p ?x)))",
        ErrorKind::Unexpected,
        1,
        43,
        "expected an object name or `)` to close `(p` opened at line 1, column 40, found `?x`",
    );
}

#[test]
fn problem_without_domain() {
    check_error(
        "(define (problem p) (:init))",
        ErrorKind::UnexpectedEnd,
        1,
        28,
        "expected `(:domain NAME)` in `(define (problem p`, found none",
    );
}

#[test]
fn unbalanced_and_misplaced_input() {
    check_error("(define (domain d)))", ErrorKind::UnmatchedClose, 1, 20, "unexpected `)` with no matching `(`");
    check_error(
        "(define (domain d)) (foo)",
        ErrorKind::Unexpected,
        1,
        21,
        "expected end of input after the `(define` list, found `(foo ...)`",
    );
    check_error("foo", ErrorKind::Unexpected, 1, 1, "expected `(define`, found `foo`");
    check_error("  ; nothing\n", ErrorKind::UnexpectedEnd, 2, 1, "expected `(define`, found end of input");
    check_error(
        "(define (domain d) (:predicates (p ?x)",
        ErrorKind::Unclosed,
        1,
        39,
        "expected `)` to close `(:predicates` opened at line 1, column 20, found end of input",
    );
}

#[test]
fn truncated_files_report_the_unclosed_list() {
    check_error(
        "(define (problem p)",
        ErrorKind::Unclosed,
        1,
        20,
        "expected `)` to close `(define` opened at line 1, column 1, found end of input",
    );
    check_error(
        "(define (domain d)\n  (:action a :precondition",
        ErrorKind::Unclosed,
        2,
        27,
        "expected `)` to close `(:action` opened at line 2, column 3, found end of input",
    );
}

#[test]
fn domain_and_problem_are_not_interchangeable() {
    let err = parse_domain("(define (problem p) (:domain d))").unwrap_err();
    assert_eq!(err.message, "expected `(domain NAME)`, found `(problem`: this is a problem file, not a domain");
    let err = parse_problem("(define (domain d))").unwrap_err();
    assert_eq!(err.message, "expected `(problem NAME)`, found `(domain`: this is a domain file, not a problem");
}

#[test]
fn effects_must_be_atoms_or_effect_forms() {
    check_error(
        "(define (domain d) (:action a :effect (not p)))",
        ErrorKind::Unexpected,
        1,
        44,
        "expected an atom `(p ?x ...)` after `(not`, found `p`",
    );
    check_error(
        "(define (domain d) (:action a :effect (p ?x (f))))",
        ErrorKind::Unexpected,
        1,
        45,
        "expected a term (a name or a `?variable`) or `)` to close `(p` opened at line 1, column 39, found `(f ...)`",
    );
    check_error(
        "(define (domain d) (:action a :effect (and (or (p)))))",
        ErrorKind::Unexpected,
        1,
        45,
        "expected a predicate name or `and`, `not`, `forall`, `when`, `increase` after `(`, found `or`",
    );
}

#[test]
fn too_deep_nesting_is_an_error() {
    let src = format!("(define (domain d) (:action a :precondition {}", "(not ".repeat(10_000));
    let err = parse_domain(&src).unwrap_err();
    assert_eq!(err.kind, ErrorKind::TooDeep);
}

#[test]
fn lexer_errors_have_positions() {
    check_error(
        "(define (domain d)\n  (:predicates (p ? x)))",
        ErrorKind::InvalidToken,
        2,
        19,
        "expected a name after `?`",
    );
}
