//! `forall` blocks of a rule: each is elaborated as the rule extended by the block (the rule's
//! `keep`, `delete`, `add` and `nonmonic` clauses, then the block's clauses), and attached to
//! the rule with the embeddings of the rule's sides into the block's (each generator to
//! itself), which the core checks (E0252 where the block does not extend the rule).

use super::context::Cx;
use crate::ast::{self, BlockKind, RuleClause};
use crate::diagnostic::{codes, Diagnostic};
use catplan_core::{homomorphism, CSet, HomOptions, Rule};

/// The rule without its `forall` blocks.
pub(crate) fn base(r: &ast::Rule) -> ast::Rule {
    let clauses = r.clauses.iter().filter(|c| !matches!(c, RuleClause::Forall(_))).cloned().collect();
    ast::Rule { clauses, ..r.clone() }
}

/// The rule `base` extended by block `f`: its pattern blocks and `nonmonic` clauses, then the
/// block's clauses (so the block's `forbid`, `where` and `set` are the block's alone).
pub(crate) fn extended(base: &ast::Rule, f: &ast::ForallClause) -> ast::Rule {
    let inherited = base.clauses.iter().filter(|c| match c {
        RuleClause::Block(b) => b.kind != BlockKind::Forbid,
        RuleClause::Nonmonic(_) => true,
        _ => false,
    });
    let clauses = inherited.chain(&f.clauses).cloned().collect();
    ast::Rule { clauses, ..base.clone() }
}

/// Attaches the elaborated block `block` to `rule`; reports E0252 and returns `false` where
/// the block does not extend the rule.
pub(crate) fn attach(cx: &mut Cx<'_>, rule: &mut Rule, block: Rule, f: &ast::ForallClause) -> bool {
    let embed = |from: &CSet, to: &CSet| homomorphism(from, to, &HomOptions { labels: true, ..HomOptions::monic() });
    let maps = (embed(rule.lhs(), block.lhs()), embed(rule.glue(), block.glue()), embed(rule.rhs(), block.rhs()));
    let why = match maps {
        (Some(l), Some(k), Some(r)) => match rule.add_forall(block, l, k, r) {
            Ok(()) => return true,
            Err(e) => e.to_string(),
        },
        _ => {
            "the rule's pattern does not sit in the block's (an equation of the block merges what the rule keeps apart)"
                .to_string()
        }
    };
    let d = Diagnostic::error(
        codes::BAD_FORALL,
        format!("this `forall` block does not extend rule `{}`: {why}", rule.name),
        f.keyword_span,
        "here",
    )
    .with_help("a `forall` block adds new generators and facts about them; it may not identify the rule's own");
    cx.report(d);
    false
}
