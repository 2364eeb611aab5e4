//! The real Soar agents in `../shared/soar-agents` (and the benchmark files in
//! `../shared/bench`) as black-box tests of the rule language: every top-level agent loads
//! with `source` resolved and passes Soar's pre-load checks with no error, every `.soar` file
//! parses without a diagnostic, and every file survives print → parse unchanged.
//! Skipped, with a message, when the shared folder is absent.

use cognicell::lang::ast::Item;
use cognicell::lang::{check, load, parse_str, print};
use std::path::{Path, PathBuf};

const AGENTS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/soar-agents");
const BENCH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/bench");

fn present(dir: &str) -> bool {
    if Path::new(dir).is_dir() {
        true
    } else {
        eprintln!("skipped: {dir} is absent (the shared agent corpus is not on this machine)");
        false
    }
}

fn soar_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = entries.filter_map(|e| e.ok()).map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            soar_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "soar") {
            out.push(p);
        }
    }
}

/// The agents Soar runs directly (the others are sourced by them).
fn top_level_agents() -> Vec<PathBuf> {
    let mut out = Vec::new();
    for sub in ["soar-unit", "jsoar", "soar-perf"] {
        let mut files = Vec::new();
        soar_files(&Path::new(AGENTS).join(sub), &mut files);
        out.extend(files);
    }
    out.push(Path::new(AGENTS).join("agents/water-jug-simple/water-jug.soar"));
    out
}

/// Productions written as `sp {` at the start of a line (an independent count).
fn sp_lines(text: &str) -> usize {
    text.lines()
        .filter(|l| l.trim_start().starts_with("sp {"))
        .count()
}

#[test]
fn every_top_level_agent_loads_and_checks_without_errors() {
    if !present(AGENTS) {
        return;
    }
    let agents = top_level_agents();
    assert!(agents.len() >= 19, "found only {} agents", agents.len());
    let mut failures = Vec::new();
    for path in &agents {
        let mut loaded = load::load_file(path, &load::LoadOptions::default());
        let more = check::check(&loaded);
        loaded.diagnostics.extend(more);
        if loaded.has_errors() {
            failures.push(loaded.render_diagnostics(false));
        }
        // every production of every file read is loaded, gp or not
        let written: usize = loaded.sources.iter().map(|(_, f)| sp_lines(&f.text)).sum();
        assert_eq!(
            loaded.productions().count(),
            written,
            "{}: productions loaded vs `sp {{` lines in the files read",
            path.display()
        );
        assert!(written > 0, "{}", path.display());
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn water_jug_follows_source_pushd_and_popd() {
    if !present(AGENTS) {
        return;
    }
    let root = Path::new(AGENTS).join("agents/water-jug-simple");
    let loaded = load::load_file(root.join("water-jug.soar"), &load::LoadOptions::default());
    assert!(!loaded.has_errors(), "{}", loaded.render_diagnostics(false));
    let mut on_disk = Vec::new();
    soar_files(&root, &mut on_disk);
    // every file in the agent's folder is sourced exactly once
    let mut read: Vec<PathBuf> = loaded
        .sources
        .iter()
        .map(|(_, f)| std::fs::canonicalize(&f.path).expect("sourced file exists"))
        .collect();
    read.sort();
    let mut expected: Vec<PathBuf> = on_disk
        .iter()
        .map(|p| std::fs::canonicalize(p).expect("exists"))
        .collect();
    expected.sort();
    assert_eq!(read, expected);
    // `learn --off` and `multi-attributes jug 3` from _firstload.soar come through as directives
    let directives: Vec<_> = loaded.directives().cloned().collect();
    assert!(directives.contains(&cognicell::lang::directive::Directive::Learn(false)));
    assert!(
        directives.contains(&cognicell::lang::directive::Directive::MultiAttributes {
            attr: "jug".into(),
            n: 3
        })
    );
}

#[test]
fn every_soar_file_parses_without_a_diagnostic() {
    let mut files = Vec::new();
    if present(AGENTS) {
        soar_files(Path::new(AGENTS), &mut files);
    }
    if present(BENCH) {
        soar_files(Path::new(BENCH), &mut files);
    }
    let mut problems = Vec::new();
    for path in &files {
        let text = std::fs::read_to_string(path).expect("agent files are UTF-8");
        let (items, diags) = parse_str(&text);
        if !diags.is_empty() {
            problems.push(format!("{}: {:?}", path.display(), diags[0].message));
        }
        let productions = items
            .iter()
            .filter(|i| matches!(i, Item::Production(_)))
            .count();
        assert_eq!(productions, sp_lines(&text), "{}", path.display());
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn every_soar_file_survives_print_then_parse() {
    let mut files = Vec::new();
    if present(AGENTS) {
        soar_files(Path::new(AGENTS), &mut files);
    }
    if present(BENCH) {
        soar_files(Path::new(BENCH), &mut files);
    }
    for path in &files {
        let text = std::fs::read_to_string(path).expect("agent files are UTF-8");
        let (items, _) = parse_str(&text);
        let printed = print::print_items(&items);
        let (again, diags) = parse_str(&printed);
        assert!(diags.is_empty(), "{}: {:?}", path.display(), diags.first());
        assert_eq!(items, again, "{}", path.display());
        // printing is idempotent
        assert_eq!(print::print_items(&again), printed, "{}", path.display());
    }
}
