//! Writes domains and problems back to PDDL text.
//!
//! Names are written in their original spelling, numbers as they were written and
//! [`Unsupported`] constructs verbatim, so parsing the output gives the same tree up to spans.
//! The type `object` is left out where PDDL allows it (the last group of a typed list), so
//! untyped files stay untyped; function types are always written (`(total-cost) - number`). The writer does
//! not check names: a [`Name`] that is not a valid PDDL name gives text that does not parse.

use std::fmt::Write;

use crate::ast::*;

/// Returns the PDDL text of `domain`.
///
/// # Examples
///
/// ```
/// let src = "(define (domain d) (:predicates (p ?x)) \
///            (:action a :parameters (?x) :precondition (p ?x) :effect (not (p ?x))))";
/// let domain = catplan_pddl::parse_domain(src).unwrap();
/// let text = catplan_pddl::write_domain(&domain);
/// let again = catplan_pddl::parse_domain(&text).unwrap();
/// assert_eq!(domain.without_spans(), again.without_spans());
/// ```
pub fn write_domain(domain: &Domain) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "(define (domain {})", domain.name);
    requirements(&mut out, &domain.requirements);
    if !domain.types.is_empty() {
        let _ = writeln!(out, "  (:types {})", typed_list(&domain.types, "", "object"));
    }
    if !domain.constants.is_empty() {
        let _ = writeln!(out, "  (:constants {})", typed_list(&domain.constants, "", "object"));
    }
    if !domain.predicates.is_empty() {
        out.push_str("  (:predicates");
        for p in &domain.predicates {
            let _ = write!(out, "\n    {}", skeleton(&p.name, &p.parameters));
        }
        out.push_str(")\n");
    }
    if !domain.functions.is_empty() {
        out.push_str("  (:functions");
        for group in groups(&domain.functions, |f| &f.ty) {
            out.push_str("\n   ");
            for f in group.items {
                let _ = write!(out, " {}", skeleton(&f.name, &f.parameters));
            }
            // Always explicit: some planners need `(total-cost) - number`.
            let _ = write!(out, " - {}", ty(group.ty));
        }
        out.push_str(")\n");
    }
    for d in &domain.derived {
        let _ = write!(out, "  (:derived {} ", skeleton(&d.head.name, &d.head.parameters));
        condition(&mut out, &d.condition, 4);
        out.push_str(")\n");
    }
    for a in &domain.actions {
        action(&mut out, a);
    }
    for u in &domain.unsupported {
        let _ = writeln!(out, "  {}", u.text);
    }
    out.push_str(")\n");
    out
}

/// Returns the PDDL text of `problem`.
pub fn write_problem(problem: &Problem) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "(define (problem {})", problem.name);
    let _ = writeln!(out, "  (:domain {})", problem.domain);
    requirements(&mut out, &problem.requirements);
    if !problem.objects.is_empty() {
        out.push_str("  (:objects");
        for group in groups(&problem.objects, |o| &o.ty) {
            out.push_str("\n   ");
            for o in group.items {
                let _ = write!(out, " {}", o.name);
            }
            if !(group.is_last && is_default(group.ty, "object")) {
                let _ = write!(out, " - {}", ty(group.ty));
            }
        }
        out.push_str(")\n");
    }
    out.push_str("  (:init");
    for element in &problem.init {
        out.push_str("\n    ");
        match element {
            InitElement::Atom(a) => atom(&mut out, a),
            InitElement::Not { atom: a, .. } => {
                out.push_str("(not ");
                atom(&mut out, a);
                out.push(')');
            }
            InitElement::FunctionValue { function, value, .. } => {
                out.push_str("(= ");
                function_term(&mut out, function);
                let _ = write!(out, " {})", value.text());
            }
            InitElement::Unsupported(u) => out.push_str(&u.text),
        }
    }
    out.push_str(")\n");
    if let Some(goal) = &problem.goal {
        out.push_str("  (:goal ");
        condition(&mut out, goal, 2);
        out.push_str(")\n");
    }
    if let Some(metric) = &problem.metric {
        let _ = write!(out, "  (:metric {} ", metric.optimization.symbol());
        num_expr(&mut out, &metric.expr);
        out.push_str(")\n");
    }
    for u in &problem.unsupported {
        let _ = writeln!(out, "  {}", u.text);
    }
    out.push_str(")\n");
    out
}

/// Writes `(:requirements :a :b)` if there are any.
fn requirements(out: &mut String, requirements: &[Name]) {
    if requirements.is_empty() {
        return;
    }
    out.push_str("  (:requirements");
    for r in requirements {
        let _ = write!(out, " :{r}");
    }
    out.push_str(")\n");
}

fn action(out: &mut String, a: &Action) {
    let _ = write!(out, "  (:action {}", a.name);
    let _ = write!(out, "\n    :parameters ({})", typed_list(&a.parameters, "?", "object"));
    if let Some(pre) = &a.precondition {
        out.push_str("\n    :precondition ");
        condition(out, pre, 4);
    }
    if let Some(eff) = &a.effect {
        out.push_str("\n    :effect ");
        effect(out, eff, 4);
    }
    out.push_str(")\n");
}

/// Consecutive entries of a typed list that share a type.
struct Group<'a, T> {
    items: &'a [T],
    ty: &'a Type,
    is_last: bool,
}

/// Splits `items` into runs whose types are written the same.
fn groups<'a, T>(items: &'a [T], ty_of: impl Fn(&T) -> &Type) -> Vec<Group<'a, T>> {
    let mut out = Vec::new();
    let mut start = 0;
    while start < items.len() {
        let first = ty_of(&items[start]);
        let text = ty(first);
        let mut end = start + 1;
        while end < items.len() && ty(ty_of(&items[end])) == text {
            end += 1;
        }
        out.push(Group { items: &items[start..end], ty: first, is_last: end == items.len() });
        start = end;
    }
    out
}

/// Returns true if `t` is written exactly as the default type `default`.
fn is_default(t: &Type, default: &str) -> bool {
    matches!(t, Type::Name(n) if n.original() == default)
}

/// Returns `a b - t c` for a typed list; `prefix` is `?` for variables.
fn typed_list(entries: &[TypedName], prefix: &str, default: &str) -> String {
    let mut out = String::new();
    for group in groups(entries, |e| &e.ty) {
        for e in group.items {
            if !out.is_empty() {
                out.push(' ');
            }
            let _ = write!(out, "{prefix}{}", e.name);
        }
        if !(group.is_last && is_default(group.ty, default)) {
            let _ = write!(out, " - {}", ty(group.ty));
        }
    }
    out
}

fn ty(t: &Type) -> String {
    match t {
        Type::Name(n) => n.original().to_string(),
        Type::Either { types, .. } => {
            let mut out = String::from("(either");
            for n in types {
                let _ = write!(out, " {n}");
            }
            out.push(')');
            out
        }
    }
}

/// Returns `(name ?x - t ...)`.
fn skeleton(name: &Name, parameters: &[TypedName]) -> String {
    if parameters.is_empty() {
        format!("({name})")
    } else {
        format!("({name} {})", typed_list(parameters, "?", "object"))
    }
}

fn term(out: &mut String, t: &Term) {
    match t {
        Term::Name(n) => out.push_str(n.original()),
        Term::Variable(n) => {
            out.push('?');
            out.push_str(n.original());
        }
    }
}

fn atom(out: &mut String, a: &Atom) {
    out.push('(');
    out.push_str(a.predicate.original());
    for t in &a.args {
        out.push(' ');
        term(out, t);
    }
    out.push(')');
}

fn function_term(out: &mut String, f: &FunctionTerm) {
    out.push('(');
    out.push_str(f.name.original());
    for t in &f.args {
        out.push(' ');
        term(out, t);
    }
    out.push(')');
}

fn num_expr(out: &mut String, e: &NumExpr) {
    match e {
        NumExpr::Number(n) => out.push_str(n.text()),
        NumExpr::Function(f) => function_term(out, f),
        NumExpr::Arithmetic { op, args, .. } => {
            let _ = write!(out, "({}", op.symbol());
            for a in args {
                out.push(' ');
                num_expr(out, a);
            }
            out.push(')');
        }
    }
}

/// Writes `(head` then `parts` one per line at `indent + 2`, then `)`.
fn multiline<T>(out: &mut String, head: &str, parts: &[T], indent: usize, write_part: impl Fn(&mut String, &T, usize)) {
    let _ = write!(out, "({head}");
    if parts.len() <= 1 {
        for p in parts {
            out.push(' ');
            write_part(out, p, indent);
        }
    } else {
        for p in parts {
            out.push('\n');
            out.push_str(&" ".repeat(indent + 2));
            write_part(out, p, indent + 2);
        }
    }
    out.push(')');
}

fn variables(vars: &[TypedName]) -> String {
    format!("({})", typed_list(vars, "?", "object"))
}

/// Writes a condition; `indent` is the column of the line it starts on.
fn condition(out: &mut String, c: &Condition, indent: usize) {
    match c {
        Condition::And { parts, .. } => multiline(out, "and", parts, indent, condition),
        Condition::Or { parts, .. } => multiline(out, "or", parts, indent, condition),
        Condition::Not { condition: inner, .. } => {
            out.push_str("(not ");
            condition(out, inner, indent);
            out.push(')');
        }
        Condition::Imply { antecedent, consequent, .. } => {
            out.push_str("(imply ");
            condition(out, antecedent, indent);
            out.push(' ');
            condition(out, consequent, indent);
            out.push(')');
        }
        Condition::Exists { variables: vars, body, .. } => {
            let _ = write!(out, "(exists {} ", variables(vars));
            condition(out, body, indent);
            out.push(')');
        }
        Condition::Forall { variables: vars, body, .. } => {
            let _ = write!(out, "(forall {} ", variables(vars));
            condition(out, body, indent);
            out.push(')');
        }
        Condition::Atom(a) => atom(out, a),
        Condition::Equality { left, right, .. } => {
            out.push_str("(= ");
            term(out, left);
            out.push(' ');
            term(out, right);
            out.push(')');
        }
        Condition::Comparison { op, left, right, .. } => {
            let _ = write!(out, "({} ", op.symbol());
            num_expr(out, left);
            out.push(' ');
            num_expr(out, right);
            out.push(')');
        }
        Condition::Unsupported(u) => out.push_str(&u.text),
    }
}

/// Writes an effect; `indent` is the column of the line it starts on.
fn effect(out: &mut String, e: &Effect, indent: usize) {
    match e {
        Effect::And { parts, .. } => multiline(out, "and", parts, indent, effect),
        Effect::Add(a) => atom(out, a),
        Effect::Delete { atom: a, .. } => {
            out.push_str("(not ");
            atom(out, a);
            out.push(')');
        }
        Effect::Forall { variables: vars, body, .. } => {
            let _ = write!(out, "(forall {} ", variables(vars));
            effect(out, body, indent);
            out.push(')');
        }
        Effect::When { condition: c, effect: body, .. } => {
            out.push_str("(when ");
            condition(out, c, indent);
            out.push(' ');
            effect(out, body, indent);
            out.push(')');
        }
        Effect::Numeric { op, target, value, .. } => {
            let _ = write!(out, "({} ", op.symbol());
            function_term(out, target);
            out.push(' ');
            num_expr(out, value);
            out.push(')');
        }
    }
}
