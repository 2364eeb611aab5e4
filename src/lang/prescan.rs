//! A quick pass over a production body before the grammar sees it: balanced parentheses and
//! braces, closed strings, known characters, exactly one `-->`, bounded nesting.
//!
//! These are the slips people make most, and a PEG parser reports them far from their cause
//! (an unclosed `(` shows up as a confusing error at the end). Found here, each one gets a
//! message that points at the real place.

use super::ast::Span;
use super::diagnostic::Diagnostic;

/// Deepest nesting of `(` and `{` accepted (keeps the recursive grammar far from the stack limit).
pub(crate) const MAX_DEPTH: usize = 64;

/// Byte classes: bit 0 = constituent, bit 1 = blank, bit 2 = punctuation.
const CLASS: [u8; 256] = {
    let mut t = [0u8; 256];
    let mut c = 0;
    while c < 256 {
        let b = c as u8;
        if b.is_ascii_alphanumeric() {
            t[c] |= 1;
        }
        c += 1;
    }
    let extra = b"$%&*+-/:<=>?_@";
    let mut i = 0;
    while i < extra.len() {
        t[extra[i] as usize] |= 1;
        i += 1;
    }
    let blank = b" \t\r\n\x0b\x0c;";
    let mut i = 0;
    while i < blank.len() {
        t[blank[i] as usize] |= 2;
        i += 1;
    }
    let punct = b"()^{}.,~!";
    let mut i = 0;
    while i < punct.len() {
        t[punct[i] as usize] |= 4;
        i += 1;
    }
    t
};

/// Soar's constituent characters: letters, digits and `$%&*+-/:<=>?_@`.
#[inline]
pub(crate) fn is_constituent(c: u8) -> bool {
    CLASS[c as usize] & 1 != 0
}

/// Characters with a meaning of their own in a production.
#[inline]
fn is_punct(c: u8) -> bool {
    CLASS[c as usize] & 4 != 0
}

#[inline]
fn is_blank(c: u8) -> bool {
    CLASS[c as usize] & 2 != 0
}

/// The token that starts at `at` (after blanks and comments), as written, for messages
/// like "found `)`"; `None` at the end of the text.
pub(crate) fn token_at(text: &str, at: usize) -> Option<(usize, &str)> {
    let b = text.as_bytes();
    let mut i = at.min(b.len());
    loop {
        while i < b.len() && is_blank(b[i]) {
            i += 1;
        }
        if i < b.len() && b[i] == b'#' {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
            continue;
        }
        break;
    }
    if i >= b.len() {
        return None;
    }
    let start = i;
    if is_constituent(b[i]) {
        while i < b.len() && is_constituent(b[i]) {
            i += 1;
        }
    } else if b[i] == b'|' {
        i += 1;
        while i < b.len() && b[i] != b'|' {
            i += 1;
        }
        i = (i + 1).min(b.len());
    } else {
        i += text[i..].chars().next().map(char::len_utf8).unwrap_or(1);
    }
    if !text.is_char_boundary(i) {
        i = start
            + text[start..]
                .chars()
                .next()
                .map(char::len_utf8)
                .unwrap_or(1);
    }
    Some((start, &text[start..i]))
}

/// Run the checks; an empty result means the grammar may parse the body.
/// `span_of` maps offsets in `text` to file spans.
pub(crate) fn prescan(text: &str, span_of: &dyn Fn(usize, usize) -> Span) -> Vec<Diagnostic> {
    let b = text.as_bytes();
    let mut diags = Vec::new();
    let mut stack: Vec<(u8, usize)> = Vec::new();
    let mut arrows: Vec<usize> = Vec::new();
    let mut near_arrows: Vec<(usize, usize)> = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if is_blank(c) {
            i += 1;
        } else if c == b'#' {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if c == b'|' || c == b'"' {
            let open = i;
            i += 1;
            while i < b.len() && b[i] != c {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            if i >= b.len() {
                let what = if c == b'|' {
                    "`|` string"
                } else {
                    "`\"` string"
                };
                diags.push(
                    Diagnostic::error(
                        "lang::unclosed-string",
                        span_of(open, open + 1),
                        format!("this {what} is never closed"),
                    )
                    .with_label("opened here")
                    .with_help(format!(
                        "add the closing `{}`; write `\\{}` for the character itself",
                        c as char, c as char
                    )),
                );
                return diags;
            }
            i += 1;
        } else if c == b'(' || c == b'{' {
            stack.push((c, i));
            if stack.len() > MAX_DEPTH {
                diags.push(
                    Diagnostic::error(
                        "lang::too-deep",
                        span_of(i, i + 1),
                        format!("nested more than {MAX_DEPTH} levels deep"),
                    )
                    .with_label("too deep here"),
                );
                return diags;
            }
            i += 1;
        } else if c == b')' || c == b'}' {
            let want = if c == b')' { b'(' } else { b'{' };
            match stack.pop() {
                Some((open, _)) if open == want => {}
                Some((open, at)) => {
                    let closer = if open == b'(' { ')' } else { '}' };
                    diags.push(
                        Diagnostic::error(
                            "lang::mismatched",
                            span_of(i, i + 1),
                            format!(
                                "expected `{closer}` to close the `{}`, found `{}`",
                                open as char, c as char
                            ),
                        )
                        .with_label(format!("expected `{closer}` here"))
                        .with_help(format!(
                            "the `{}` {} is still open; add `{closer}` before this `{}`",
                            open as char,
                            describe_offset(text, at, i),
                            c as char
                        )),
                    );
                    return diags;
                }
                None => {
                    diags.push(
                        Diagnostic::error(
                            "lang::unbalanced",
                            span_of(i, i + 1),
                            format!("unexpected `{}`: nothing is open here", c as char),
                        )
                        .with_label("this closes nothing")
                        .with_help(format!(
                            "remove this `{}` or add the missing `{}` before it",
                            c as char, want as char
                        )),
                    );
                    return diags;
                }
            }
            i += 1;
        } else if is_constituent(c) {
            let start = i;
            while i < b.len() && is_constituent(b[i]) {
                i += 1;
            }
            let word = &text[start..i];
            if word == "-->" {
                if stack.is_empty() {
                    arrows.push(start);
                }
            } else if stack.is_empty() && matches!(word, "->" | "=>" | "==>" | "--" | "--->") {
                near_arrows.push((start, i));
            }
        } else if is_punct(c) {
            i += 1;
        } else {
            let ch = text[i..].chars().next().unwrap_or('?');
            let len = ch.len_utf8();
            let help = match ch {
                '[' | ']' => "square brackets only appear in `gp {...}` templates; use `gp` instead of `sp`, or remove them".to_string(),
                '\'' | '`' => "Soar quotes strings with `|...|`, e.g. `|two words|`".to_string(),
                '\u{1a}' => "the file is not valid UTF-8 here".to_string(),
                _ => "symbols are made of letters, digits and `$%&*+-/:<=>?_@`; quote other text as `|...|`".to_string(),
            };
            diags.push(
                Diagnostic::error(
                    "lang::unexpected-character",
                    span_of(i, i + len),
                    format!("unexpected character `{}`", ch.escape_debug()),
                )
                .with_label("not part of Soar's syntax")
                .with_help(help),
            );
            return diags;
        }
    }
    if let Some(&(open, at)) = stack.last() {
        let closer = if open == b'(' { ')' } else { '}' };
        diags.push(
            Diagnostic::error(
                "lang::unclosed",
                span_of(at, at + 1),
                format!("this `{}` is never closed", open as char),
            )
            .with_label(format!("`{closer}` missing for this"))
            .with_help(format!(
                "add `{closer}` where the {} ends",
                if open == b'(' {
                    "condition or action"
                } else {
                    "group"
                }
            )),
        );
        return diags;
    }
    match arrows.len() {
        0 => {
            let d = if let Some(&(s, e)) = near_arrows.first() {
                Diagnostic::error(
                    "lang::missing-arrow",
                    span_of(s, e),
                    format!("expected `-->`, found `{}`", &text[s..e]),
                )
                .with_label("did you mean `-->`?")
                .with_help("Soar's arrow is two dashes and `>`: `-->`")
            } else {
                let end = text.trim_end().len();
                Diagnostic::error(
                    "lang::missing-arrow",
                    span_of(end, end),
                    "this production has no `-->`",
                )
                .with_label("expected `-->` before the actions")
                .with_help("write `-->` between the conditions and the actions")
            };
            diags.push(d);
        }
        1 => {}
        _ => {
            let at = arrows[1];
            diags.push(
                Diagnostic::error(
                    "lang::extra-arrow",
                    span_of(at, at + 3),
                    "a production has only one `-->`",
                )
                .with_label("second `-->`")
                .with_help(format!(
                    "the first `-->` is {}; remove this one, or close the production with `}}` and start a new `sp {{...}}`",
                    describe_offset(text, arrows[0], at)
                )),
            );
        }
    }
    diags
}

/// Where `at` stands relative to `from`, for help texts ("earlier on this line",
/// "2 lines above").
fn describe_offset(text: &str, at: usize, from: usize) -> String {
    let (lo, hi) = (at.min(from).min(text.len()), at.max(from).min(text.len()));
    match text[lo..hi].matches('\n').count() {
        0 => "earlier on this line".to_string(),
        1 => "on the line above".to_string(),
        n => format!("{n} lines above"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn codes(text: &str) -> Vec<&'static str> {
        prescan(text, &|s, e| Span::new(s, e))
            .into_iter()
            .map(|d| d.code)
            .collect()
    }

    #[test]
    fn finds_structural_slips() {
        assert!(codes("a (state <s>) --> (<s> ^x 1)").is_empty());
        assert_eq!(codes("a (state <s> --> (<s> ^x 1)"), ["lang::unclosed"]);
        assert_eq!(codes("a (state <s>)) --> "), ["lang::unbalanced"]);
        assert_eq!(codes("a (state <s>} --> "), ["lang::mismatched"]);
        assert_eq!(codes("a (state <s>) (<s> ^x 1)"), ["lang::missing-arrow"]);
        assert_eq!(
            codes("a (state <s>) -> (<s> ^x 1)"),
            ["lang::missing-arrow"]
        );
        assert_eq!(codes("a (state <s>) --> --> "), ["lang::extra-arrow"]);
        assert_eq!(codes("a (state <s> ^x |a) --> "), ["lang::unclosed-string"]);
        assert_eq!(
            codes("a (state <s> ^x [a]) --> "),
            ["lang::unexpected-character"]
        );
        assert!(codes("a (state <s> ^x |[(]|) # (\n--> ").is_empty());
    }

    #[test]
    fn token_at_skips_blanks_and_comments() {
        assert_eq!(token_at("  # c\n  <s> ^a", 0), Some((8, "<s>")));
        assert_eq!(token_at("x", 1), None);
        assert_eq!(token_at("(a", 0), Some((0, "(")));
    }
}
