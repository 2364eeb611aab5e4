//! A readable account of how a production sits in the network: the join order the
//! planner chose, the kind of each node, what it hashes on, and what it shares.

use super::RuleId;
use super::beta::Kind;
use super::cond::{Cond, Operand, Pattern, Rel, Rule, Test};
use super::network::Rete;
use crate::wm::{Symbol, Symbols};
use std::fmt::Write;

const FIELDS: [&str; 3] = ["id", "attr", "value"];

impl Rete {
    /// The production's nodes in join order, one per line: depth, kind (`join`, `neg`,
    /// `ncc`, `partner`, `p`), the condition, the hashed join tests, tokens in the node's
    /// memory and whether other productions share the node. For `print --internal`.
    pub fn describe(&self, rule: RuleId, syms: &Symbols) -> String {
        let Some(Some(p)) = self.prods.get(rule.0 as usize) else {
            return format!("no production with id {}\n", rule.0);
        };
        let mut out = String::new();
        let _ = writeln!(
            out,
            "sp {{{}}}: {} conditions, join order:",
            p.rule.name,
            p.rule.conds.len()
        );
        for step in &p.steps {
            let n = &self.nodes[step.node];
            let (kind, text) = match &n.kind {
                Kind::Join(_) => ("join", cond_text(&p.rule, &step.path, syms)),
                Kind::Neg(_) => ("neg", cond_text(&p.rule, &step.path, syms)),
                Kind::Ncc { .. } => ("ncc", cond_text(&p.rule, &step.path, syms)),
                Kind::Partner { .. } => ("partner", String::new()),
                Kind::Prod { .. } => ("p", p.rule.name.clone()),
            };
            let indent = "  ".repeat(step.nest as usize);
            let mut line = format!("{:>4} {indent}{kind:<7} {text}", n.depth);
            if !step.hash.is_empty() {
                let keys: Vec<String> = step
                    .hash
                    .iter()
                    .map(|&(f, v)| format!("{}={}", FIELDS[f as usize], var_name(&p.rule, v)))
                    .collect();
                let _ = write!(line, "  hash {}", keys.join(" "));
            }
            if matches!(n.kind, Kind::Join(_))
                && let Some(Cond::Pos(pat)) = cond_at(&p.rule, &step.path)
                && super::order::flag_test(pat, &self.flags)
            {
                // Why a cheap check sits at the end of its chain (see `order.rs`).
                line.push_str("  control flag");
            }
            let _ = write!(line, "  [{} tokens, {} made", n.count, n.made);
            if n.refs > 1 {
                let _ = write!(line, ", shared by {}", n.refs);
            }
            line.push(']');
            out.push_str(line.trim_end());
            out.push('\n');
        }
        out
    }
}

/// The condition at `path` (indices through conjunctive negations).
fn cond_at<'r>(rule: &'r Rule, path: &[u16]) -> Option<&'r Cond> {
    let mut conds = &rule.conds;
    let mut cond = None;
    for &i in path {
        let c = &conds[i as usize];
        cond = Some(c);
        if let Cond::Ncc(cs) = c {
            conds = cs;
        }
    }
    cond
}

/// The condition at `path` in Soar-like syntax.
fn cond_text(rule: &Rule, path: &[u16], syms: &Symbols) -> String {
    match cond_at(rule, path) {
        Some(Cond::Pos(p)) => pattern_text(p, rule, syms),
        Some(Cond::Neg(p)) => format!("-{}", pattern_text(p, rule, syms)),
        Some(Cond::Ncc(cs)) => format!("-{{ {} conditions }}", cs.len()),
        None => String::new(),
    }
}

/// A pattern in Soar syntax: `(state <s> ^attr {<> <x> <y>} +)`.
pub(crate) fn pattern_text(p: &Pattern, rule: &Rule, syms: &Symbols) -> String {
    let mut s = String::from("(");
    if p.id.iter().any(|t| matches!(t, Test::Goal)) {
        s.push_str("state ");
    } else if p.id.iter().any(|t| matches!(t, Test::Impasse)) {
        s.push_str("impasse ");
    }
    let id: Vec<&Test> =
        p.id.iter()
            .filter(|t| !matches!(t, Test::Goal | Test::Impasse))
            .collect();
    s.push_str(&field_text(&id, rule, syms));
    if !p.attr.is_empty() || !p.value.is_empty() {
        let attr: Vec<&Test> = p.attr.iter().collect();
        let attr = if attr.is_empty() {
            "*".to_string()
        } else {
            field_text(&attr, rule, syms)
        };
        let _ = write!(s, " ^{attr}");
        if !p.value.is_empty() {
            let value: Vec<&Test> = p.value.iter().collect();
            let _ = write!(s, " {}", field_text(&value, rule, syms));
        }
    }
    if p.acceptable {
        s.push_str(" +");
    }
    s.push(')');
    s
}

fn field_text(tests: &[&Test], rule: &Rule, syms: &Symbols) -> String {
    let parts: Vec<String> = tests.iter().map(|t| test_text(t, rule, syms)).collect();
    match parts.len() {
        0 => "*".to_string(),
        1 => parts.into_iter().next().unwrap_or_default(),
        _ => format!("{{{}}}", parts.join(" ")),
    }
}

fn test_text(t: &Test, rule: &Rule, syms: &Symbols) -> String {
    let operand = |o: &Operand| match o {
        Operand::Var(v) => var_name(rule, *v),
        Operand::Const(c) => sym(*c, syms),
    };
    match t {
        Test::Eq(o) => operand(o),
        Test::Rel(r, o) => format!("{} {}", rel_text(*r), operand(o)),
        Test::OneOf(cs) => {
            let cs: Vec<String> = cs.iter().map(|c| sym(*c, syms)).collect();
            format!("<< {} >>", cs.join(" "))
        }
        Test::Goal => "state".to_string(),
        Test::Impasse => "impasse".to_string(),
    }
}

/// A variable as written in Soar, `<name>` (the compiler may keep names without brackets).
fn var_name(rule: &Rule, v: super::cond::Var) -> String {
    match rule.var_names.get(v as usize) {
        Some(n) if n.starts_with('<') => n.clone(),
        Some(n) => format!("<{n}>"),
        None => format!("<#{v}>"),
    }
}

fn sym(c: Symbol, syms: &Symbols) -> String {
    syms.display(c).to_string()
}

fn rel_text(r: Rel) -> &'static str {
    match r {
        Rel::Ne => "<>",
        Rel::Lt => "<",
        Rel::Le => "<=",
        Rel::Gt => ">",
        Rel::Ge => ">=",
        Rel::SameType => "<=>",
    }
}
