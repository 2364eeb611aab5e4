//! `cognicell bench` from the outside: it names the build that made its figures (so a
//! figure quoted from the plain build is not taken for the PGO build's), then one row per
//! workload with a positive median.

use assert_cmd::Command;

#[test]
fn bench_names_its_build_then_reports_positive_medians() {
    let out = Command::cargo_bin("cognicell")
        .expect("binary built")
        .args(["bench", "lang"])
        .output()
        .expect("runs");
    assert!(out.status.success(), "exit {:?}", out.status);
    let text = String::from_utf8(out.stdout).expect("UTF-8");
    let mut lines = text.lines();
    // Built by cargo for the tests, never by scripts/pgo-build.
    let build = if cfg!(debug_assertions) {
        "debug"
    } else {
        "release"
    };
    assert_eq!(lines.next(), Some(format!("build: {build}").as_str()));
    assert!(lines.next().is_some_and(|h| h.starts_with("workload")));
    let rows: Vec<(&str, f64)> = lines
        .map(|l| {
            let mut f = l.split_whitespace();
            let name = f.next().expect("a workload name");
            let v = f.next().and_then(|v| v.parse().ok()).expect("a median");
            (name, v)
        })
        .collect();
    assert!(!rows.is_empty(), "no workload rows in:\n{text}");
    for (name, v) in rows {
        assert!(name.starts_with("lang."), "{name}");
        assert!(v > 0.0, "{name}: {v}");
    }
}
