//! Golden tests of diagnostics: every file in `tests/lang/malformed/` is a rule file with a
//! mistake. Each starts with `# expect: LINE:COL CODE` lines naming every diagnostic it must
//! produce (errors and warnings, in order); the rendered report (file, line, column, the
//! line with a caret, what was expected, the hint) is compared with its insta snapshot.

use cognicell::lang::{check, load};
use std::path::Path;

/// `(line, column, code)` of every diagnostic, and the rendered report.
fn diagnose(rel: &str) -> (Vec<String>, String) {
    let mut loaded = load::load_file(rel, &load::LoadOptions::default());
    let more = check::check(&loaded);
    loaded.diagnostics.extend(more);
    loaded.diagnostics.sort_by_key(|d| (d.file, d.span.start));
    let found = loaded
        .diagnostics
        .iter()
        .map(|d| {
            let (l, c) = loaded.sources.line_col(d.file, d.span.start);
            format!("{l}:{c} {}", d.code)
        })
        .collect();
    (found, loaded.render_diagnostics(false))
}

fn expectations(text: &str) -> Vec<String> {
    text.lines()
        .filter_map(|l| l.strip_prefix("# expect: "))
        .map(|s| s.trim().to_string())
        .collect()
}

#[test]
fn every_malformed_input_reports_the_right_place_and_message() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/lang/malformed");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .expect("tests/lang/malformed exists")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".soar"))
        .collect();
    names.sort();
    assert!(names.len() >= 40, "only {} malformed inputs", names.len());
    let print = std::env::var_os("LANG_MALFORMED_PRINT").is_some();
    let mut mismatches = Vec::new();
    for name in &names {
        let rel = format!("tests/lang/malformed/{name}");
        let bytes = std::fs::read(dir.join(name)).expect("readable");
        let expected = expectations(&String::from_utf8_lossy(&bytes));
        let (found, rendered) = diagnose(&rel);
        if print {
            println!("== {name}\n{}", found.join("\n"));
        }
        assert!(!found.is_empty(), "{name}: no diagnostic at all");
        if found != expected {
            mismatches.push(format!("{name}: expected {expected:?}, found {found:?}"));
        }
        let stem = name.trim_end_matches(".soar");
        insta::assert_snapshot!(stem, rendered);
    }
    assert!(mismatches.is_empty(), "{}", mismatches.join("\n"));
}
