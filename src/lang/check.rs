//! The checks Soar makes before it adds a production (its reorderer and RHS parser), with
//! exact positions:
//! - every positive condition links to a state: identifiers that are never the value of
//!   another positive condition must be tested with `(state <s> ...)` (Soar's "root"
//!   variables), and every other condition must be reachable from them;
//! - at least one positive condition; variables in negations that are never bound
//!   positively are local to the negation, but relational tests there need bound referents;
//! - right-hand side: an unbound variable makes a new identifier, but used as the
//!   identifier of an action it must first be created as a value; function arguments must
//!   be bound; functions must be known, with the right number of arguments;
//! - binary preferences only on `^operator`; duplicate production names (a warning: the
//!   later one replaces the earlier, as in Soar).

use super::ast::*;
use super::diagnostic::{Diagnostic, FileId};
use super::directive::{Directive, ExciseTarget};
use super::functions::{self, Usage};
use super::load::{Loaded, LoadedItem};
use std::collections::{HashMap, HashSet};

/// Check everything a load produced: each production, and names across productions.
pub fn check(loaded: &Loaded) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let mut defined: HashMap<&str, (FileId, Span)> = HashMap::new();
    // productions with syntax errors are not checked again (one report per mistake)
    let broken: Vec<(FileId, usize)> = loaded
        .diagnostics
        .iter()
        .filter(|d| d.is_error())
        .map(|d| (d.file, d.span.start))
        .collect();
    for item in &loaded.items {
        match item {
            LoadedItem::Production {
                production: p,
                file,
            } => {
                let has_error = broken.iter().any(|&(f, at)| {
                    f == *file && p.span.start <= at && at < p.span.end.max(p.span.start + 1)
                });
                if !has_error {
                    out.extend(check_production(p, *file));
                }
                if let Some((f0, s0)) = defined.insert(&p.name, (*file, p.name_span)) {
                    let (line, _) = loaded.sources.line_col(f0, s0.start);
                    let place = if f0 == *file {
                        format!("line {line}")
                    } else {
                        format!("{}:{line}", loaded.sources.path(f0).display())
                    };
                    out.push(replaced(p, *file, &format!("the one at {place}")));
                }
            }
            // An excised production may be defined again without a warning. Whether the
            // name is loaded at all is the kernel's to say (`Agent::load`, an error as in
            // Soar): it alone sees the productions of the files loaded before this one.
            LoadedItem::Directive {
                directive: Directive::Excise(target),
                ..
            } => match target {
                ExciseTarget::Names(names) => {
                    for n in names {
                        defined.remove(n.as_str());
                    }
                }
                _ => defined.clear(),
            },
            LoadedItem::Directive {
                directive: Directive::IndifferentSelection(sel),
                file,
                span,
            } => {
                let given = [
                    sel.policy.is_some(),
                    sel.epsilon.is_some(),
                    sel.temperature.is_some(),
                    sel.numeric_indifferent_mode.is_some(),
                ];
                if given.iter().filter(|g| **g).count() > 1 {
                    out.push(
                        Diagnostic::warning(
                            "lang::one-option-per-command",
                            *span,
                            "Soar 9.6 refuses more than one option in one `indifferent-selection` \
                             command (\"takes only one option at a time\")",
                        )
                        .in_file(*file)
                        .with_label("cognicell applies each of these")
                        .with_help(
                            "write one command per option, e.g. `decide indifferent-selection \
                             --epsilon-greedy` and then `decide indifferent-selection --epsilon 0`, \
                             so that Soar loads the file too",
                        ),
                    );
                }
            }
            LoadedItem::Directive { .. } => {}
        }
    }
    out
}

/// Warn of each production of `loaded` that replaces one an earlier load put in the
/// agent: `earlier(name)` says where that one was defined ("path:line") while it is still
/// loaded. Within one load [`check`] warns of a second definition; this covers the first
/// definition of a name that earlier top-level files (`run a.soar b.soar`) loaded, unless
/// this load excises the name before defining it again.
pub fn redefinitions(loaded: &Loaded, earlier: impl Fn(&str) -> Option<String>) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let mut seen: HashSet<&str> = HashSet::new();
    let mut excised_all = false;
    for item in &loaded.items {
        match item {
            LoadedItem::Production {
                production: p,
                file,
            } => {
                if !seen.insert(&p.name) || excised_all {
                    continue;
                }
                if let Some(place) = earlier(&p.name) {
                    out.push(replaced(p, *file, &format!("the one loaded from {place}")));
                }
            }
            LoadedItem::Directive {
                directive: Directive::Excise(target),
                ..
            } => match target {
                ExciseTarget::Names(names) => seen.extend(names.iter().map(String::as_str)),
                _ => excised_all = true,
            },
            LoadedItem::Directive { .. } => {}
        }
    }
    out
}

/// The warning that definition `p` replaces `what` (an earlier definition of its name).
fn replaced(p: &Production, file: FileId, what: &str) -> Diagnostic {
    Diagnostic::warning(
        "lang::duplicate-production",
        p.name_span,
        format!("production `{}` is defined again", p.name),
    )
    .with_label("redefined here")
    .with_help(format!(
        "this definition replaces {what}, as in Soar; rename one of them if both are meant"
    ))
    .in_file(file)
}

/// Note in `places` where each production of `loaded` is defined ("path:line", the last
/// definition of a name), after forgetting the names it excises: what [`redefinitions`]
/// consults for the loads that follow.
pub fn note_definitions(places: &mut HashMap<String, String>, loaded: &Loaded) {
    for d in loaded.directives() {
        match d {
            Directive::Excise(ExciseTarget::Names(names)) => {
                for n in names {
                    places.remove(n);
                }
            }
            Directive::Excise(_) => places.clear(),
            _ => {}
        }
    }
    for (p, file) in loaded.productions() {
        let (line, _) = loaded.sources.line_col(file, p.name_span.start);
        let place = format!("{}:{line}", loaded.sources.path(file).display());
        places.insert(p.name.clone(), place);
    }
}

/// Check one production; diagnostics point into `file`.
pub fn check_production(p: &Production, file: FileId) -> Vec<Diagnostic> {
    let mut c = Checker {
        diags: Vec::new(),
        production: p,
    };
    let bound = c.lhs(&p.conditions);
    c.rhs(&p.actions, &bound);
    c.diags.into_iter().map(|d| d.in_file(file)).collect()
}

struct Checker<'p> {
    diags: Vec<Diagnostic>,
    production: &'p Production,
}

/// Variables of the equality parts of a test (what the test binds).
fn eq_vars<'t>(t: &'t Test, out: &mut Vec<&'t str>) {
    match t {
        Test::Var(v) | Test::Relation(Relation::Eq, Operand::Var(v)) => out.push(v),
        Test::Conjunction(ts) => ts.iter().for_each(|t| eq_vars(t, out)),
        _ => {}
    }
}

/// `(variable, relation test)` pairs of the non-equality relational parts of a test.
fn relational_refs<'t>(t: &'t Test, out: &mut Vec<(&'t str, &'t Test)>) {
    match t {
        Test::Relation(r, Operand::Var(v)) if *r != Relation::Eq => out.push((v, t)),
        Test::Conjunction(ts) => ts.iter().for_each(|t| relational_refs(t, out)),
        _ => {}
    }
}

/// A positive condition with one id and what it binds, after dotted paths are unrolled.
struct Link<'p> {
    ids: Vec<&'p str>,
    goal: bool,
    attr_vars: Vec<&'p str>,
    value_vars: Vec<&'p str>,
    span: Span,
}

/// The link a positive condition makes. A dotted path `^a.b.c <v>` is a chain of
/// conditions through fresh identifiers, so for linking its step attributes and values all
/// hang off the condition's own identifier. Negated attribute tests are negations, not links.
fn link<'p>(ids: &'p IdConditions) -> Link<'p> {
    let mut l = Link {
        ids: Vec::new(),
        goal: ids.goal != GoalTest::None,
        attr_vars: Vec::new(),
        value_vars: Vec::new(),
        span: ids.span,
    };
    eq_vars(&ids.id, &mut l.ids);
    for a in ids.attrs.iter().filter(|a| !a.negated) {
        a.path.iter().for_each(|t| eq_vars(t, &mut l.attr_vars));
        a.values
            .iter()
            .for_each(|v| eq_vars(&v.test, &mut l.value_vars));
    }
    l
}

impl<'p> Checker<'p> {
    fn err(&mut self, code: &'static str, span: Span, msg: String, label: &str, help: String) {
        self.diags.push(
            Diagnostic::error(code, span, msg)
                .with_label(label)
                .with_help(help),
        );
    }

    fn warn(&mut self, code: &'static str, span: Span, msg: String, label: &str, help: String) {
        self.diags.push(
            Diagnostic::warning(code, span, msg)
                .with_label(label)
                .with_help(help),
        );
    }

    /// Positive id-conditions at this level (groups flattened) and the other conditions.
    fn split<'c>(
        conds: &'c [Condition],
        pos: &mut Vec<&'c IdConditions>,
        other: &mut Vec<&'c Condition>,
    ) {
        for c in conds {
            match c {
                Condition::Positive(ids) => pos.push(ids),
                Condition::Group { conditions, .. } => Self::split(conditions, pos, other),
                _ => other.push(c),
            }
        }
    }

    /// Check the left-hand side; returns the variables it binds positively.
    fn lhs(&mut self, conds: &'p [Condition]) -> HashSet<&'p str> {
        let mut pos = Vec::new();
        let mut other = Vec::new();
        Self::split(conds, &mut pos, &mut other);
        let name = self.production.name.clone();
        if pos.is_empty() {
            let span = conds
                .first()
                .map(cond_span)
                .unwrap_or(self.production.name_span);
            self.err(
                "lang::no-positive-condition",
                span,
                format!("production `{name}` has no positive condition"),
                "only negated conditions",
                "a production needs at least one condition that must match, such as `(state <s> ^superstate nil)`".into(),
            );
            return HashSet::new();
        }
        let mut ls = Vec::new();
        for ids in &pos {
            if self.constant_id(ids) {
                ls.push(link(ids));
            }
        }
        self.connectivity(&ls);
        let mut bound: HashSet<&'p str> = HashSet::new();
        for l in &ls {
            bound.extend(l.ids.iter().copied());
            bound.extend(l.attr_vars.iter().copied());
            bound.extend(l.value_vars.iter().copied());
        }
        for ids in &pos {
            self.conjunctions(ids);
            self.positive_relations(ids, &bound);
        }
        self.negations(&pos, &other, &bound);
        bound
    }

    /// False (and an error) when the identifier field is a constant.
    fn constant_id(&mut self, ids: &IdConditions) -> bool {
        if let Test::Const(c) = &ids.id {
            self.err(
                "lang::constant-id",
                ids.span,
                format!(
                    "the identifier field holds the constant `{}`: this condition can never match",
                    constant_text(c)
                ),
                "constant in the id field",
                "start the condition with a variable: `(<x> ^attribute value)`".into(),
            );
            return false;
        }
        true
    }

    /// Every positive condition must be reachable from a `(state <s> ...)` condition: its
    /// identifier must be a state, or a value or attribute of a reachable condition.
    fn connectivity(&mut self, ls: &[Link<'p>]) {
        let mut bound: HashSet<&str> = HashSet::new();
        for l in ls.iter().filter(|l| l.goal) {
            bound.extend(l.ids.iter().copied());
        }
        if bound.is_empty() {
            let span = ls
                .first()
                .map(|l| l.span)
                .unwrap_or(self.production.name_span);
            self.err(
                "lang::no-state",
                span,
                "none of the conditions tests a state".into(),
                "expected `(state <s> ...)`",
                "the first condition is usually `(state <s> ...)`; every other condition hangs off it through values".into(),
            );
            return;
        }
        let mut done = vec![false; ls.len()];
        loop {
            let mut progress = false;
            for (i, l) in ls.iter().enumerate() {
                if !done[i] && l.ids.iter().any(|id| bound.contains(id)) {
                    done[i] = true;
                    progress = true;
                    bound.extend(l.ids.iter().copied());
                    bound.extend(l.attr_vars.iter().copied());
                    bound.extend(l.value_vars.iter().copied());
                }
            }
            if !progress {
                break;
            }
        }
        let elsewhere: HashSet<&str> = ls
            .iter()
            .flat_map(|l| l.value_vars.iter().chain(l.attr_vars.iter()).copied())
            .collect();
        for (i, l) in ls.iter().enumerate() {
            if done[i] {
                continue;
            }
            let Some(id) = l.ids.first().copied() else {
                self.err(
                    "lang::not-linked",
                    l.span,
                    "this condition has no identifier variable to link it to a state".into(),
                    "not reachable from a `(state ...)` condition",
                    "start the condition with a variable that is a value of another condition: `(<x> ^attribute value)`".into(),
                );
                continue;
            };
            let help = if elsewhere.contains(id) {
                format!(
                    "`<{id}>` is only reached from conditions that are not linked to a state either; link one of them, e.g. `(<s> ^thing <{id}>)`"
                )
            } else {
                format!(
                    "make `<{id}>` the value of a condition linked to the state, e.g. `(<s> ^thing <{id}>)`, or write `(state <{id}> ...)` if it is a state"
                )
            };
            self.err(
                "lang::not-linked",
                l.span,
                format!("condition on `<{id}>` is not linked to a state"),
                "not reachable from a `(state ...)` condition",
                help,
            );
        }
    }

    /// Soar keeps only one equality test in a conjunctive test.
    fn conjunctions(&mut self, ids: &IdConditions) {
        let mut tests: Vec<&Test> = vec![&ids.id];
        for a in &ids.attrs {
            tests.extend(a.path.iter());
            tests.extend(a.values.iter().map(|v| &v.test));
        }
        for t in tests {
            if let Test::Conjunction(ts) = t {
                let eqs = ts
                    .iter()
                    .filter(|t| {
                        matches!(
                            t,
                            Test::Var(_) | Test::Const(_) | Test::Relation(Relation::Eq, _)
                        )
                    })
                    .count();
                if eqs > 1 {
                    self.warn(
                        "lang::two-equality-tests",
                        ids.span,
                        "a conjunctive test `{ ... }` with two equality tests".into(),
                        "in this condition",
                        "Soar keeps one of them and ignores the other; use `{ <x> <> <y> }` or test the second value separately".into(),
                    );
                }
            }
        }
    }

    /// Soar ignores (with a warning) relational tests whose variable is never bound.
    fn positive_relations(&mut self, ids: &IdConditions, bound: &HashSet<&str>) {
        let mut refs = Vec::new();
        relational_refs(&ids.id, &mut refs);
        for a in ids.attrs.iter().filter(|a| !a.negated) {
            a.path.iter().for_each(|t| relational_refs(t, &mut refs));
            a.values
                .iter()
                .for_each(|v| relational_refs(&v.test, &mut refs));
        }
        for (v, _) in refs {
            if !bound.contains(v) {
                self.warn(
                    "lang::unbound-relation",
                    ids.span,
                    format!("the test against `<{v}>` is ignored: `<{v}>` is never bound"),
                    "relational test on an unbound variable",
                    format!("bind `<{v}>` in a positive condition, e.g. `(<s> ^limit <{v}>)`"),
                );
            }
        }
    }

    /// Relational tests in negations need variables bound outside them or positively inside.
    fn negations(
        &mut self,
        pos: &[&'p IdConditions],
        other: &[&'p Condition],
        bound: &HashSet<&'p str>,
    ) {
        // negated attribute tests of positive conditions are negations too
        for ids in pos {
            for a in ids.attrs.iter().filter(|a| a.negated) {
                let mut refs = Vec::new();
                a.path.iter().for_each(|t| relational_refs(t, &mut refs));
                a.values
                    .iter()
                    .for_each(|v| relational_refs(&v.test, &mut refs));
                self.negated_refs(refs, bound, a.span);
            }
        }
        for c in other {
            match c {
                Condition::Negative(ids) => {
                    let mut refs = Vec::new();
                    relational_refs(&ids.id, &mut refs);
                    for a in &ids.attrs {
                        a.path.iter().for_each(|t| relational_refs(t, &mut refs));
                        a.values
                            .iter()
                            .for_each(|v| relational_refs(&v.test, &mut refs));
                    }
                    self.negated_refs(refs, bound, ids.span);
                }
                Condition::Ncc { conditions, .. } => {
                    let mut inner_pos = Vec::new();
                    let mut inner_other = Vec::new();
                    Self::split(conditions, &mut inner_pos, &mut inner_other);
                    let mut inner_bound = bound.clone();
                    for ids in &inner_pos {
                        let mut v = Vec::new();
                        eq_vars(&ids.id, &mut v);
                        for a in ids.attrs.iter().filter(|a| !a.negated) {
                            a.path.iter().for_each(|t| eq_vars(t, &mut v));
                            a.values.iter().for_each(|x| eq_vars(&x.test, &mut v));
                        }
                        inner_bound.extend(v);
                    }
                    self.negations(&inner_pos, &inner_other, &inner_bound);
                }
                _ => {}
            }
        }
    }

    fn negated_refs(&mut self, refs: Vec<(&str, &Test)>, bound: &HashSet<&str>, span: Span) {
        for (v, _) in refs {
            if !bound.contains(v) {
                self.err(
                    "lang::unbound-negated-relation",
                    span,
                    format!("unbound variable `<{v}>` in a relational test of a negated condition"),
                    &format!("`<{v}>` is bound nowhere outside this negation"),
                    format!("bind `<{v}>` in a positive condition; inside a negation a relational test needs a value to compare with"),
                );
            }
        }
    }

    // ------------------------------------------------------------ right-hand side

    fn rhs(&mut self, actions: &'p [Action], lhs_bound: &HashSet<&'p str>) {
        for a in actions {
            match a {
                Action::Call(c) => self.function(c, Usage::Action),
                Action::Make(m) => {
                    self.values_in(&m.id);
                    for at in &m.attrs {
                        at.path.iter().for_each(|s| self.values_in(s));
                        for v in &at.values {
                            self.values_in(&v.value);
                            for p in &v.prefs {
                                if let Some(r) = &p.referent {
                                    self.values_in(r);
                                }
                            }
                        }
                        self.preferences(at);
                    }
                }
            }
        }
        self.rhs_bindings(actions, lhs_bound);
    }

    /// Check function calls inside a value.
    fn values_in(&mut self, v: &RhsValue) {
        if let RhsValue::Call(c) = v {
            self.function(c, Usage::Value);
        }
    }

    fn function(&mut self, c: &FunctionCall, used_as: Usage) {
        match functions::lookup(&c.name) {
            None => {
                let close = closest_function(&c.name);
                let help = match close {
                    Some(n) => format!(
                        "did you mean `{n}`? The supported functions are listed in `lang::functions::KNOWN`"
                    ),
                    None => format!(
                        "supported functions: {}",
                        functions::KNOWN
                            .iter()
                            .map(|f| f.name)
                            .collect::<Vec<_>>()
                            .join(" ")
                    ),
                };
                self.err(
                    "lang::unknown-function",
                    c.span,
                    format!("unknown right-hand-side function `{}`", c.name),
                    "not a known function",
                    help,
                );
            }
            Some(f) => {
                let n = c.args.len();
                if n < f.min_args || f.max_args.is_some_and(|m| n > m) {
                    let want = match f.max_args {
                        Some(m) if m == f.min_args => format!("{m}"),
                        Some(m) => format!("{} to {m}", f.min_args),
                        None => format!("at least {}", f.min_args),
                    };
                    self.err(
                        "lang::function-arguments",
                        c.span,
                        format!(
                            "`{}` takes {want} argument{}, found {n}",
                            f.name,
                            if want == "1" { "" } else { "s" }
                        ),
                        "wrong number of arguments",
                        format!("write `({}{})`", f.name, " <arg>".repeat(f.min_args)),
                    );
                }
                match (f.usage, used_as) {
                    (Usage::Action, Usage::Value) => self.err(
                        "lang::function-usage",
                        c.span,
                        format!("`{}` can only be a stand-alone action, not a value", f.name),
                        "used as a value",
                        format!(
                            "write `({} ...)` on its own, outside the `(<id> ^attr ...)`",
                            f.name
                        ),
                    ),
                    (Usage::Value, Usage::Action) => self.err(
                        "lang::function-usage",
                        c.span,
                        format!(
                            "`{}` computes a value and cannot be a stand-alone action",
                            f.name
                        ),
                        "stand-alone",
                        {
                            let call = format!("({}{})", f.name, " <arg>".repeat(f.min_args));
                            format!(
                                "use it as a value, e.g. `(<s> ^result {call})` or `(write {call})`"
                            )
                        },
                    ),
                    _ => {}
                }
            }
        }
        for a in &c.args {
            self.values_in(a);
        }
    }

    /// Binary preferences only for `^operator`; other attributes take only `+` and `-`.
    fn preferences(&mut self, at: &AttrMake) {
        let is_operator =
            matches!(at.path.last(), Some(RhsValue::Const(Constant::Symbol(s))) if s == "operator");
        if is_operator {
            return;
        }
        let attr = path_text(&at.path);
        for v in &at.values {
            for p in &v.prefs {
                if p.referent.is_some() {
                    self.err(
                        "lang::binary-preference",
                        at.span,
                        format!("binary preference on `^{attr}`: only operators take binary preferences"),
                        "binary preference here",
                        "binary preferences (`> <o2>`, `= 0.5`) compare operators; write them on `^operator`".into(),
                    );
                    return;
                }
                if !matches!(p.kind, PrefKind::Acceptable | PrefKind::Reject) {
                    self.warn(
                        "lang::ignored-preference",
                        at.span,
                        format!("Soar ignores this preference on `^{attr}`: only `+` and `-` apply to non-operator attributes"),
                        "ignored",
                        "remove the preference, or move it to `^operator`".into(),
                    );
                    return;
                }
            }
        }
    }

    /// Soar's RHS reordering: each action may run once its identifier is bound (by the LHS
    /// or as a value of an earlier action) and the arguments of its calls are bound.
    fn rhs_bindings(&mut self, actions: &'p [Action], lhs_bound: &HashSet<&'p str>) {
        let mut units: Vec<Unit> = Vec::new();
        let mut ph = 0usize;
        for (ai, a) in actions.iter().enumerate() {
            match a {
                Action::Call(c) => {
                    let mut need = Vec::new();
                    call_vars(c, &mut need);
                    units.push(Unit {
                        action: ai,
                        id: None,
                        need,
                        binds: Vec::new(),
                    });
                }
                Action::Make(m) => {
                    let id = match &m.id {
                        RhsValue::Var(v) => Some(v.clone()),
                        _ => None,
                    };
                    let mut base_need = Vec::new();
                    if let RhsValue::Call(c) = &m.id {
                        call_vars(c, &mut base_need);
                    }
                    for at in &m.attrs {
                        let mut cur = id.clone();
                        let steps = at.path.len();
                        for (si, step) in at.path.iter().enumerate() {
                            let mut need = base_need.clone();
                            let mut binds = Vec::new();
                            value_parts(step, &mut need, &mut binds);
                            if si + 1 < steps {
                                ph += 1;
                                let next = format!("#{ph}");
                                binds.push(next.clone());
                                units.push(Unit {
                                    action: ai,
                                    id: cur.clone(),
                                    need,
                                    binds,
                                });
                                cur = Some(next);
                            } else {
                                for v in &at.values {
                                    let mut need = need.clone();
                                    let mut binds = binds.clone();
                                    value_parts(&v.value, &mut need, &mut binds);
                                    for p in &v.prefs {
                                        if let Some(r) = &p.referent {
                                            value_parts(r, &mut need, &mut binds);
                                        }
                                    }
                                    units.push(Unit {
                                        action: ai,
                                        id: cur.clone(),
                                        need,
                                        binds,
                                    });
                                }
                            }
                        }
                    }
                }
            }
        }
        let mut bound: HashSet<String> = lhs_bound.iter().map(|s| s.to_string()).collect();
        let mut done = vec![false; units.len()];
        loop {
            let mut progress = false;
            for (
                i,
                Unit {
                    id, need, binds, ..
                },
            ) in units.iter().enumerate()
            {
                if done[i] {
                    continue;
                }
                let id_ok = id.as_ref().is_none_or(|v| bound.contains(v));
                if id_ok && need.iter().all(|v| bound.contains(v)) {
                    done[i] = true;
                    progress = true;
                    if let Some(v) = id {
                        bound.insert(v.clone());
                    }
                    bound.extend(binds.iter().cloned());
                }
            }
            if !progress {
                break;
            }
        }
        let mut reported: HashSet<usize> = HashSet::new();
        for (
            i,
            Unit {
                action: ai,
                id,
                need,
                ..
            },
        ) in units.iter().enumerate()
        {
            if done[i] || !reported.insert(*ai) {
                continue;
            }
            let span = action_span(&actions[*ai]);
            if let Some(v) = id
                .as_ref()
                .filter(|v| !bound.contains(*v) && !v.starts_with('#'))
            {
                self.err(
                    "lang::unbound-action-id",
                    span,
                    format!("`<{v}>` is the identifier of an action but is bound nowhere"),
                    "unbound identifier",
                    format!(
                        "test `<{v}>` in a positive condition (negated ones do not bind), or create it first as a value of another action: `(<s> ^thing <{v}>)`"
                    ),
                );
            } else if let Some(v) = need.iter().find(|v| !bound.contains(*v)) {
                self.err(
                    "lang::unbound-argument",
                    span,
                    format!("`<{v}>` is passed to a function but is bound nowhere"),
                    "unbound function argument",
                    format!(
                        "bind `<{v}>` in a positive condition before using it in a function call"
                    ),
                );
            }
        }
    }
}

/// One make (id ^attr value prefs) or call, as Soar's RHS reorderer sees it.
struct Unit {
    /// Index of the action it comes from.
    action: usize,
    /// The identifier it writes to (`None` for a stand-alone call).
    id: Option<String>,
    /// Variables that must be bound before it can run (function arguments).
    need: Vec<String>,
    /// Variables it binds (values that become new identifiers).
    binds: Vec<String>,
}

/// Variables a value needs bound (inside calls) and binds (a plain variable).
fn value_parts(v: &RhsValue, need: &mut Vec<String>, binds: &mut Vec<String>) {
    match v {
        RhsValue::Var(x) => binds.push(x.clone()),
        RhsValue::Call(c) => call_vars(c, need),
        RhsValue::Const(_) => {}
    }
}

fn call_vars(c: &FunctionCall, out: &mut Vec<String>) {
    for a in &c.args {
        match a {
            RhsValue::Var(v) => out.push(v.clone()),
            RhsValue::Call(inner) => call_vars(inner, out),
            RhsValue::Const(_) => {}
        }
    }
}

fn cond_span(c: &Condition) -> Span {
    match c {
        Condition::Positive(i) | Condition::Negative(i) => i.span,
        Condition::Ncc { span, .. } | Condition::Group { span, .. } => *span,
    }
}

fn action_span(a: &Action) -> Span {
    match a {
        Action::Make(m) => m.span,
        Action::Call(c) => c.span,
    }
}

fn constant_text(c: &Constant) -> String {
    match c {
        Constant::Symbol(s) => s.clone(),
        Constant::Int(i) => i.to_string(),
        Constant::Float(f) => crate::lang::print::float_text(*f),
    }
}

fn path_text(path: &[RhsValue]) -> String {
    path.iter()
        .map(|v| match v {
            RhsValue::Var(x) => format!("<{x}>"),
            RhsValue::Const(c) => constant_text(c),
            RhsValue::Call(c) => format!("({} ...)", c.name),
        })
        .collect::<Vec<_>>()
        .join(".")
}

/// The known function closest to `name` (edit distance at most 2).
fn closest_function(name: &str) -> Option<&'static str> {
    functions::KNOWN
        .iter()
        .map(|f| (edit_distance(name, f.name), f.name))
        .filter(|(d, _)| *d <= 2)
        .min()
        .map(|(_, n)| n)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur.push(sub.min(prev[j + 1] + 1).min(cur[j] + 1));
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lang::parse_str;

    fn codes(text: &str) -> Vec<&'static str> {
        let (items, diags) = parse_str(text);
        assert!(diags.is_empty(), "{diags:?}");
        let mut out = Vec::new();
        for i in &items {
            if let Item::Production(p) = i {
                out.extend(check_production(p, FileId(0)).into_iter().map(|d| d.code));
            }
        }
        out
    }

    /// The codes `check` gives a whole loaded text (commands too).
    fn load_codes(text: &str) -> Vec<&'static str> {
        let loaded = crate::lang::load::load_str("<test>", text, &Default::default());
        assert!(!loaded.has_errors(), "{:?}", loaded.diagnostics);
        check(&loaded).into_iter().map(|d| d.code).collect()
    }

    #[test]
    fn two_options_in_one_indifferent_selection_command_are_warned_of() {
        const W: &str = "lang::one-option-per-command";
        assert_eq!(
            load_codes("decide indifferent-selection --epsilon-greedy --epsilon 0"),
            [W]
        );
        assert_eq!(
            load_codes("indifferent-selection --softmax --numeric-indifferent-mode avg"),
            [W]
        );
        assert!(
            load_codes("indifferent-selection --epsilon-greedy\nindifferent-selection --epsilon 0")
                .is_empty()
        );
    }

    #[test]
    fn linked_productions_pass() {
        assert!(
            codes(
                "sp {a (state <s> ^b <b>) (<b> ^c <c>) (<c> ^d 1) --> (<s> ^e <new>) (<new> ^f 1)}"
            )
            .is_empty()
        );
        assert!(codes("sp {a (<b> ^c <c>) (state <s> ^b <b>) --> }").is_empty());
        assert!(
            codes("sp {a (state <s> ^b.c <c>) (<c> ^d 1) -(<x> ^y <z>) --> (write <c>)}")
                .is_empty()
        );
        assert!(codes("sp {a (state <s> ^superstate nil -^name) --> (<s> ^operator <o> + =) (<o> ^name init)}").is_empty());
    }

    #[test]
    fn disconnected_conditions_are_errors() {
        assert_eq!(
            codes("sp {a (state <s> ^b 1) (<x> ^c 2) --> }"),
            ["lang::not-linked"]
        );
        assert_eq!(codes("sp {a (<s> ^b 1) --> }"), ["lang::no-state"]);
        assert_eq!(
            codes("sp {a -(<s> ^b 1) --> }"),
            ["lang::no-positive-condition"]
        );
        assert!(codes("sp {a (state <s> ^<x> 1) (<x> ^c 2) --> }").is_empty());
        assert_eq!(
            codes("sp {a (state <s>) (<x> ^c <y>) (<y> ^d <x>) --> }"),
            ["lang::not-linked", "lang::not-linked"]
        );
    }

    #[test]
    fn rhs_rules() {
        assert_eq!(
            codes("sp {a (state <s>) --> (<x> ^b 1)}"),
            ["lang::unbound-action-id"]
        );
        assert!(codes("sp {a (state <s>) --> (<x> ^b 1) (<s> ^c <x>)}").is_empty());
        assert_eq!(
            codes("sp {a (state <s>) --> (<s> ^b (+ <y> 1))}"),
            ["lang::unbound-argument"]
        );
        assert_eq!(
            codes("sp {a (state <s>) --> (<s> ^b <x> > <y>)}"),
            ["lang::binary-preference"]
        );
        assert_eq!(
            codes("sp {a (state <s>) --> (<s> ^b <x> !)}"),
            ["lang::ignored-preference"]
        );
        assert_eq!(
            codes("sp {a (state <s>) --> (wirte |x|)}"),
            ["lang::unknown-function"]
        );
        assert_eq!(
            codes("sp {a (state <s>) --> (halt 1)}"),
            ["lang::function-arguments"]
        );
        assert_eq!(
            codes("sp {a (state <s>) --> (crlf)}"),
            ["lang::function-usage"]
        );
        assert!(
            codes(
                "sp {a (state <s> ^operator <o> + ^x <o2>) --> (<s> ^operator <o> > <o2>, = 0.5)}"
            )
            .is_empty()
        );
    }

    #[test]
    fn negations() {
        assert_eq!(
            codes("sp {a (state <s> -^foo { <> <bar> }) --> }"),
            ["lang::unbound-negated-relation"]
        );
        assert!(
            codes("sp {a (state <s> ^v <v>) -{ (<s> ^w <w>) (<w> ^x > <v>) } --> }").is_empty()
        );
        assert_eq!(
            codes("sp {a (state <s> ^v > <q>) --> }"),
            ["lang::unbound-relation"]
        );
    }

    #[test]
    fn closest_names() {
        assert_eq!(closest_function("wirte"), Some("write"));
        assert_eq!(closest_function("zzzzzzzz"), None);
    }
}
