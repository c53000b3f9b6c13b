//! IPC plan files: one ground action `(pick-up a)` a line, then `; cost = N (unit cost)`.
//!
//! This is the format Fast Downward writes and VAL's `Validate` reads. The reader also accepts
//! the variants planners commonly write: several steps on a line, a time stamp `0.000:` before
//! a step, a duration `[1]` after it, and other `;` comments.

use std::fmt::Write;

use crate::ast::Name;
use crate::error::{ErrorKind, ParseError};
use crate::span::{LineIndex, Span};

/// A sequential plan: its steps in order, and the cost its trailer states.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Plan {
    /// The ground actions in order.
    pub steps: Vec<PlanStep>,
    /// The cost from the `; cost = N (...)` trailer, if there is one.
    pub cost: Option<PlanCost>,
}

/// One ground action of a plan, `(name arg1 arg2 ...)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlanStep {
    /// The action's name.
    pub action: Name,
    /// The objects the parameters are bound to, in order.
    pub args: Vec<Name>,
    /// From `(` to `)` (empty for steps made with [`PlanStep::new`]).
    pub span: Span,
}

/// The `; cost = N (unit cost)` trailer of a plan file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PlanCost {
    /// The total cost.
    pub value: u64,
    /// Whether every action costs one.
    pub kind: CostKind,
}

/// Whether a plan's cost counts steps or sums action costs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CostKind {
    /// `(unit cost)`: every action costs 1, so the cost is the number of steps.
    Unit,
    /// `(general cost)`: the sum of the actions' costs.
    General,
}

impl PlanStep {
    /// Returns the step `(action args...)`, with empty spans.
    pub fn new<S: AsRef<str>>(action: &str, args: &[S]) -> PlanStep {
        PlanStep {
            action: Name::new(action, Span::default()),
            args: args.iter().map(|a| Name::new(a.as_ref(), Span::default())).collect(),
            span: Span::default(),
        }
    }
}

impl Plan {
    /// Returns a plan of `steps` whose trailer states unit cost, the number of steps.
    pub fn with_unit_cost(steps: Vec<PlanStep>) -> Plan {
        let value = steps.len() as u64;
        Plan { steps, cost: Some(PlanCost { value, kind: CostKind::Unit }) }
    }
}

/// Returns the text of a plan file: one step a line, then the cost trailer if any.
///
/// # Examples
///
/// ```
/// use catplan_pddl::{write_plan, Plan, PlanStep};
/// let plan = Plan::with_unit_cost(vec![
///     PlanStep::new("unstack", &["b", "a"]),
///     PlanStep::new("put-down", &["b"]),
/// ]);
/// assert_eq!(write_plan(&plan), "(unstack b a)\n(put-down b)\n; cost = 2 (unit cost)\n");
/// ```
pub fn write_plan(plan: &Plan) -> String {
    let mut out = String::new();
    for step in &plan.steps {
        out.push('(');
        out.push_str(step.action.original());
        for a in &step.args {
            out.push(' ');
            out.push_str(a.original());
        }
        out.push_str(")\n");
    }
    if let Some(cost) = plan.cost {
        let kind = match cost.kind {
            CostKind::Unit => "unit cost",
            CostKind::General => "general cost",
        };
        let _ = writeln!(out, "; cost = {} ({kind})", cost.value);
    }
    out
}

/// Reads a plan file.
///
/// # Errors
///
/// A [`ParseError`] for text outside comments that is not a step `(name args...)`, or a step
/// with a nested list or no action name.
pub fn parse_plan(src: &str) -> Result<Plan, ParseError> {
    let index = LineIndex::new(src);
    let error = |kind, span, message: String| Err(ParseError::new(kind, message, span, &index));
    let mut plan = Plan { steps: Vec::new(), cost: None };
    let mut line_start = 0;
    for line in src.split_inclusive('\n') {
        let this_start = line_start;
        line_start += line.len();
        let (code, comment) = match line.find(';') {
            Some(i) => (&line[..i], Some(&line[i..])),
            None => (line, None),
        };
        if let Some(cost) = comment.and_then(cost_trailer) {
            plan.cost = Some(cost);
        }
        let mut pos = 0;
        let bytes = code.as_bytes();
        loop {
            while pos < bytes.len() && (bytes[pos] as char).is_ascii_whitespace() {
                pos += 1;
            }
            if pos >= bytes.len() {
                break;
            }
            // A time stamp `0.000:` before the step.
            if bytes[pos].is_ascii_digit() {
                let stamp_end =
                    code[pos..].find(|c: char| !(c.is_ascii_digit() || c == '.')).map_or(code.len(), |i| pos + i);
                if code[stamp_end..].starts_with(':') {
                    pos = stamp_end + 1;
                    continue;
                }
            }
            // A duration `[1.000]` after the step.
            if bytes[pos] == b'[' {
                match code[pos..].find(']') {
                    Some(i) => {
                        pos += i + 1;
                        continue;
                    }
                    None => {
                        let at = this_start + pos;
                        return error(
                            ErrorKind::Unclosed,
                            Span::new(at, at + 1),
                            "expected `]` to close the duration `[`".to_string(),
                        );
                    }
                }
            }
            if bytes[pos] != b'(' {
                let at = this_start + pos;
                let end = code[pos..].find(char::is_whitespace).map_or(code.len(), |i| pos + i);
                return error(
                    ErrorKind::Unexpected,
                    Span::new(at, this_start + end),
                    format!("expected a plan step `(action ...)`, found `{}`", &code[pos..end]),
                );
            }
            let open = this_start + pos;
            let Some(close) = code[pos..].find(')').map(|i| pos + i) else {
                return error(
                    ErrorKind::Unclosed,
                    Span::empty(this_start + code.trim_end().len()),
                    format!(
                        "expected `)` to close the plan step `(` opened at {}, found end of line",
                        index.line_col(open)
                    ),
                );
            };
            let inner = &code[pos + 1..close];
            if let Some(i) = inner.find('(') {
                let at = open + 1 + i;
                return error(
                    ErrorKind::Unexpected,
                    Span::new(at, at + 1),
                    "expected an object name or `)` in a plan step, found `(`".to_string(),
                );
            }
            let mut words = Vec::new();
            let mut word_start = None;
            for (i, c) in inner.char_indices().chain(std::iter::once((inner.len(), ' '))) {
                match (c.is_whitespace(), word_start) {
                    (false, None) => word_start = Some(i),
                    (true, Some(s)) => {
                        let at = open + 1;
                        words.push(Name::new(&inner[s..i], Span::new(at + s, at + i)));
                        word_start = None;
                    }
                    _ => {}
                }
            }
            let mut words = words.into_iter();
            let Some(action) = words.next() else {
                return error(
                    ErrorKind::Unexpected,
                    Span::new(open, this_start + close + 1),
                    "expected an action name after `(`, found `)`".to_string(),
                );
            };
            plan.steps.push(PlanStep { action, args: words.collect(), span: Span::new(open, this_start + close + 1) });
            pos = close + 1;
        }
    }
    Ok(plan)
}

/// Reads `; cost = N (unit cost)` or `; cost = N (general cost)`.
fn cost_trailer(comment: &str) -> Option<PlanCost> {
    let rest = comment.trim_start_matches(';').trim_start();
    let rest = rest.strip_prefix("cost")?.trim_start().strip_prefix('=')?;
    let rest = rest.trim_start();
    let digits_end = rest.find(|c: char| !c.is_ascii_digit()).unwrap_or(rest.len());
    let value = rest[..digits_end].parse().ok()?;
    let kind = match rest[digits_end..].trim() {
        "(unit cost)" => CostKind::Unit,
        _ => CostKind::General,
    };
    Some(PlanCost { value, kind })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_fast_downward_output() {
        let plan = parse_plan("(pick-up a)\n(stack a b)\n; cost = 2 (unit cost)\n").unwrap();
        assert_eq!(plan.steps.len(), 2);
        assert_eq!(plan.steps[1].action.as_str(), "stack");
        let args: Vec<_> = plan.steps[1].args.iter().map(Name::as_str).collect();
        assert_eq!(args, ["a", "b"]);
        assert_eq!(plan.steps[1].span, Span::new(12, 23));
        assert_eq!(plan.cost, Some(PlanCost { value: 2, kind: CostKind::Unit }));
    }

    #[test]
    fn reads_time_stamps_durations_and_several_steps_a_line() {
        let plan = parse_plan("; a comment\n0.000: (A B) [1.000]\n1: (c)(d e)\n").unwrap();
        let names: Vec<_> = plan.steps.iter().map(|s| s.action.as_str()).collect();
        assert_eq!(names, ["a", "c", "d"]);
        assert_eq!(plan.steps[0].action.original(), "A");
        assert_eq!(plan.cost, None);
    }

    #[test]
    fn general_cost() {
        let plan = parse_plan("(a)\n; cost = 17 (general cost)").unwrap();
        assert_eq!(plan.cost, Some(PlanCost { value: 17, kind: CostKind::General }));
    }

    #[test]
    fn write_then_read_is_identity_up_to_spans() {
        let plan = Plan::with_unit_cost(vec![PlanStep::new("pick-up", &["a"]), PlanStep::new("noop", &[] as &[&str])]);
        let text = write_plan(&plan);
        assert_eq!(text, "(pick-up a)\n(noop)\n; cost = 2 (unit cost)\n");
        let mut back = parse_plan(&text).unwrap();
        for s in &mut back.steps {
            s.span = Span::default();
            s.action.clear_span();
            s.args.iter_mut().for_each(Name::clear_span);
        }
        assert_eq!(back, plan);
    }

    #[test]
    fn errors_point_at_the_mistake() {
        let err = parse_plan("(a b)\n(c d\n").unwrap_err();
        assert_eq!(err.kind, ErrorKind::Unclosed);
        assert_eq!((err.line, err.column), (2, 5));
        assert_eq!(
            err.message,
            "expected `)` to close the plan step `(` opened at line 2, column 1, found end of line"
        );
        let err = parse_plan("(a)\n  pick-up b\n").unwrap_err();
        assert_eq!((err.line, err.column), (2, 3));
        assert_eq!(err.message, "expected a plan step `(action ...)`, found `pick-up`");
        let err = parse_plan("(a (b))").unwrap_err();
        assert_eq!((err.line, err.column), (1, 4));
        let err = parse_plan("( )").unwrap_err();
        assert_eq!(err.message, "expected an action name after `(`, found `)`");
    }
}
