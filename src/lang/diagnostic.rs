//! Diagnostics with exact positions: the files they point into ([`SourceMap`]), what they
//! say ([`Diagnostic`]) and how they are shown (miette, with a caret under the spot).
//!
//! Soar's own parser reports errors without a position; every diagnostic here names a file
//! and a byte span, and [`SourceMap::line_col`] turns the span into a line and column.

use super::ast::Span;
use miette::{GraphicalReportHandler, GraphicalTheme, LabeledSpan, NamedSource, SourceSpan};
use std::fmt;
use std::path::{Path, PathBuf};

/// Index of a file in a [`SourceMap`] (the order in which files were added).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FileId(pub usize);

/// One source file: where it came from and its text (as parsed; invalid UTF-8 bytes are
/// replaced by U+001A so that byte offsets stay those of the file).
#[derive(Clone, Debug)]
pub struct SourceFile {
    /// The path (or a name such as `<string>` for text that came from no file).
    pub path: PathBuf,
    /// The text.
    pub text: String,
    line_starts: Vec<usize>,
}

impl SourceFile {
    /// A file with this name and text.
    pub fn new(path: impl Into<PathBuf>, text: impl Into<String>) -> SourceFile {
        let text = text.into();
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        SourceFile {
            path: path.into(),
            text,
            line_starts,
        }
    }

    /// 1-based line and column (in characters) of a byte offset; offsets past the end
    /// give the position just after the last character.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = floor_char_boundary(&self.text, offset.min(self.text.len()));
        let line = self.line_starts.partition_point(|&s| s <= offset) - 1;
        let start = self.line_starts[line];
        let col = self.text[start..offset].chars().count() + 1;
        (line + 1, col)
    }
}

/// The largest char boundary not after `i`.
pub(crate) fn floor_char_boundary(s: &str, mut i: usize) -> usize {
    if i >= s.len() {
        return s.len();
    }
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// All files a load touched, so that diagnostics can be shown with their lines.
#[derive(Clone, Debug, Default)]
pub struct SourceMap {
    files: Vec<SourceFile>,
}

impl SourceMap {
    /// An empty map.
    pub fn new() -> SourceMap {
        SourceMap::default()
    }

    /// Add a file and return its id.
    pub fn add(&mut self, path: impl Into<PathBuf>, text: impl Into<String>) -> FileId {
        self.files.push(SourceFile::new(path, text));
        FileId(self.files.len() - 1)
    }

    /// The file with this id, if any.
    pub fn get(&self, file: FileId) -> Option<&SourceFile> {
        self.files.get(file.0)
    }

    /// The path of a file (empty when the id is unknown).
    pub fn path(&self, file: FileId) -> &Path {
        self.get(file)
            .map(|f| f.path.as_path())
            .unwrap_or(Path::new(""))
    }

    /// The text of a file (empty when the id is unknown).
    pub fn text(&self, file: FileId) -> &str {
        self.get(file).map(|f| f.text.as_str()).unwrap_or("")
    }

    /// 1-based line and column of a byte offset in a file ((1, 1) when the id is unknown).
    pub fn line_col(&self, file: FileId, offset: usize) -> (usize, usize) {
        self.get(file).map(|f| f.line_col(offset)).unwrap_or((1, 1))
    }

    /// Number of files.
    pub fn len(&self) -> usize {
        self.files.len()
    }

    /// True when no file was added.
    pub fn is_empty(&self) -> bool {
        self.files.is_empty()
    }

    /// The files with their ids, in order.
    pub fn iter(&self) -> impl Iterator<Item = (FileId, &SourceFile)> {
        self.files.iter().enumerate().map(|(i, f)| (FileId(i), f))
    }
}

/// How bad a diagnostic is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Severity {
    /// The file is still usable; something looks wrong or is ignored.
    Warning,
    /// The file (or the production) cannot be loaded as written.
    Error,
}

impl fmt::Display for Severity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Severity::Warning => "warning",
            Severity::Error => "error",
        })
    }
}

/// A problem found in a rule file, with the place it points at.
#[derive(Clone, Debug)]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// A stable short name for the kind of problem (`lang::missing-arrow`), for tools and tests.
    pub code: &'static str,
    /// What is wrong, in one sentence.
    pub message: String,
    /// The text shown under the caret (what was expected there), if any.
    pub label: Option<String>,
    /// What to do about it, if there is a likely fix.
    pub help: Option<String>,
    /// The file the span points into.
    pub file: FileId,
    /// Byte range in that file.
    pub span: Span,
}

impl Diagnostic {
    /// An error.
    pub fn error(code: &'static str, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Error,
            code,
            message: message.into(),
            label: None,
            help: None,
            file: FileId(0),
            span,
        }
    }

    /// A warning.
    pub fn warning(code: &'static str, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Warning,
            ..Diagnostic::error(code, span, message)
        }
    }

    /// The same diagnostic with a label under the caret.
    pub fn with_label(mut self, label: impl Into<String>) -> Diagnostic {
        self.label = Some(label.into());
        self
    }

    /// The same diagnostic with a help line.
    pub fn with_help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }

    /// The same diagnostic pointing into another file.
    pub fn in_file(mut self, file: FileId) -> Diagnostic {
        self.file = file;
        self
    }

    /// True for errors.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }

    /// `path:line:col: error: message` on one line (for logs and `grep`).
    pub fn one_line(&self, sources: &SourceMap) -> String {
        let (line, col) = sources.line_col(self.file, self.span.start);
        format!(
            "{}:{}:{}: {}: {}",
            sources.path(self.file).display(),
            line,
            col,
            self.severity,
            self.message
        )
    }

    /// Render with miette: the message, the file with line and column, the line with a caret
    /// and label, and the help. `color` picks coloured output (for terminals); without it the
    /// output is plain Unicode text, the same on every run (used by golden tests).
    pub fn render(&self, sources: &SourceMap, color: bool) -> String {
        let theme = if color {
            GraphicalTheme::unicode()
        } else {
            GraphicalTheme::unicode_nocolor()
        };
        let handler = GraphicalReportHandler::new_themed(theme)
            .with_width(100)
            .with_links(false)
            .with_context_lines(1);
        let report = Report::new(self, sources);
        let mut out = String::new();
        if handler.render_report(&mut out, &report).is_err() {
            out = self.one_line(sources);
        }
        out
    }
}

/// A diagnostic together with its source text, as miette wants it.
#[derive(Debug)]
pub struct Report {
    message: String,
    code: &'static str,
    severity: Severity,
    help: Option<String>,
    label: Option<String>,
    span: SourceSpan,
    source: NamedSource<String>,
}

impl Report {
    /// Prepare a diagnostic for miette (clamps the span into the file).
    pub fn new(d: &Diagnostic, sources: &SourceMap) -> Report {
        let text = sources.text(d.file);
        let start = floor_char_boundary(text, d.span.start.min(text.len()));
        let end = floor_char_boundary(text, d.span.end.clamp(start, text.len()));
        let name = sources.path(d.file).display().to_string();
        Report {
            message: d.message.clone(),
            code: d.code,
            severity: d.severity,
            help: d.help.clone(),
            label: d.label.clone(),
            span: SourceSpan::new(start.into(), end - start),
            source: NamedSource::new(name, text.to_string()).with_language("soar"),
        }
    }
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Report {}

impl miette::Diagnostic for Report {
    fn code<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        Some(Box::new(self.code))
    }

    fn severity(&self) -> Option<miette::Severity> {
        Some(match self.severity {
            Severity::Error => miette::Severity::Error,
            Severity::Warning => miette::Severity::Warning,
        })
    }

    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        self.help
            .as_ref()
            .map(|h| Box::new(h) as Box<dyn fmt::Display>)
    }

    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        Some(&self.source)
    }

    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        Some(Box::new(std::iter::once(LabeledSpan::new_with_span(
            self.label.clone(),
            self.span,
        ))))
    }
}

/// Count the errors in a list of diagnostics.
pub fn error_count(diagnostics: &[Diagnostic]) -> usize {
    diagnostics.iter().filter(|d| d.is_error()).count()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_from_one_and_in_characters() {
        let f = SourceFile::new("x.soar", "ab\ncé d\n");
        assert_eq!(f.line_col(0), (1, 1));
        assert_eq!(f.line_col(2), (1, 3));
        assert_eq!(f.line_col(3), (2, 1));
        // 'é' is two bytes: the space after it is the third character
        assert_eq!(f.line_col(6), (2, 3));
        assert_eq!(f.line_col(1000), (3, 1));
    }

    #[test]
    fn render_names_file_line_and_column() {
        let mut map = SourceMap::new();
        let id = map.add("rules.soar", "sp {a\n  (state <s>\n-->\n}\n");
        let d = Diagnostic::error("lang::test", Span::new(8, 13), "something is wrong")
            .with_label("here")
            .with_help("fix it")
            .in_file(id);
        let text = d.render(&map, false);
        assert!(text.contains("rules.soar:2:3"), "{text}");
        assert!(text.contains("something is wrong"), "{text}");
        assert!(text.contains("fix it"), "{text}");
        assert_eq!(
            d.one_line(&map),
            "rules.soar:2:3: error: something is wrong"
        );
    }
}
