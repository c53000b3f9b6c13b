//! Goal relevance: which ground actions the relaxation needs to build (see
//! [`relevant_bindings`]).

use super::goal_absence::GoalAbsence;
use super::{tops, Forbidden, RuleParts};
use crate::problem::Problem;
use catplan_core::{CSet, HomId, ObId, Part, Rule, UNDEF};

/// A relevant-fact template: the facts of type `ob` whose hom `h` points at the universe
/// element `x`, for each `(h, x)` in `cons` (no constraint: every fact of the type); their
/// presence is relevant, or with `absent` their absence (a negative condition's fact).
#[derive(Clone, Debug, PartialEq)]
struct Template {
    ob: ObId,
    cons: Vec<(HomId, Part)>,
    absent: bool,
}

impl Template {
    /// Whether every fact this one describes is described by `other` too.
    fn within(&self, other: &Template) -> bool {
        self.ob == other.ob && self.absent == other.absent && other.cons.iter().all(|x| self.cons.contains(x))
    }
}

/// A partial match of a rule's precondition: `(object type, L part, universe element)`.
pub(super) type Binding = Vec<(ObId, Part, Part)>;

/// Templates beyond this many stop the analysis; every rule is then treated as relevant
/// (correct, only slower).
const MAX_TEMPLATES: usize = 10_000;

/// Assigns element `e` to part `p` of type `o` (queueing it); `false` if `p` has another.
fn assign(det: &mut [Vec<Part>], stack: &mut Vec<(ObId, Part)>, o: ObId, p: Part, e: Part) -> bool {
    match det[o.idx()][p as usize] {
        UNDEF => {
            det[o.idx()][p as usize] = e;
            stack.push((o, p));
            true
        }
        v => v == e,
    }
}

/// Extends a partial assignment of `pattern`'s parts to universe elements along the homs
/// (`x ↦ e` forces `x.h ↦ e.h`). `None` when two paths force different elements on one part.
fn propagate(pattern: &CSet, u: &CSet, seeds: &[(ObId, Part, Part)]) -> Option<Vec<Vec<Part>>> {
    let s = pattern.schema();
    let mut det: Vec<Vec<Part>> = s.obs().map(|o| vec![UNDEF; pattern.n_parts(o) as usize]).collect();
    let mut stack = Vec::new();
    for &(o, p, e) in seeds {
        if !assign(&mut det, &mut stack, o, p, e) {
            return None;
        }
    }
    while let Some((o, p)) = stack.pop() {
        let e = det[o.idx()][p as usize];
        for &h in s.homs_out(o) {
            let (q, v) = (pattern.subpart(p, h), u.subpart(e, h));
            if q != UNDEF && v != UNDEF && !assign(&mut det, &mut stack, s.hom(h).codom, q, v) {
                return None;
            }
        }
    }
    Some(det)
}

/// The template of a pattern's top part: its type, with the homs whose targets are determined.
fn template_of(pattern: &CSet, det: &[Vec<Part>], o: ObId, p: Part) -> Template {
    let s = pattern.schema();
    let cons = s
        .homs_out(o)
        .iter()
        .filter_map(|&h| {
            let q = pattern.subpart(p, h);
            (q != UNDEF).then(|| det[s.hom(h).codom.idx()][q as usize]).filter(|&v| v != UNDEF).map(|v| (h, v))
        })
        .collect();
    Template { ob: o, cons, absent: false }
}

/// The template of the fact a single-fact NAC forbids: its type, with the legs whose targets
/// are determined.
fn absence_template(det: &[Vec<Part>], fb: &Forbidden) -> Template {
    let cons = fb
        .legs
        .iter()
        .filter_map(|&(h, c, x)| Some(det[c.idx()][x as usize]).filter(|&v| v != UNDEF).map(|v| (h, v)))
        .collect();
    Template { ob: fb.ob, cons, absent: true }
}

/// The seeds a rule's precondition gets from regressing a template through its part `p`: a
/// part it creates (`p` in `R`, for a presence) or deletes (`p` in `L`, for an absence).
fn regress(rule: &Rule, t: &Template, p: Part) -> Vec<(ObId, Part, Part)> {
    let s = rule.lhs().schema();
    t.cons
        .iter()
        .filter_map(|&(h, x)| {
            let c = s.hom(h).codom;
            if t.absent {
                return Some((c, rule.lhs().subpart(p, h), x));
            }
            let y = rule.rhs().subpart(p, h);
            rule.glue().parts(c).find(|&k| rule.r().at(c, k) == y).map(|k| (c, rule.l().at(c, k), x))
        })
        .collect()
}

/// Goal relevance (backward, lifted): per rule, the partial matches ([`Binding`]s) that a
/// ground action must extend to be worth grounding; an empty binding admits every match, no
/// binding at all means the rule is never grounded.
///
/// Relevant facts are described by [`Template`]s. The goal's templates are its top parts
/// with every hom whose target the pins determine (a pinned part matches the one initial
/// element with its label; a determined part determines what its homs point at), and the
/// absences of the facts its `forbid` blocks forbid ([`super::goal_absence`]). A rule
/// regresses a template `(o, C)` through each part `p` of type `o` it creates: for each
/// `(h, x)` in `C` with `p.h` a kept part, that kept part must match `x`; the binding is
/// everything this determines in the precondition `L`, and the templates of `L`'s top parts
/// under it are relevant in turn. To a fixpoint.
///
/// Negative conditions that the relaxation keeps ([`super::negation`]) make absences
/// relevant too: each binding also gives the templates of the facts its NACs forbid, marked
/// `absent`, and an absence regresses through each part of its type a rule deletes (the
/// deleted part's legs are `L` parts, which must match the template's targets). The absence
/// of a derived fact (`derived[ob]`) is achieved by its derivations failing ([`super::axioms`]):
/// it regresses through the parts of its type a derivation adds, as a presence does, and makes
/// the derivation's top parts relevant both present and absent, and its NACs' facts both
/// absent and present.
///
/// Why this keeps the heuristics right. The sweep gives the goal fact the cost of its
/// cheapest relaxed derivation, and a derivation uses only actions that add, directly or
/// through a chain of preconditions, a precondition of the goal: the backward-relevant
/// actions. Each of those extends some binding: by induction along the chain, a relevant fact
/// matches a template (the goal's preconditions do by construction; a fact that action `a`
/// creates through part `p` has `f.h` = the image of `p.h`, which for a kept `p.h` is the
/// match's image of that part, so `a`'s match agrees with the regressed binding, and `a`'s
/// preconditions match the regressed templates since their determined homs are computed
/// from the same match). So dropping the others leaves the goal's cost, and every relaxed
/// plan of it, unchanged: hmax stays admissible, hadd and hFF are what they were, and an
/// infinite value still proves a dead end, because forward reachability within the relevant
/// actions reaches every relevant fact the full closure reaches (a relevant fact's achiever is
/// itself relevant). Facts of real states that no relevant action creates are unknown to the
/// universe and ignored, which is sound for the same reason. Templates are an
/// over-approximation (attributes and non-kept targets are not tracked), which only costs
/// speed; past [`MAX_TEMPLATES`] every rule counts as relevant.
///
/// Rules that write a number the relaxation tracks (`writers`, see [`super::numeric`]) are
/// grounded at every match: a numeric condition of any relevant action may need them, and
/// templates do not follow values. Their preconditions are relevant in turn.
pub(super) fn relevant_bindings(
    problem: &Problem,
    parts: &[RuleParts],
    u: &CSet,
    (writers, derived): (&[bool], &[bool]),
    absences: &[GoalAbsence],
) -> Vec<Vec<Binding>> {
    let s = &problem.schema;
    let all = || problem.rules.iter().map(|_| vec![Vec::new()]).collect();
    // Goal templates from the pins.
    let gp = &problem.goal.pattern;
    let mut seeds = Vec::new();
    for pin in &problem.goal.pins {
        let mut hits = u.parts(pin.ob).filter(|&e| u.label(pin.ob, e) == Some(pin.label.as_str()));
        if let (Some(e), None) = (hits.next(), hits.next()) {
            seeds.push((pin.ob, pin.part, e));
        }
    }
    let Some(gdet) = propagate(gp, u, &seeds) else { return all() };
    let mut templates: Vec<Template> = Vec::new();
    let add_template = |templates: &mut Vec<Template>, t: Template| {
        // Skip a template that an existing one (fewer constraints, all shared) subsumes.
        if !templates.iter().any(|other| t.within(other)) {
            templates.push(t);
        }
    };
    for (o, p) in tops(gp) {
        add_template(&mut templates, template_of(gp, &gdet, o, p));
    }
    for a in absences {
        add_template(&mut templates, Template { ob: a.ob(), cons: a.known_legs(u, &gdet), absent: true });
    }
    let mut bindings: Vec<Vec<Binding>> = problem.rules.iter().map(|_| Vec::new()).collect();
    for (ri, rule) in problem.rules.iter().enumerate().filter(|&(ri, _)| writers[ri]) {
        bindings[ri].push(Vec::new());
        let Some(det) = propagate(rule.lhs(), u, &[]) else { continue };
        for &(to, tp) in &parts[ri].tops {
            add_template(&mut templates, template_of(rule.lhs(), &det, to, tp));
        }
    }
    let mut i = 0;
    while i < templates.len() {
        if templates.len() > MAX_TEMPLATES {
            return all();
        }
        let t = templates[i].clone();
        i += 1;
        let derived_absence = t.absent && derived.get(t.ob.idx()) == Some(&true);
        for (ri, rule) in problem.rules.iter().enumerate() {
            let through: Vec<Part> = if t.absent && !derived_absence {
                parts[ri].deleted.iter().filter(|d| d.0 == t.ob).map(|d| d.1).collect()
            } else {
                parts[ri].added.iter().filter(|a| a.0 == t.ob).map(|a| a.1).collect()
            };
            for p in through {
                let as_presence = Template { absent: false, ..t.clone() };
                let seeds = regress(rule, if derived_absence { &as_presence } else { &t }, p);
                let Some(det) = propagate(rule.lhs(), u, &seeds) else { continue };
                let b: Binding = s
                    .obs()
                    .flat_map(|ob| rule.lhs().parts(ob).map(move |x| (ob, x)))
                    .filter(|&(ob, x)| det[ob.idx()][x as usize] != UNDEF)
                    .map(|(ob, x)| (ob, x, det[ob.idx()][x as usize]))
                    .collect();
                if bindings[ri].contains(&b) {
                    continue;
                }
                bindings[ri].push(b);
                for &(to, tp) in &parts[ri].tops {
                    let present = template_of(rule.lhs(), &det, to, tp);
                    if derived_absence {
                        add_template(&mut templates, Template { absent: true, ..present.clone() });
                    }
                    add_template(&mut templates, present);
                }
                for fb in &parts[ri].forbidden {
                    let absent = absence_template(&det, fb);
                    if derived_absence {
                        add_template(&mut templates, Template { absent: false, ..absent.clone() });
                    }
                    add_template(&mut templates, absent);
                }
            }
        }
    }
    // An empty binding admits every match: the others add nothing.
    for bs in &mut bindings {
        if bs.iter().any(|b| b.is_empty()) {
            *bs = vec![Vec::new()];
        }
    }
    bindings
}
