//! Splits a rule file into commands and their words, the way Soar's command line does:
//! a command ends at a newline or `;`, `{...}` and `"..."` group a word, `#` starts a comment.
//!
//! Inside the body of `sp {...}` and `gp {...}`, braces within `|strings|`, `"doc strings"`
//! and `# comments` do not count, and a line that starts with `sp {` ends a body that was
//! never closed: the unclosed production is reported and reading goes on with the next one.

use super::ast::Span;
use super::diagnostic::Diagnostic;
use super::prescan::prescan;

/// How a word was written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum WordKind {
    /// `word`
    Bare,
    /// `{...}`
    Braced,
    /// `"..."`
    Quoted,
}

/// One word of a command.
#[derive(Clone, Debug)]
pub(crate) struct RawWord {
    pub kind: WordKind,
    /// The text without delimiters (`"..."` unescaped).
    pub text: String,
    /// The whole word, delimiters included.
    pub span: Span,
    /// For `"..."`: `(offset in text, offset in file)` pieces, one per escape.
    pub pieces: Vec<(usize, usize)>,
}

/// One command: its words and where it stands.
#[derive(Clone, Debug)]
pub(crate) struct RawCommand {
    pub words: Vec<RawWord>,
    pub span: Span,
}

fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | 0x0b | 0x0c)
}

struct Splitter<'a> {
    text: &'a str,
    b: &'a [u8],
    i: usize,
    diags: Vec<Diagnostic>,
}

/// Split `text` into commands; problems (unclosed braces or quotes, stray `}`) are returned
/// as diagnostics, and splitting goes on after them.
pub(crate) fn split(text: &str) -> (Vec<RawCommand>, Vec<Diagnostic>) {
    let mut s = Splitter {
        text,
        b: text.as_bytes(),
        i: 0,
        diags: Vec::new(),
    };
    let mut commands = Vec::new();
    while let Some(c) = s.command() {
        if !c.words.is_empty() {
            commands.push(c);
        }
    }
    (commands, s.diags)
}

impl<'a> Splitter<'a> {
    fn peek(&self, k: usize) -> Option<u8> {
        self.b.get(self.i + k).copied()
    }

    fn skip_to_eol(&mut self) {
        while self.i < self.b.len() && self.b[self.i] != b'\n' {
            self.i += 1;
        }
    }

    /// The next command, or `None` at the end of the text.
    fn command(&mut self) -> Option<RawCommand> {
        // between commands
        loop {
            match self.peek(0) {
                None => return None,
                Some(b'\n' | b';') => self.i += 1,
                Some(c) if is_space(c) => self.i += 1,
                Some(b'\\') if self.peek(1) == Some(b'\n') => self.i += 2,
                Some(b'#') => self.skip_to_eol(),
                Some(_) => break,
            }
        }
        let start = self.i;
        let mut words: Vec<RawWord> = Vec::new();
        loop {
            match self.peek(0) {
                Some(c) if is_space(c) => {
                    self.i += 1;
                    continue;
                }
                Some(b'\\') if self.peek(1) == Some(b'\n') => {
                    self.i += 2;
                    continue;
                }
                None | Some(b'\n' | b';') => break,
                Some(b'#') => {
                    self.skip_to_eol();
                    break;
                }
                Some(b'{') => {
                    let soar = words.len() == 1 && matches!(words[0].text.as_str(), "sp" | "gp");
                    match self.braced(soar) {
                        Some(w) => words.push(w),
                        None => {
                            // unclosed: drop the command, reading resumes where braced() stopped
                            return Some(RawCommand {
                                words: Vec::new(),
                                span: Span::new(start, self.i),
                            });
                        }
                    }
                }
                Some(b'"') => match self.quoted() {
                    Some(w) => words.push(w),
                    None => {
                        return Some(RawCommand {
                            words: Vec::new(),
                            span: Span::new(start, self.i),
                        });
                    }
                },
                Some(b'}') => {
                    self.diags.push(
                        Diagnostic::error(
                            "lang::unexpected-brace",
                            Span::new(self.i, self.i + 1),
                            "unexpected `}`: no `{` is open here",
                        )
                        .with_label("this `}` closes nothing")
                        .with_help("remove it, or look for an extra `}` in the production above"),
                    );
                    self.i += 1;
                }
                Some(_) => words.push(self.bare()),
            }
        }
        let end = words.last().map(|w| w.span.end).unwrap_or(self.i);
        Some(RawCommand {
            words,
            span: Span::new(start, end),
        })
    }

    fn bare(&mut self) -> RawWord {
        let start = self.i;
        while let Some(c) = self.peek(0) {
            if is_space(c) || c == b'\n' || c == b';' {
                break;
            }
            self.i += 1;
        }
        RawWord {
            kind: WordKind::Bare,
            text: self.text[start..self.i].to_string(),
            span: Span::new(start, self.i),
            pieces: Vec::new(),
        }
    }

    /// True when the line starting at `at` begins (after blanks) with `sp {`, `sp "` or `gp {`.
    fn line_starts_production(&self, at: usize) -> bool {
        let mut j = at;
        while j < self.b.len() && is_space(self.b[j]) {
            j += 1;
        }
        let rest = &self.b[j..];
        if !(rest.starts_with(b"sp") || rest.starts_with(b"gp")) {
            return false;
        }
        let mut k = 2;
        if !rest.get(k).is_some_and(|&c| is_space(c)) {
            return false;
        }
        while rest.get(k).is_some_and(|&c| is_space(c)) {
            k += 1;
        }
        matches!(rest.get(k), Some(b'{' | b'"'))
    }

    fn unclosed(&mut self, open: usize, what: &str, closer: &str, resumed: bool) {
        let help = if resumed {
            let line = self.text[..self.i].matches('\n').count() + 1;
            format!("add `{closer}`; the next production (line {line}) starts before this one ends")
        } else {
            format!("add `{closer}`; the end of the file came first")
        };
        self.diags.push(
            Diagnostic::error(
                "lang::unclosed",
                Span::new(open, open + 1),
                format!("this {what} is never closed"),
            )
            .with_label(format!("`{closer}` missing for this"))
            .with_help(help),
        );
    }

    /// `{...}`; `soar` bodies skip strings and comments. `None` when never closed (then
    /// `self.i` is where reading resumes).
    fn braced(&mut self, soar: bool) -> Option<RawWord> {
        let open = self.i;
        self.i += 1;
        let mut depth = 1usize;
        let mut string: Option<(u8, usize)> = None;
        while self.i < self.b.len() {
            let c = self.b[self.i];
            if c == b'\n' && soar && self.line_starts_production(self.i + 1) {
                self.i += 1;
                match string {
                    Some((q, at)) => {
                        let (what, closer) = if q == b'|' {
                            ("`|`", "|")
                        } else {
                            ("`\"`", "\"")
                        };
                        self.unclosed(at, what, closer, true)
                    }
                    None => self.unclosed_body(open, true),
                }
                return None;
            }
            if let Some((q, _)) = string {
                if c == b'\\' {
                    self.i += 1;
                } else if c == q {
                    string = None;
                }
                self.i += 1;
                continue;
            }
            match c {
                b'{' => depth += 1,
                b'}' => {
                    depth -= 1;
                    if depth == 0 {
                        self.i += 1;
                        return Some(RawWord {
                            kind: WordKind::Braced,
                            text: self.text[open + 1..self.i - 1].to_string(),
                            span: Span::new(open, self.i),
                            pieces: Vec::new(),
                        });
                    }
                }
                b'|' | b'"' if soar => string = Some((c, self.i)),
                b'#' if soar => {
                    self.skip_to_eol();
                    continue;
                }
                b'\\' => self.i += 1,
                _ => {}
            }
            self.i += 1;
        }
        self.i = self.b.len();
        match string {
            Some((b'|', at)) => self.unclosed(at, "`|`", "|", false),
            Some((_, at)) => self.unclosed(at, "`\"`", "\"", false),
            None if soar => self.unclosed_body(open, false),
            None => self.unclosed(open, "`{`", "}", false),
        }
        None
    }

    /// A production body that never closes: often the cause is inside (a `{` closed by `)`),
    /// and the pre-scan of what was read finds it; otherwise report the body's `{`.
    fn unclosed_body(&mut self, open: usize, resumed: bool) {
        let base = open + 1;
        let inner = prescan(&self.text[base..self.i], &|s, e| {
            Span::new(base + s, base + e)
        });
        let cause = inner
            .into_iter()
            .find(|d| d.code == "lang::mismatched" || d.code == "lang::unbalanced");
        match cause {
            Some(d) => self.diags.push(d),
            None => self.unclosed(open, "`{`", "}", resumed),
        }
    }

    /// `"..."` with backslash escapes.
    fn quoted(&mut self) -> Option<RawWord> {
        let open = self.i;
        self.i += 1;
        let mut text = String::new();
        let mut pieces = vec![(0, self.i)];
        let mut seg = self.i;
        while self.i < self.b.len() {
            let c = self.b[self.i];
            if c == b'\n' && self.line_starts_production(self.i + 1) {
                self.i += 1;
                self.unclosed(open, "`\"`", "\"", true);
                return None;
            }
            if c == b'"' {
                text.push_str(&self.text[seg..self.i]);
                self.i += 1;
                return Some(RawWord {
                    kind: WordKind::Quoted,
                    text,
                    span: Span::new(open, self.i),
                    pieces,
                });
            }
            if c == b'\\' && self.i + 1 < self.b.len() {
                text.push_str(&self.text[seg..self.i]);
                let next = self.text[self.i + 1..].chars().next().unwrap_or(' ');
                pieces.push((text.len(), self.i + 1));
                match next {
                    'n' => text.push('\n'),
                    't' => text.push('\t'),
                    other => text.push(other),
                }
                self.i += 1 + next.len_utf8();
                seg = self.i;
                pieces.push((text.len(), seg));
                continue;
            }
            self.i += 1;
        }
        self.i = self.b.len();
        self.unclosed(open, "`\"`", "\"", false);
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(text: &str) -> Vec<Vec<String>> {
        split(text)
            .0
            .into_iter()
            .map(|c| c.words.into_iter().map(|w| w.text).collect())
            .collect()
    }

    #[test]
    fn commands_end_at_newline_and_semicolon() {
        assert_eq!(
            words("srand 1; watch 0\n# comment\nsource a.soar # trailing\n"),
            vec![
                vec!["srand", "1"],
                vec!["watch", "0"],
                vec!["source", "a.soar"]
            ]
        );
    }

    #[test]
    fn braces_group_across_lines_and_skip_strings() {
        let w = words("sp {a\n (state <s> ^x |}|) # }\n-->\n (<s> ^y 1)}\necho hi");
        assert_eq!(w.len(), 2);
        assert_eq!(w[0][0], "sp");
        assert!(w[0][1].ends_with("(<s> ^y 1)"));
        assert_eq!(w[1], vec!["echo", "hi"]);
    }

    #[test]
    fn an_unclosed_production_is_reported_and_the_next_one_read() {
        let (cmds, diags) = split("sp {a\n (state <s>) --> (<s> ^x 1)\nsp {b (state <s>) --> }\n");
        assert_eq!(cmds.len(), 1);
        assert!(cmds[0].words[1].text.starts_with('b'));
        assert_eq!(diags.len(), 1);
        assert_eq!(diags[0].span.start, 3);
    }

    #[test]
    fn quoted_words_are_unescaped_with_positions() {
        let (cmds, _) = split(r#"sp "a \"doc\" b""#);
        let w = &cmds[0].words[1];
        assert_eq!(w.text, r#"a "doc" b"#);
        assert_eq!(w.kind, WordKind::Quoted);
    }
}
