//! The pretty-printer: an AST back to canonical Soar text, written so that parsing the
//! output gives the same AST (`parse(print(ast)) == ast`). Symbols that would read back
//! differently (spaces, special characters, `s1`-like words, `+`) are quoted as `|...|`;
//! floats always carry a decimal point; a forced-unary `=`, `>`, `<` or `&` before another
//! value gets the comma Soar's grammar needs.

use super::ast::*;
use super::prescan::is_constituent;
use std::fmt::Write;

/// Print a list of items, one per paragraph.
pub fn print_items(items: &[Item]) -> String {
    let mut out = String::new();
    for (i, item) in items.iter().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        match item {
            Item::Production(p) => out.push_str(&print_production(p)),
            Item::Command(c) => {
                out.push_str(&print_command(c));
                out.push('\n');
            }
        }
    }
    out
}

/// Print a command: its name and words, braced where a word has blanks or specials.
pub fn print_command(c: &Command) -> String {
    let mut out = c.name.clone();
    for w in &c.args {
        out.push(' ');
        let plain = !w.text.is_empty()
            && !w
                .text
                .chars()
                .any(|ch| ch.is_whitespace() || "{}\";#\\".contains(ch));
        if plain {
            out.push_str(&w.text);
        } else {
            let _ = write!(out, "{{{}}}", w.text);
        }
    }
    out
}

/// Print one production as `sp {...}` with a trailing newline.
pub fn print_production(p: &Production) -> String {
    let mut out = String::from("sp {");
    out.push_str(&name_text(&p.name));
    out.push('\n');
    if let Some(doc) = &p.doc {
        let _ = writeln!(out, "    \"{}\"", escape(doc, '"'));
    }
    for f in &p.flags {
        let _ = writeln!(out, "    {}", flag_text(*f));
    }
    for c in &p.conditions {
        out.push_str("    ");
        condition(&mut out, c, 4);
        out.push('\n');
    }
    out.push_str("-->\n");
    for a in &p.actions {
        out.push_str("    ");
        action(&mut out, a);
        out.push('\n');
    }
    out.push_str("}\n");
    out
}

fn flag_text(f: Flag) -> &'static str {
    match f {
        Flag::OSupport => ":o-support",
        Flag::ISupport => ":i-support",
        Flag::Default => ":default",
        Flag::Interrupt => ":interrupt",
        Flag::Chunk => ":chunk",
        Flag::Template => ":template",
    }
}

fn name_text(name: &str) -> String {
    if !name.is_empty() && name.bytes().all(is_constituent) {
        name.to_string()
    } else {
        format!("|{}|", escape(name, '|'))
    }
}

fn escape(s: &str, quote: char) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        if c == quote || c == '\\' {
            out.push('\\');
        }
        out.push(c);
    }
    out
}

fn condition(out: &mut String, c: &Condition, indent: usize) {
    match c {
        Condition::Positive(ids) => id_conditions(out, ids),
        Condition::Negative(ids) => {
            out.push('-');
            id_conditions(out, ids);
        }
        Condition::Ncc { conditions, .. } => {
            out.push_str("-{ ");
            group(out, conditions, indent + 3);
            out.push_str(" }");
        }
        Condition::Group { conditions, .. } => {
            out.push_str("{ ");
            group(out, conditions, indent + 2);
            out.push_str(" }");
        }
    }
}

fn group(out: &mut String, conditions: &[Condition], indent: usize) {
    for (i, c) in conditions.iter().enumerate() {
        if i > 0 {
            out.push('\n');
            out.push_str(&" ".repeat(indent));
        }
        condition(out, c, indent);
    }
}

fn id_conditions(out: &mut String, ids: &IdConditions) {
    out.push('(');
    match ids.goal {
        GoalTest::State => out.push_str("state "),
        GoalTest::Impasse => out.push_str("impasse "),
        GoalTest::None => {}
    }
    test(out, &ids.id, true);
    for a in &ids.attrs {
        out.push(' ');
        if a.negated {
            out.push('-');
        }
        out.push('^');
        for (i, step) in a.path.iter().enumerate() {
            if i > 0 {
                out.push('.');
            }
            test(out, step, false);
        }
        for v in &a.values {
            out.push(' ');
            test(out, &v.test, false);
            if v.acceptable {
                out.push_str(" +");
            }
        }
    }
    out.push(')');
}

fn test(out: &mut String, t: &Test, id_field: bool) {
    match t {
        Test::Var(v) => variable(out, v),
        Test::Const(c) => constant(out, c, id_field),
        Test::Relation(r, o) => {
            out.push_str(relation_text(*r));
            out.push(' ');
            match o {
                Operand::Var(v) => variable(out, v),
                Operand::Const(c) => constant(out, c, false),
            }
        }
        Test::Disjunction(cs) => {
            out.push_str("<<");
            for c in cs {
                out.push(' ');
                constant(out, c, false);
            }
            out.push_str(" >>");
        }
        Test::Conjunction(ts) => {
            out.push('{');
            for t in ts {
                out.push(' ');
                test(out, t, false);
            }
            out.push_str(" }");
        }
    }
}

fn relation_text(r: Relation) -> &'static str {
    match r {
        Relation::Eq => "=",
        Relation::Ne => "<>",
        Relation::Lt => "<",
        Relation::Le => "<=",
        Relation::Gt => ">",
        Relation::Ge => ">=",
        Relation::SameType => "<=>",
    }
}

fn variable(out: &mut String, v: &str) {
    out.push('<');
    out.push_str(v);
    out.push('>');
}

/// True when `s` written bare reads back as the symbol `s`.
fn symbol_is_bare(s: &str, id_field: bool) -> bool {
    let b = s.as_bytes();
    if b.is_empty() || !b.iter().all(|&c| is_constituent(c)) {
        return false;
    }
    const SPECIAL: &[&str] = &[
        "-->", "<=>", "<<", ">>", "<>", "<=", ">=", "<", ">", "=", "+", "-", "&", "@",
    ];
    if SPECIAL.contains(&s) || s.starts_with('<') || s.ends_with('>') {
        return false;
    }
    if id_field && (s == "state" || s == "impasse") {
        return false;
    }
    let number_like = {
        let t = s.strip_prefix(['+', '-']).unwrap_or(s);
        !t.is_empty() && t.bytes().all(|c| c.is_ascii_digit())
    };
    if number_like {
        return false;
    }
    // a letter and digits reads back as an identifier-like symbol, upper-cased and normalised
    if b.len() >= 2 && b[0].is_ascii_alphabetic() && b[1..].iter().all(u8::is_ascii_digit) {
        return match s[1..].parse::<u64>() {
            Ok(n) => format!("{}{}", (b[0] as char).to_ascii_uppercase(), n) == s,
            Err(_) => false,
        };
    }
    true
}

fn constant(out: &mut String, c: &Constant, id_field: bool) {
    match c {
        Constant::Int(i) => {
            let _ = write!(out, "{i}");
        }
        Constant::Float(f) => out.push_str(&float_text(*f)),
        Constant::Symbol(s) => {
            if symbol_is_bare(s, id_field) {
                out.push_str(s);
            } else {
                let _ = write!(out, "|{}|", escape(s, '|'));
            }
        }
    }
}

/// The shortest text that reads back as `f` and that Soar reads as a float (has a `.`).
pub fn float_text(f: f64) -> String {
    let s = format!("{f:?}");
    if s.contains('.') || !f.is_finite() {
        return s;
    }
    match s.find(['e', 'E']) {
        Some(e) => format!("{}.0{}", &s[..e], &s[e..]),
        None => format!("{s}.0"),
    }
}

fn action(out: &mut String, a: &Action) {
    match a {
        Action::Call(c) => call(out, c),
        Action::Make(m) => {
            out.push('(');
            rhs_value(out, &m.id);
            for at in &m.attrs {
                out.push_str(" ^");
                for (i, step) in at.path.iter().enumerate() {
                    if i > 0 {
                        out.push('.');
                    }
                    rhs_value(out, step);
                }
                for (vi, v) in at.values.iter().enumerate() {
                    out.push(' ');
                    rhs_value(out, &v.value);
                    let more_values = vi + 1 < at.values.len();
                    for (pi, p) in v.prefs.iter().enumerate() {
                        out.push(' ');
                        out.push_str(pref_text(p.kind));
                        match &p.referent {
                            Some(r) => {
                                out.push(' ');
                                rhs_value(out, r);
                            }
                            None => {
                                let last = pi + 1 == v.prefs.len();
                                let binary_capable = matches!(
                                    p.kind,
                                    PrefKind::Better
                                        | PrefKind::Worse
                                        | PrefKind::Indifferent
                                        | PrefKind::Parallel
                                );
                                if binary_capable && last && more_values {
                                    out.push(',');
                                }
                            }
                        }
                    }
                }
            }
            out.push(')');
        }
    }
}

fn pref_text(k: PrefKind) -> &'static str {
    match k {
        PrefKind::Acceptable => "+",
        PrefKind::Reject => "-",
        PrefKind::Require => "!",
        PrefKind::Prohibit => "~",
        PrefKind::Better => ">",
        PrefKind::Worse => "<",
        PrefKind::Indifferent => "=",
        PrefKind::Parallel => "&",
    }
}

fn call(out: &mut String, c: &FunctionCall) {
    out.push('(');
    out.push_str(&c.name);
    for a in &c.args {
        out.push(' ');
        rhs_value(out, a);
    }
    out.push(')');
}

fn rhs_value(out: &mut String, v: &RhsValue) {
    match v {
        RhsValue::Var(name) => variable(out, name),
        RhsValue::Const(c) => constant(out, c, false),
        RhsValue::Call(c) => call(out, c),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lang::parse_str;

    #[test]
    fn prints_canonical_text_that_reads_back() {
        let src = "sp {p \"doc \\\"q\\\"\" :o-support (state <s> ^a.b <x> -^c ^d << x 1 >> ^operator <o> +) -(<x> ^e { <> <s> > 2 }) -{ (<s> ^f <f>) (<f> ^g |two words|) } --> (<s> ^operator <o> + =, <o2> = 0.5 ^h (+ <x> 1) - ^i h1 |h1|) (write (crlf) |x|)}";
        let (items, diags) = parse_str(src);
        assert!(diags.is_empty(), "{diags:?}");
        let printed = print_items(&items);
        let (again, diags) = parse_str(&printed);
        assert!(diags.is_empty(), "{printed}\n{diags:?}");
        assert_eq!(items, again, "{printed}");
        assert!(
            printed.contains("^operator <o> + =, <o2> = 0.5"),
            "{printed}"
        );
        assert!(printed.contains("^i H1 |h1|"), "{printed}");
    }

    #[test]
    fn floats_keep_a_decimal_point() {
        assert_eq!(float_text(1.0), "1.0");
        assert_eq!(float_text(1e300), "1.0e300");
        assert_eq!(float_text(-0.5), "-0.5");
    }
}
