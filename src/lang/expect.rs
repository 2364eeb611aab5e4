//! Turns pest's "expected one of these rules" into words a Soar user knows ("expected `-->`",
//! "expected a variable like `<s>`"), names what was found instead, and adds a hint for the
//! slips people make most.

use super::ast::Span;
use super::diagnostic::Diagnostic;
use super::parser::Rule;
use super::prescan::token_at;
use super::remap::Remap;
use pest::error::{Error, ErrorVariant, InputLocation};

/// What a rule stands for in a message, or `None` for rules that are never worth naming.
fn words_for(rule: Rule) -> Option<&'static str> {
    use Rule::*;
    Some(match rule {
        right_arrow => "`-->`",
        production_name | name_word => "the production's name",
        production_flag | documentation => "a flag like `:o-support`",
        lhs
        | cond
        | conds_for_one_id
        | negated_conds_for_one_id
        | conjunctive_negation
        | cond_group => "a condition like `(<s> ^attribute value)`",
        id_test => "an identifier test like `<s>`",
        attr_value_tests | up_arrow => "`^attribute`",
        attr_path | attr_test => "an attribute after `^`",
        value_test | test | simple_test | relational_test | single_test => "a value or test",
        conjunctive_test => "`{` for a conjunctive test",
        disjunction_test | less_less => "`<<`",
        greater_greater => "`>>` to end the `<<` list",
        constant | sym_constant | int_constant | float_constant | bar_string => "a constant",
        variable => "a variable like `<x>`",
        relation => "a test like `<>` or `>`",
        plus => "`+`",
        minus => "`-`",
        period => "`.`",
        comma => "`,`",
        lparen => "`(`",
        rparen => "`)`",
        lbrace => "`{`",
        rbrace => "`}`",
        rhs | rhs_action => "an action like `(<s> ^attribute value)`",
        make_action => "a variable like `<s>` starting the action",
        attr_value_make => "`^attribute value`",
        rhs_attr_path | rhs_path_step => "an attribute after `^`",
        value_make | rhs_value => "a value",
        preference_specifier
        | naturally_unary_preference
        | binary_preference
        | forced_unary_preference
        | unary_pref_op
        | binary_pref_op => "a preference (`+ - ! ~ > < =`)",
        function_call | function_call_body | function_name => "a function name",
        EOI => "the end of the production",
        _ => return None,
    })
}

fn join_alternatives(mut items: Vec<&'static str>) -> String {
    items.dedup();
    let mut seen = Vec::new();
    for i in items {
        if !seen.contains(&i) {
            seen.push(i);
        }
    }
    match seen.len() {
        0 => "something else".to_string(),
        1 => seen[0].to_string(),
        n => format!("{} or {}", seen[..n - 1].join(", "), seen[n - 1]),
    }
}

/// The last tokens that start before `at`, most recent last (at most `n`).
fn tokens_before(text: &str, at: usize, n: usize) -> Vec<(usize, &str)> {
    let mut i = 0;
    let mut out: Vec<(usize, &str)> = Vec::new();
    while let Some((start, t)) = token_at(text, i) {
        if start >= at {
            break;
        }
        if out.len() == n {
            out.remove(0);
        }
        out.push((start, t));
        i = start + t.len().max(1);
    }
    out
}

/// A diagnostic for a pest parse error in `text` (a production body).
pub(crate) fn describe(e: &Error<Rule>, text: &str, remap: &Remap) -> Diagnostic {
    let pos = match e.location {
        InputLocation::Pos(p) => p,
        InputLocation::Span((s, _)) => s,
    };
    let positives: Vec<Rule> = match &e.variant {
        ErrorVariant::ParsingError { positives, .. } => positives.clone(),
        ErrorVariant::CustomError { .. } => Vec::new(),
    };
    if std::env::var_os("SOAR_PEST_DEBUG").is_some() {
        eprintln!("pest positives at {pos}: {positives:?}");
    }
    let found = token_at(text, pos);
    let (at, found_text) = match found {
        Some((at, t)) => (at, format!("`{t}`")),
        None => (
            text.trim_end().len(),
            "the end of the production".to_string(),
        ),
    };
    let len = found.map(|(_, t)| t.len()).unwrap_or(0);
    let span = remap.span(Span::new(at, at + len));
    let has = |r: Rule| positives.contains(&r);
    let tok = found.map(|(_, t)| t).unwrap_or("");

    let before = tokens_before(text, at, 2);
    let prev = before.last().map(|t| t.1).unwrap_or("");
    let prev2 = if before.len() == 2 { before[0].1 } else { "" };
    // the common slips first
    if prev == "^" || has(Rule::attr_test) || has(Rule::rhs_path_step) || has(Rule::attr_path) {
        return Diagnostic::error(
            "lang::missing-attribute",
            span,
            format!("expected an attribute after `^`, found {found_text}"),
        )
        .with_label("attribute expected here")
        .with_help("write `^name value`; to test a variable attribute write `^<a>`");
    }
    if prev == "." {
        return Diagnostic::error(
            "lang::missing-attribute",
            span,
            format!("expected an attribute after `.`, found {found_text}"),
        )
        .with_label("attribute expected here")
        .with_help("a path is written `^a.b.c` with no space before the dots");
    }
    if has(Rule::production_name) {
        return Diagnostic::error(
            "lang::missing-name",
            span,
            format!("expected the production's name, found {found_text}"),
        )
        .with_label("name expected here")
        .with_help("a production starts with its name: `sp {my-rule (state <s> ...) --> ...}`");
    }
    if has(Rule::right_arrow) && !tok.is_empty() {
        let help = if tok.starts_with('(') || tok.starts_with('-') || tok.starts_with('{') {
            "conditions come before `-->` and actions after it"
        } else {
            "each condition is `(<id> ^attribute value ...)`; the conditions end at `-->`"
        };
        return Diagnostic::error(
            "lang::expected-arrow",
            span,
            format!("expected a condition or `-->`, found {found_text}"),
        )
        .with_label("not a condition")
        .with_help(help);
    }
    if tok == "^" && matches!(prev, "(" | "state" | "impasse") && !has(Rule::rhs_value) {
        return Diagnostic::error(
            "lang::missing-id",
            span,
            "expected an identifier test like `<s>` before the first `^`",
        )
        .with_label("identifier expected here")
        .with_help("write `(state <s> ^attribute value)` or `(<o> ^attribute value)`");
    }
    if tok == "^" && prev2 == "(" && !prev.starts_with('<') && has(Rule::rhs_value) {
        let (pstart, _) = before[1];
        let pspan = remap.span(Span::new(pstart, pstart + prev.len()));
        let d = if super::functions::lookup(prev).is_some() {
            Diagnostic::error(
                "lang::bad-action",
                span,
                format!("`^` inside the call `({prev} ...)`: a function's arguments are values"),
            )
            .with_label("not a value")
            .with_help(format!("to make a working-memory element write `(<s> ^attribute value)`; to call `{prev}` write `({prev} <value> ...)`"))
        } else {
            Diagnostic::error(
                "lang::bad-action",
                pspan,
                format!("an action must start with a variable like `<s>`, found `{prev}`"),
            )
            .with_label("not a variable")
            .with_help(format!("write `(<{prev}> ^attribute value)`; a function call is written `(name arguments...)`"))
        };
        return d;
    }
    if prev2 == "^" && (has(Rule::rhs_value) || has(Rule::value_make)) {
        return Diagnostic::error(
            "lang::missing-value",
            span,
            format!("expected a value for `^{prev}`, found {found_text}"),
        )
        .with_label("value expected here")
        .with_help(format!(
            "every `^attribute` on the right-hand side needs a value, e.g. `^{prev} <x>` or `^{prev} 1`; preferences come after the value"
        ));
    }
    if matches!(prev, "<>" | "<" | ">" | "<=" | ">=" | "=" | "<=>") && !has(Rule::rhs_value) {
        return Diagnostic::error(
            "lang::missing-value",
            span,
            format!("expected a value to compare with after `{prev}`, found {found_text}"),
        )
        .with_label("value expected here")
        .with_help(format!("write e.g. `{prev} 3` or `{prev} <x>`"));
    }
    if has(Rule::make_action) && !tok.starts_with('<') && tok != "(" {
        return Diagnostic::error(
            "lang::bad-action",
            span,
            format!("expected a variable like `<s>` or a function name, found {found_text}"),
        )
        .with_label("an action starts with a variable or a function")
        .with_help("write `(<s> ^attribute value)` or a call such as `(write |text|)`");
    }
    let mut words: Vec<&'static str> = positives.iter().filter_map(|&r| words_for(r)).collect();
    if words.is_empty() {
        words.push("something else");
    }
    let expected = join_alternatives(words);
    let mut d = Diagnostic::error(
        "lang::syntax",
        span,
        format!("expected {expected}, found {found_text}"),
    )
    .with_label(format!("expected {expected}"));
    if tok == "^" && (has(Rule::rhs_value) || has(Rule::value_make)) {
        d = d.with_help("every `^attribute` on the right-hand side needs a value");
    } else if tok == "-->" {
        d = d.with_help("a production has only one `-->`");
    } else if tok.starts_with('"') {
        d = d.with_help(
            "only the documentation string after the name is written in double quotes; quote constants as `|...|`",
        );
    }
    d
}
