//! From text to [`ast::Item`]s: split the file into commands, pre-scan and parse each
//! production body with the pest grammar (`grammar/soar.pest`), build the AST with spans,
//! and collect every problem as a [`Diagnostic`] while going on with the next command.

use super::ast::*;
use super::diagnostic::{Diagnostic, FileId};
use super::expect;
use super::fast;
use super::gp;
use super::prescan::prescan;
use super::remap::Remap;
use super::split::{RawCommand, RawWord, WordKind, split};
use pest::Parser;
use pest::iterators::Pair;

#[allow(missing_docs)]
pub mod grammar {
    /// The pest parser generated from `grammar/soar.pest`.
    #[derive(pest_derive::Parser)]
    #[grammar = "../grammar/soar.pest"]
    pub struct SoarParser;
}
pub use grammar::{Rule, SoarParser};

/// Parse a whole rule file: productions (with `gp` templates expanded) and commands, in file
/// order, plus every problem found. Diagnostics point into `FileId(0)`; use
/// [`parse_in_file`] to choose another id.
pub fn parse_str(text: &str) -> (Vec<Item>, Vec<Diagnostic>) {
    parse_in_file(text, FileId(0))
}

/// [`parse_str`] with diagnostics that point into `file`.
pub fn parse_in_file(text: &str, file: FileId) -> (Vec<Item>, Vec<Diagnostic>) {
    let (commands, mut diags) = split(text);
    let mut items = Vec::with_capacity(commands.len());
    for cmd in commands {
        command_items(cmd, &mut items, &mut diags);
    }
    for d in &mut diags {
        d.file = file;
    }
    diags.sort_by_key(|d| d.span.start);
    (items, diags)
}

/// Which parser [`parse_body_with`] uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodyParser {
    /// The hand-written fast parser alone (`None` means "not well formed").
    Fast,
    /// The pest grammar alone.
    Pest,
}

/// Parse one production body with one of the two parsers, after the pre-scan; for the
/// differential tests that keep the fast parser identical to the grammar.
pub fn parse_body_with(body: &str, which: BodyParser) -> (Option<Production>, Vec<Diagnostic>) {
    let remap = Remap::offset(0);
    let whole = Span::new(0, body.len());
    let mut diags = prescan(body, &|s, e| Span::new(s, e));
    if !diags.is_empty() {
        return (None, diags);
    }
    let p = match which {
        BodyParser::Fast => fast::parse(body, &remap, whole, &mut diags),
        BodyParser::Pest => pest_production(body, &remap, whole, &mut diags),
    };
    (p, diags)
}

/// Parse the body of one production (the text between the braces of `sp {...}`). Offsets
/// in spans and diagnostics are relative to `body`.
pub fn parse_production_body(body: &str) -> (Option<Production>, Vec<Diagnostic>) {
    let mut diags = Vec::new();
    let p = production(
        body,
        &Remap::offset(0),
        Span::new(0, body.len()),
        &mut diags,
    );
    (p, diags)
}

fn command_items(cmd: RawCommand, items: &mut Vec<Item>, diags: &mut Vec<Diagnostic>) {
    let name = cmd.words[0].text.as_str();
    match name {
        "sp" | "gp" => {
            let Some(body) = body_word(&cmd, diags) else {
                return;
            };
            let remap = match body.kind {
                WordKind::Quoted => Remap::from_pieces(body.pieces.clone()),
                _ => Remap::offset(body.span.start + 1),
            };
            if name == "sp" {
                if let Some(p) = production(&body.text, &remap, cmd.span, diags) {
                    items.push(Item::Production(p));
                }
            } else {
                match gp::expand(&body.text) {
                    Ok(expansions) => {
                        for (text, pieces) in expansions {
                            let pieces =
                                pieces.into_iter().map(|(g, o)| (g, remap.map(o))).collect();
                            if let Some(p) =
                                production(&text, &Remap::from_pieces(pieces), cmd.span, diags)
                            {
                                items.push(Item::Production(p));
                            }
                        }
                    }
                    Err(e) => diags.push(e.into_diagnostic(&remap)),
                }
            }
        }
        _ => items.push(Item::Command(Command {
            name: name.to_string(),
            args: cmd.words[1..]
                .iter()
                .map(|w| Word {
                    text: w.text.clone(),
                    span: w.span,
                })
                .collect(),
            span: cmd.span,
        })),
    }
}

/// The single body word of `sp`/`gp`, or a diagnostic.
fn body_word<'c>(cmd: &'c RawCommand, diags: &mut Vec<Diagnostic>) -> Option<&'c RawWord> {
    let name = &cmd.words[0].text;
    match cmd.words.len() {
        1 => {
            diags.push(
                Diagnostic::error(
                    "lang::missing-body",
                    cmd.words[0].span,
                    format!("`{name}` needs a production in braces"),
                )
                .with_label("nothing follows")
                .with_help(format!(
                    "write `{name} {{name (state <s> ...) --> (<s> ...)}}`; the `{{` must be on the same line as `{name}`"
                )),
            );
            None
        }
        2 if cmd.words[1].kind != WordKind::Bare => Some(&cmd.words[1]),
        _ if cmd.words[1].kind == WordKind::Bare => {
            diags.push(
                Diagnostic::error(
                    "lang::missing-body",
                    cmd.words[1].span,
                    format!("expected `{{` after `{name}`"),
                )
                .with_label("expected `{` here")
                .with_help(format!(
                    "a production is written `{name} {{name ... --> ...}}`"
                )),
            );
            None
        }
        _ => {
            let extra = &cmd.words[2];
            diags.push(
                Diagnostic::error(
                    "lang::extra-words",
                    extra.span,
                    format!("unexpected text after the `}}` that ends the `{name}`"),
                )
                .with_label("after the production")
                .with_help("the production ended at the previous `}`; look for an extra `}` inside it, or start the next command on its own line"),
            );
            None
        }
    }
}

/// Pre-scan, parse and build one production body.
fn production(
    text: &str,
    remap: &Remap,
    whole: Span,
    diags: &mut Vec<Diagnostic>,
) -> Option<Production> {
    let pre = prescan(text, &|s, e| remap.span(Span::new(s, e)));
    if !pre.is_empty() {
        diags.extend(pre);
        return None;
    }
    if let Some(p) = fast::parse(text, remap, whole, diags) {
        return Some(p);
    }
    pest_production(text, remap, whole, diags)
}

/// Parse a production body with the pest grammar only (the authority on the language; used
/// when the fast parser rejects a body, to say why, and by the differential tests).
fn pest_production(
    text: &str,
    remap: &Remap,
    whole: Span,
    diags: &mut Vec<Diagnostic>,
) -> Option<Production> {
    match SoarParser::parse(Rule::production_body, text) {
        Ok(mut pairs) => {
            let body = pairs.next()?;
            let mut b = Builder { remap, diags };
            Some(b.production(body, whole))
        }
        Err(e) => {
            diags.push(expect::describe(&e, text, remap));
            None
        }
    }
}

struct Builder<'a> {
    remap: &'a Remap,
    diags: &'a mut Vec<Diagnostic>,
}

pub(crate) fn is_identifier_like(s: &str) -> bool {
    let b = s.as_bytes();
    b.len() >= 2 && b[0].is_ascii_alphabetic() && b[1..].iter().all(u8::is_ascii_digit)
}

impl<'a> Builder<'a> {
    fn span(&self, p: &Pair<'_, Rule>) -> Span {
        let s = p.as_span();
        self.remap.span(Span::new(s.start(), s.end()))
    }

    fn production(&mut self, body: Pair<'_, Rule>, whole: Span) -> Production {
        let mut name = String::new();
        let mut name_span = whole;
        let mut doc = None;
        let mut flags = Vec::new();
        let mut conditions = Vec::new();
        let mut actions = Vec::new();
        for p in body.into_inner() {
            match p.as_rule() {
                Rule::production_name => {
                    name_span = self.span(&p);
                    name = self.production_name(p);
                }
                Rule::documentation => {
                    let q = p.into_inner().next().and_then(|q| q.into_inner().next());
                    doc = Some(unescape(q.map(|q| q.as_str()).unwrap_or("")));
                }
                Rule::production_flag => {
                    if let Some(f) = self.flag(&p) {
                        flags.push(f);
                    }
                }
                Rule::lhs => conditions = p.into_inner().map(|c| self.cond(c)).collect(),
                Rule::rhs => actions = p.into_inner().map(|a| self.rhs_action(a)).collect(),
                _ => {}
            }
        }
        Production {
            name,
            name_span,
            doc,
            flags,
            conditions,
            actions,
            span: whole,
        }
    }

    fn production_name(&mut self, p: Pair<'_, Rule>) -> String {
        let span = self.span(&p);
        let Some(inner) = p.into_inner().next() else {
            return String::new();
        };
        if inner.as_rule() == Rule::bar_string {
            return unescape(inner.into_inner().next().map(|s| s.as_str()).unwrap_or(""));
        }
        let name = inner.as_str().to_string();
        check_name(&name, span, self.diags);
        name
    }

    fn flag(&mut self, p: &Pair<'_, Rule>) -> Option<Flag> {
        flag_value(p.as_str(), self.span(p), self.diags)
    }

    // ------------------------------------------------------------ conditions

    fn cond(&mut self, p: Pair<'_, Rule>) -> Condition {
        let inner = p.into_inner().next().expect("cond has one child");
        let span = self.span(&inner);
        match inner.as_rule() {
            Rule::conjunctive_negation => Condition::Ncc {
                conditions: self.conds_in(inner),
                span,
            },
            Rule::cond_group => Condition::Group {
                conditions: self.conds_in(inner),
                span,
            },
            Rule::negated_conds_for_one_id => {
                let c = inner
                    .into_inner()
                    .find(|q| q.as_rule() == Rule::conds_for_one_id)
                    .expect("negation has a condition");
                let mut ids = self.conds_for_one_id(c);
                ids.span = span;
                Condition::Negative(ids)
            }
            _ => Condition::Positive(self.conds_for_one_id(inner)),
        }
    }

    fn conds_in(&mut self, p: Pair<'_, Rule>) -> Vec<Condition> {
        p.into_inner()
            .filter(|q| q.as_rule() == Rule::cond)
            .map(|q| self.cond(q))
            .collect()
    }

    fn conds_for_one_id(&mut self, p: Pair<'_, Rule>) -> IdConditions {
        let span = self.span(&p);
        let mut goal = GoalTest::None;
        let mut id = Test::Var(String::new());
        let mut attrs = Vec::new();
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::goal_test => {
                    goal = if q.as_str() == "state" {
                        GoalTest::State
                    } else {
                        GoalTest::Impasse
                    }
                }
                Rule::id_test => {
                    let t = q.into_inner().next().expect("id_test has a test");
                    id = self.test(t);
                }
                Rule::attr_value_tests => attrs.push(self.attr_value_tests(q)),
                _ => {}
            }
        }
        IdConditions {
            goal,
            id,
            attrs,
            span,
        }
    }

    fn attr_value_tests(&mut self, p: Pair<'_, Rule>) -> AttrTests {
        let span = self.span(&p);
        let mut negated = false;
        let mut path = Vec::new();
        let mut values = Vec::new();
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::minus => negated = true,
                Rule::attr_path => {
                    for step in q.into_inner().filter(|s| s.as_rule() == Rule::attr_test) {
                        let t = step.into_inner().next().expect("attr_test has a test");
                        path.push(self.test(t));
                    }
                }
                Rule::value_test => {
                    let mut it = q.into_inner();
                    let t = it.next().expect("value_test has a test");
                    let test = self.test(t);
                    values.push(ValueTest {
                        test,
                        acceptable: it.next().is_some(),
                    });
                }
                _ => {}
            }
        }
        AttrTests {
            negated,
            path,
            values,
            span,
        }
    }

    fn test(&mut self, p: Pair<'_, Rule>) -> Test {
        let inner = p.into_inner().next().expect("test has one child");
        match inner.as_rule() {
            Rule::conjunctive_test => Test::Conjunction(
                inner
                    .into_inner()
                    .filter(|q| q.as_rule() == Rule::simple_test)
                    .map(|q| self.simple_test(q))
                    .collect(),
            ),
            _ => self.simple_test(inner),
        }
    }

    fn simple_test(&mut self, p: Pair<'_, Rule>) -> Test {
        let inner = p.into_inner().next().expect("simple_test has one child");
        match inner.as_rule() {
            Rule::disjunction_test => Test::Disjunction(
                inner
                    .into_inner()
                    .filter(|q| q.as_rule() == Rule::constant)
                    .map(|q| self.constant(q))
                    .collect(),
            ),
            _ => {
                let mut relation = None;
                let mut single = None;
                for q in inner.into_inner() {
                    match q.as_rule() {
                        Rule::relation => relation = Some(relation_of(q.as_str())),
                        Rule::single_test => single = Some(q),
                        _ => {}
                    }
                }
                let single = single.expect("relational test has a value");
                let operand = self.single_test(single);
                match (relation, operand) {
                    (None, Operand::Var(v)) => Test::Var(v),
                    (None, Operand::Const(c)) => Test::Const(c),
                    (Some(r), o) => Test::Relation(r, o),
                }
            }
        }
    }

    fn single_test(&mut self, p: Pair<'_, Rule>) -> Operand {
        let inner = p.into_inner().next().expect("single_test has one child");
        match inner.as_rule() {
            Rule::variable => Operand::Var(var_name(inner.as_str())),
            _ => Operand::Const(self.constant(inner)),
        }
    }

    fn constant(&mut self, p: Pair<'_, Rule>) -> Constant {
        let span = self.span(&p);
        let inner = p.into_inner().next().expect("constant has one child");
        let s = inner.as_str();
        match inner.as_rule() {
            Rule::int_constant => int_value(s, span, self.diags),
            Rule::float_constant => float_value(s, span, self.diags),
            Rule::bar_string => Constant::Symbol(unescape(
                inner.into_inner().next().map(|q| q.as_str()).unwrap_or(""),
            )),
            _ => symbol_value(s, span, self.diags),
        }
    }

    // ------------------------------------------------------------ actions

    fn rhs_action(&mut self, p: Pair<'_, Rule>) -> Action {
        let span = self.span(&p);
        let inner = p
            .into_inner()
            .find(|q| matches!(q.as_rule(), Rule::make_action | Rule::function_call_body))
            .expect("rhs_action has a body");
        if inner.as_rule() == Rule::function_call_body {
            return Action::Call(self.function_call_body(inner, span));
        }
        let mut it = inner.into_inner();
        let id = RhsValue::Var(var_name(it.next().expect("make has an id").as_str()));
        let attrs = it.map(|q| self.attr_value_make(q)).collect();
        Action::Make(MakeAction { id, attrs, span })
    }

    fn attr_value_make(&mut self, p: Pair<'_, Rule>) -> AttrMake {
        let span = self.span(&p);
        let mut path = Vec::new();
        let mut values = Vec::new();
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::rhs_attr_path => {
                    for step in q
                        .into_inner()
                        .filter(|s| s.as_rule() == Rule::rhs_path_step)
                    {
                        let v = step.into_inner().next().expect("path step has a value");
                        path.push(self.rhs_value(v));
                    }
                }
                Rule::value_make => values.push(self.value_make(q)),
                _ => {}
            }
        }
        AttrMake { path, values, span }
    }

    fn value_make(&mut self, p: Pair<'_, Rule>) -> ValueMake {
        let mut value = None;
        let mut prefs = Vec::new();
        for q in p.into_inner() {
            match q.as_rule() {
                Rule::rhs_value => value = Some(self.rhs_value(q)),
                Rule::preference_specifier => prefs.push(self.preference(q)),
                _ => {}
            }
        }
        ValueMake {
            value: value.expect("value_make has a value"),
            prefs,
        }
    }

    fn preference(&mut self, p: Pair<'_, Rule>) -> PrefSpec {
        let inner = p.into_inner().next().expect("preference has a kind");
        let binary = inner.as_rule() == Rule::binary_preference;
        let mut kind = PrefKind::Acceptable;
        let mut referent = None;
        for q in inner.into_inner() {
            match q.as_rule() {
                Rule::unary_pref_op | Rule::binary_pref_op => kind = pref_kind(q.as_str()),
                Rule::rhs_value if binary => referent = Some(self.rhs_value(q)),
                _ => {}
            }
        }
        PrefSpec { kind, referent }
    }

    fn rhs_value(&mut self, p: Pair<'_, Rule>) -> RhsValue {
        let inner = p.into_inner().next().expect("rhs_value has one child");
        match inner.as_rule() {
            Rule::function_call => {
                let span = self.span(&inner);
                let body = inner
                    .into_inner()
                    .find(|q| q.as_rule() == Rule::function_call_body)
                    .expect("call has a body");
                RhsValue::Call(self.function_call_body(body, span))
            }
            Rule::variable => RhsValue::Var(var_name(inner.as_str())),
            _ => RhsValue::Const(self.constant(inner)),
        }
    }

    fn function_call_body(&mut self, p: Pair<'_, Rule>, span: Span) -> FunctionCall {
        let mut it = p.into_inner();
        let name = it
            .next()
            .map(|n| n.as_str().to_string())
            .unwrap_or_default();
        let args = it.map(|q| self.rhs_value(q)).collect();
        FunctionCall { name, args, span }
    }
}

/// Check a production name the way Soar does (it must read as a plain symbol).
pub(crate) fn check_name(name: &str, span: Span, diags: &mut Vec<Diagnostic>) {
    let problem = if is_identifier_like(name) {
        Some((
            format!("`{name}` cannot be a production name: Soar reads it as an identifier"),
            format!(
                "Soar rejects names made of one letter and digits (like `S1`); rename it, e.g. `{name}-rule` or `rule*{name}`"
            ),
        ))
    } else if name.starts_with('<') && name.ends_with('>') {
        Some((
            format!("`{name}` cannot be a production name: it is a variable"),
            "give the production a name first: `sp {my-rule (state <s> ...) --> ...}`".into(),
        ))
    } else if SoarParser::parse(Rule::int_constant, name).is_ok_and(|p| p.as_str() == name)
        || SoarParser::parse(Rule::float_constant, name).is_ok_and(|p| p.as_str() == name)
    {
        Some((
            format!("`{name}` cannot be a production name: it is a number"),
            format!("start the name with a letter, e.g. `rule-{name}`"),
        ))
    } else if name.starts_with(':') {
        Some((
            format!("the production has no name: `{name}` is a flag"),
            "write the name first: `sp {my-rule :o-support (state <s> ...) --> ...}`".into(),
        ))
    } else if name == "-->" {
        Some((
            "the production has no name and no conditions".into(),
            "write `sp {my-rule (state <s> ...) --> ...}`".into(),
        ))
    } else {
        None
    };
    if let Some((message, help)) = problem {
        diags.push(
            Diagnostic::error("lang::bad-name", span, message)
                .with_label("not a valid name")
                .with_help(help),
        );
    }
}

/// A production flag (`:o-support`, ...), or a diagnostic for an unknown one.
pub(crate) fn flag_value(text: &str, span: Span, diags: &mut Vec<Diagnostic>) -> Option<Flag> {
    Some(match text {
        ":o-support" => Flag::OSupport,
        ":i-support" => Flag::ISupport,
        ":default" => Flag::Default,
        ":interrupt" => Flag::Interrupt,
        ":chunk" => Flag::Chunk,
        ":template" => Flag::Template,
        other => {
            diags.push(
                Diagnostic::error(
                    "lang::unknown-flag",
                    span,
                    format!("unknown production flag `{other}`"),
                )
                .with_label("not a flag Soar knows")
                .with_help(
                    "the flags are :o-support :i-support :default :interrupt :chunk :template",
                ),
            );
            return None;
        }
    })
}

/// An integer token (64-bit, as in Soar).
pub(crate) fn int_value(s: &str, span: Span, diags: &mut Vec<Diagnostic>) -> Constant {
    match s.parse::<i64>() {
        Ok(v) => Constant::Int(v),
        Err(_) => {
            diags.push(
                Diagnostic::error(
                    "lang::bad-number",
                    span,
                    format!("integer `{s}` is too large"),
                )
                .with_label("does not fit in 64 bits")
                .with_help("Soar's integers are 64-bit; write a float or a |string| instead"),
            );
            Constant::Int(0)
        }
    }
}

/// A float token.
pub(crate) fn float_value(s: &str, span: Span, diags: &mut Vec<Diagnostic>) -> Constant {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => Constant::Float(v),
        _ => {
            diags.push(
                Diagnostic::error(
                    "lang::bad-number",
                    span,
                    format!("floating-point number `{s}` is out of range"),
                )
                .with_label("too large"),
            );
            Constant::Float(0.0)
        }
    }
}

/// A bare symbol, checked the way Soar's lexer reads it: `<x` is a variable missing its
/// `>`; a letter followed by digits is read as an identifier and becomes the constant with
/// the letter in upper case and the number normalised (`h01` → `H1`).
pub(crate) fn symbol_value(s: &str, span: Span, diags: &mut Vec<Diagnostic>) -> Constant {
    if s.starts_with('<') && !s.ends_with('>') {
        diags.push(
            Diagnostic::error(
                "lang::unclosed-variable",
                span,
                format!("variable `{s}` has no closing `>`"),
            )
            .with_label("missing `>`")
            .with_help(format!("write `{s}>`")),
        );
    } else if s.ends_with('>') && !s.starts_with('<') {
        diags.push(
            Diagnostic::warning(
                "lang::suspicious-constant",
                span,
                format!("suspicious constant `{s}`: it ends with `>` but does not start with `<`"),
            )
            .with_label("a variable needs `<` too")
            .with_help(format!("if a variable was meant, write `<{s}`")),
        );
    }
    if is_identifier_like(s) {
        match s[1..].parse::<u64>() {
            Ok(n) => {
                let letter = s.as_bytes()[0].to_ascii_uppercase() as char;
                return Constant::Symbol(format!("{letter}{n}"));
            }
            Err(_) => diags.push(
                Diagnostic::error(
                    "lang::bad-number",
                    span,
                    format!("`{s}` looks like an identifier whose number is too large"),
                )
                .with_label("number too large")
                .with_help("quote it as a string: `|...|`"),
            ),
        }
    }
    Constant::Symbol(s.to_string())
}

/// `<s>` → `s`: variables are stored without their angle brackets.
pub(crate) fn var_name(s: &str) -> String {
    s[1..s.len() - 1].to_string()
}

pub(crate) fn relation_of(s: &str) -> Relation {
    match s {
        "<>" => Relation::Ne,
        "<" => Relation::Lt,
        "<=" => Relation::Le,
        ">" => Relation::Gt,
        ">=" => Relation::Ge,
        "<=>" => Relation::SameType,
        _ => Relation::Eq,
    }
}

pub(crate) fn pref_kind(s: &str) -> PrefKind {
    match s {
        "-" => PrefKind::Reject,
        "!" => PrefKind::Require,
        "~" => PrefKind::Prohibit,
        ">" => PrefKind::Better,
        "<" => PrefKind::Worse,
        "=" => PrefKind::Indifferent,
        "&" => PrefKind::Parallel,
        _ => PrefKind::Acceptable,
    }
}

/// Undo backslash escapes of `|...|` and `"..."` (Soar keeps the escaped character).
pub(crate) fn unescape(s: &str) -> String {
    if !s.contains('\\') {
        return s.to_string();
    }
    let mut out = String::with_capacity(s.len());
    let mut chars = s.chars();
    while let Some(c) = chars.next() {
        if c == '\\' {
            if let Some(n) = chars.next() {
                out.push(n);
            }
        } else {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(text: &str) -> Production {
        let (items, diags) = parse_str(text);
        assert!(diags.is_empty(), "{diags:?}");
        match items.into_iter().next() {
            Some(Item::Production(p)) => p,
            other => panic!("not a production: {other:?}"),
        }
    }

    fn make(p: &Production, i: usize) -> &MakeAction {
        match &p.actions[i] {
            Action::Make(m) => m,
            Action::Call(c) => panic!("call {c:?}"),
        }
    }

    #[test]
    fn preferences_unary_binary_and_numeric() {
        let p = one(
            "sp {p (state <s> ^operator <o> + ^x <o2>) --> (<s> ^operator <o> + =, > ^operator <o> > <o2> ^operator <o> = 0.7)}",
        );
        let m = make(&p, 0);
        let kinds: Vec<_> = m.attrs[0].values[0]
            .prefs
            .iter()
            .map(|p| (p.kind, p.referent.is_some()))
            .collect();
        assert_eq!(
            kinds,
            [
                (PrefKind::Acceptable, false),
                (PrefKind::Indifferent, false),
                (PrefKind::Better, false)
            ]
        );
        assert_eq!(
            m.attrs[1].values[0].prefs[0].referent,
            Some(RhsValue::Var("o2".into()))
        );
        assert_eq!(
            m.attrs[2].values[0].prefs[0].referent,
            Some(RhsValue::Const(Constant::Float(0.7)))
        );
    }

    #[test]
    fn tests_and_constants_as_soar_reads_them() {
        let p = one(
            "sp {p (state <s> ^disk <i> { <> <i> <j> } ^v .5 -1.5e3 |a b| *yes* h1 ^a.b.<c> << x 2 >>) -(<j> ^size > 3) -{ (<s> ^q <q>) } { (<s> ^r 1) } --> }",
        );
        let Condition::Positive(c) = &p.conditions[0] else {
            panic!()
        };
        assert_eq!(c.goal, GoalTest::State);
        assert_eq!(c.attrs[0].values.len(), 2);
        assert_eq!(
            c.attrs[0].values[1].test,
            Test::Conjunction(vec![
                Test::Relation(Relation::Ne, Operand::Var("i".into())),
                Test::Var("j".into())
            ])
        );
        let vals: Vec<_> = c.attrs[1].values.iter().map(|v| v.test.clone()).collect();
        assert_eq!(
            vals,
            [
                Test::Const(Constant::Float(0.5)),
                Test::Const(Constant::Float(-1500.0)),
                Test::Const(Constant::Symbol("a b".into())),
                Test::Const(Constant::Symbol("*yes*".into())),
                Test::Const(Constant::Symbol("H1".into())),
            ]
        );
        assert_eq!(c.attrs[2].path.len(), 3);
        assert!(matches!(p.conditions[1], Condition::Negative(_)));
        assert!(matches!(p.conditions[2], Condition::Ncc { .. }));
        assert!(matches!(p.conditions[3], Condition::Group { .. }));
    }

    #[test]
    fn recovers_at_the_next_production() {
        let (items, diags) = parse_str(
            "sp {a (state <s> ^) --> }\nsp {b (state <s>) --> (write (crlf) |x|)}\nsrand 3\n",
        );
        assert_eq!(diags.len(), 1, "{diags:?}");
        assert_eq!(diags[0].code, "lang::missing-attribute");
        assert_eq!(items.len(), 2);
    }
}
