//! The Soar agent corpus as black-box tests: every agent in the expectations file that is
//! not marked as a known miss must end as Soar does (and match Soar's `watch 1` trace line
//! for line where one is given).

use cognicell::conformance::{Verdict, read_expectations, run_all, table};
use std::path::Path;

#[test]
fn soar_agents_end_as_soar_does() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = root.join("../shared/soar-agents");
    if !dir.exists() {
        eprintln!(
            "skipped: {} is absent (the Soar agents live in ../shared/soar-agents)",
            dir.display()
        );
        return;
    }
    let ex =
        read_expectations(&root.join("tests/conformance/soar-agents.toml")).expect("expectations");
    let rows = run_all(&dir, &ex, false);
    let report = table(&rows);
    eprintln!("{report}");
    let passed = rows.iter().filter(|r| r.verdict == Verdict::Pass).count();
    assert!(
        rows.iter().all(|r| !matches!(r.verdict, Verdict::Miss(_))),
        "{report}"
    );
    assert!(passed >= 11, "{report}");
}
