//! Loading rule files as Soar does: `source` reads a file relative to the current folder and
//! works inside that file's folder while it runs, `pushd`/`popd` change the current folder,
//! every other command becomes a typed [`Directive`]. The result keeps every file's text,
//! the productions and directives in load order, and every diagnostic.

use super::ast::{Command, Item, Production, Span};
use super::diagnostic::{Diagnostic, FileId, Severity, SourceMap};
use super::directive::Directive;
use super::parser::parse_in_file;
use std::path::{Component, Path, PathBuf};

/// Deepest chain of `source` commands followed.
pub const MAX_SOURCE_DEPTH: usize = 64;

/// How to load.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LoadOptions {
    /// Unsupported commands are warnings instead of errors.
    pub lenient: bool,
}

/// One loaded item, in load order (a `source`d file's items stand where the `source` was).
#[derive(Clone, Debug, PartialEq)]
pub enum LoadedItem {
    /// A production (`sp`, or one expansion of a `gp` template).
    Production {
        /// The production.
        production: Production,
        /// The file it came from.
        file: FileId,
    },
    /// A command for the engine.
    Directive {
        /// What it asks for.
        directive: Directive,
        /// The file it came from.
        file: FileId,
        /// Where the command stands.
        span: Span,
    },
}

/// Everything a load produced.
#[derive(Clone, Debug, Default)]
pub struct Loaded {
    /// Every file read, with its text.
    pub sources: SourceMap,
    /// Productions and directives in load order.
    pub items: Vec<LoadedItem>,
    /// Every problem found while reading and parsing (see also [`super::check::check`]).
    pub diagnostics: Vec<Diagnostic>,
}

impl Loaded {
    /// True when any diagnostic is an error.
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }

    /// The productions with their files, in load order.
    pub fn productions(&self) -> impl Iterator<Item = (&Production, FileId)> {
        self.items.iter().filter_map(|i| match i {
            LoadedItem::Production { production, file } => Some((production, *file)),
            LoadedItem::Directive { .. } => None,
        })
    }

    /// The directives in load order.
    pub fn directives(&self) -> impl Iterator<Item = &Directive> {
        self.items.iter().filter_map(|i| match i {
            LoadedItem::Directive { directive, .. } => Some(directive),
            LoadedItem::Production { .. } => None,
        })
    }

    /// Every diagnostic rendered with miette, one after the other.
    pub fn render_diagnostics(&self, color: bool) -> String {
        self.diagnostics
            .iter()
            .map(|d| d.render(&self.sources, color))
            .collect::<Vec<_>>()
            .join("\n")
    }
}

/// Load a file and everything it sources. Never fails: a file that cannot be read is an
/// error diagnostic.
pub fn load_file(path: impl AsRef<Path>, options: &LoadOptions) -> Loaded {
    let path = normalize(path.as_ref());
    let mut l = Loader::new(*options);
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    l.dirs.push(dir);
    l.source(&path, None);
    l.finish()
}

/// Load text as if it were a file called `name`; its `source` commands are resolved from
/// the folder of `name` (the current folder when `name` has none).
pub fn load_str(name: &str, text: &str, options: &LoadOptions) -> Loaded {
    let mut l = Loader::new(*options);
    let path = PathBuf::from(name);
    l.dirs
        .push(path.parent().map(Path::to_path_buf).unwrap_or_default());
    let file = l.loaded.sources.add(path.clone(), text.to_string());
    l.run(file, &path, text.to_string());
    l.finish()
}

struct Loader {
    options: LoadOptions,
    loaded: Loaded,
    /// Current-folder stack: `source` and `pushd` push, `popd` and the end of a file pop.
    dirs: Vec<PathBuf>,
    /// Files being read (for cycles).
    active: Vec<PathBuf>,
}

/// Lexically remove `.` and `name/..` from a path (for messages; no file-system access).
fn normalize(p: &Path) -> PathBuf {
    let mut out: Vec<Component<'_>> = Vec::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => match out.last() {
                Some(Component::Normal(_)) => {
                    out.pop();
                }
                Some(Component::RootDir | Component::Prefix(_)) => {}
                _ => out.push(c),
            },
            other => out.push(other),
        }
    }
    out.iter().collect()
}

/// Text of a file's bytes; invalid UTF-8 bytes become U+001A (one byte each, so offsets
/// stay those of the file) and the first one is reported.
fn decode(bytes: Vec<u8>) -> (String, Option<usize>) {
    match String::from_utf8(bytes) {
        Ok(s) => (s, None),
        Err(e) => {
            let bytes = e.into_bytes();
            let mut out = String::with_capacity(bytes.len());
            let mut first_bad = None;
            for chunk in bytes.utf8_chunks() {
                out.push_str(chunk.valid());
                if !chunk.invalid().is_empty() {
                    first_bad.get_or_insert(out.len());
                    for _ in chunk.invalid() {
                        out.push('\u{1a}');
                    }
                }
            }
            (out, first_bad)
        }
    }
}

impl Loader {
    fn new(options: LoadOptions) -> Loader {
        Loader {
            options,
            loaded: Loaded::default(),
            dirs: Vec::new(),
            active: Vec::new(),
        }
    }

    fn finish(mut self) -> Loaded {
        self.loaded
            .diagnostics
            .sort_by_key(|d| (d.file, d.span.start));
        self.loaded
    }

    fn diag(&mut self, d: Diagnostic) {
        self.loaded.diagnostics.push(d);
    }

    /// Read and load one file; `from` is the `source` command that asked for it.
    fn source(&mut self, path: &Path, from: Option<(FileId, Span)>) {
        let key = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        if self.active.contains(&key) {
            if let Some((file, span)) = from {
                self.diag(
                    Diagnostic::error(
                        "lang::source-cycle",
                        span,
                        format!("`{}` is already being sourced (a cycle)", path.display()),
                    )
                    .with_label("sources itself again")
                    .with_help("remove this `source`; each file should be sourced once")
                    .in_file(file),
                );
            }
            return;
        }
        if self.active.len() >= MAX_SOURCE_DEPTH {
            if let Some((file, span)) = from {
                self.diag(
                    Diagnostic::error(
                        "lang::source-depth",
                        span,
                        format!("`source` nested more than {MAX_SOURCE_DEPTH} files deep"),
                    )
                    .in_file(file),
                );
            }
            return;
        }
        let bytes = match crate::input::read(path) {
            Ok(b) => b,
            Err(e) => {
                let d = Diagnostic::error(
                    "lang::cannot-read",
                    Span::new(0, 0),
                    format!("cannot read `{}`: {e}", path.display()),
                );
                let d = match from {
                    Some((file, _)) => d
                        .with_label("sourced here")
                        .with_help(
                            "`source` paths are relative to the folder of the file that sources them (after any `pushd`)",
                        )
                        .in_file(file),
                    None => {
                        let file = self.loaded.sources.add(path.to_path_buf(), String::new());
                        d.in_file(file)
                    }
                };
                let d = match from {
                    Some((_, span)) => Diagnostic { span, ..d },
                    None => d,
                };
                self.diag(d);
                return;
            }
        };
        let (text, bad) = decode(bytes);
        let file = self.loaded.sources.add(path.to_path_buf(), text.clone());
        if let Some(at) = bad {
            self.diag(
                Diagnostic::error(
                    "lang::not-utf8",
                    Span::new(at, at + 1),
                    "the file is not valid UTF-8",
                )
                .with_label("invalid byte")
                .with_help("save the file as UTF-8 (or plain ASCII)")
                .in_file(file),
            );
        }
        self.active.push(key);
        self.run(file, path, text);
        self.active.pop();
    }

    /// Parse a file's text and carry out its commands.
    fn run(&mut self, file: FileId, path: &Path, text: String) {
        let (items, diags) = parse_in_file(&text, file);
        let utf8_reported: Vec<usize> = self
            .loaded
            .diagnostics
            .iter()
            .filter(|d| d.file == file && d.code == "lang::not-utf8")
            .map(|d| d.span.start)
            .collect();
        self.loaded
            .diagnostics
            .extend(diags.into_iter().filter(|d| {
                !(d.code == "lang::unexpected-character" && utf8_reported.contains(&d.span.start))
            }));
        let level = self.dirs.len();
        self.dirs
            .push(path.parent().map(Path::to_path_buf).unwrap_or_default());
        for item in items {
            match item {
                Item::Production(production) => self
                    .loaded
                    .items
                    .push(LoadedItem::Production { production, file }),
                Item::Command(cmd) => self.command(file, cmd, level + 1),
            }
        }
        if self.dirs.len() > level + 1 {
            let span = Span::new(text.len(), text.len());
            self.diag(
                Diagnostic::warning(
                    "lang::pushd-without-popd",
                    span,
                    "the file ends inside a `pushd` that was never popped",
                )
                .with_label("end of file")
                .with_help("add `popd` after the commands that need the folder")
                .in_file(file),
            );
        }
        self.dirs.truncate(level);
    }

    fn current_dir(&self) -> PathBuf {
        self.dirs.last().cloned().unwrap_or_default()
    }

    fn command(&mut self, file: FileId, cmd: Command, level: usize) {
        let one_arg = |cmd: &Command| -> Result<String, Diagnostic> {
            match cmd.args.as_slice() {
                [a] => Ok(a.text.clone()),
                [] => Err(Diagnostic::error(
                    "lang::bad-command",
                    cmd.span,
                    format!("`{}` needs a path", cmd.name),
                )
                .with_label("no path")
                .with_help(format!("write `{} <path>`", cmd.name))),
                [_, extra, ..] => Err(Diagnostic::error(
                    "lang::bad-command",
                    extra.span,
                    format!("`{}` takes one path", cmd.name),
                )
                .with_label("unexpected")
                .with_help("put a path with spaces in braces: `{my folder/file.soar}`")),
            }
        };
        match cmd.name.as_str() {
            "source" => match one_arg(&cmd) {
                Ok(p) => {
                    let target = normalize(&self.current_dir().join(p));
                    self.source(&target, Some((file, cmd.span)));
                }
                Err(d) => self.diag(d.in_file(file)),
            },
            "pushd" => match one_arg(&cmd) {
                Ok(p) => {
                    let target = normalize(&self.current_dir().join(&p));
                    if target.as_os_str().is_empty() || target.is_dir() {
                        self.dirs.push(target);
                    } else {
                        self.diag(
                            Diagnostic::error(
                                "lang::no-such-folder",
                                cmd.span,
                                format!("`pushd`: `{}` is not a folder", target.display()),
                            )
                            .with_label("folder not found")
                            .with_help("paths are relative to the folder of the current file")
                            .in_file(file),
                        );
                        // keep popd balanced
                        self.dirs.push(self.current_dir());
                    }
                }
                Err(d) => self.diag(d.in_file(file)),
            },
            "popd" => {
                if self.dirs.len() > level {
                    self.dirs.pop();
                } else {
                    self.diag(
                        Diagnostic::error(
                            "lang::popd-without-pushd",
                            cmd.span,
                            "`popd` without a matching `pushd` in this file",
                        )
                        .with_label("nothing to pop")
                        .with_help("remove it, or add the `pushd` it belongs to")
                        .in_file(file),
                    );
                }
            }
            _ => match Directive::from_command(&cmd) {
                Ok(directive) => self.loaded.items.push(LoadedItem::Directive {
                    directive,
                    file,
                    span: cmd.span,
                }),
                Err(mut d) => {
                    if self.options.lenient && d.code == "lang::unsupported-command" {
                        d.severity = Severity::Warning;
                        d.help = Some("skipped (--lenient)".into());
                    }
                    self.diag(d.in_file(file));
                }
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unsupported_commands_are_errors_unless_lenient() {
        let text = "rete-net -l x.soarx\nsp {a (state <s>) --> (<s> ^x 1)}\n";
        let strict = load_str("x.soar", text, &LoadOptions::default());
        assert!(strict.has_errors());
        assert_eq!(strict.productions().count(), 1);
        let lenient = load_str("x.soar", text, &LoadOptions { lenient: true });
        assert!(!lenient.has_errors());
        assert_eq!(lenient.diagnostics.len(), 1);
        assert_eq!(lenient.diagnostics[0].severity, Severity::Warning);
    }

    #[test]
    fn popd_without_pushd_and_missing_source_are_reported() {
        let l = load_str(
            "dir/x.soar",
            "popd\nsource nowhere.soar\n",
            &LoadOptions::default(),
        );
        let codes: Vec<_> = l.diagnostics.iter().map(|d| d.code).collect();
        assert_eq!(codes, ["lang::popd-without-pushd", "lang::cannot-read"]);
    }

    #[test]
    fn normalize_removes_dots() {
        assert_eq!(normalize(Path::new("a/b/../c/./d")), PathBuf::from("a/c/d"));
        assert_eq!(normalize(Path::new("../x")), PathBuf::from("../x"));
    }

    #[test]
    fn invalid_utf8_keeps_offsets() {
        let (s, bad) = decode(vec![b'a', 0xff, b'b']);
        assert_eq!(s.len(), 3);
        assert_eq!(bad, Some(1));
    }
}
