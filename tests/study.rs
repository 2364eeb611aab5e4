//! The simulation study: a small study file runs, its CSV has the right columns and rows,
//! an interrupted run resumes without duplicating rows, shards merged equal the unsharded
//! run, bad study files are refused with exit code 2, and the report writes its figures.

use assert_cmd::Command;
use cognicell::study::{self, FACTORS, MEASURES, RunOptions, Study, TIMING};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

const SMALL: &str = "tests/data/studies/small.toml";

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cognicell-study-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn read(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut rd = csv::Reader::from_path(path).unwrap();
    let h = rd.headers().unwrap().iter().map(String::from).collect();
    let rows = rd
        .records()
        .map(|r| r.unwrap().iter().map(String::from).collect())
        .collect();
    (h, rows)
}

/// Rows without the timing columns, as a set.
fn untimed(h: &[String], rows: &[Vec<String>]) -> BTreeSet<Vec<String>> {
    rows.iter()
        .map(|r| {
            r.iter()
                .zip(h)
                .filter(|(_, c)| !TIMING.contains(&c.as_str()))
                .map(|(v, _)| v.clone())
                .collect()
        })
        .collect()
}

fn opts(out: &Path) -> RunOptions {
    RunOptions {
        out: out.to_path_buf(),
        jobs: 2,
        ..RunOptions::default()
    }
}

#[test]
fn small_study_runs_with_the_right_columns_and_rows() {
    let s = Study::load(Path::new(SMALL)).unwrap();
    // 2 models × 1 supply × 1 k × planner off/on × 2 seeds.
    assert_eq!(s.cells().len(), 8);
    let out = tmp("small");
    let sum = study::run(&s, &opts(&out)).unwrap();
    assert_eq!((sum.cells, sum.kept, sum.ran), (8, 0, 8));
    let (h, rows) = read(&out.join("runs.csv"));
    let want: Vec<String> = FACTORS
        .iter()
        .chain(MEASURES.iter())
        .map(|s| s.to_string())
        .collect();
    assert_eq!(h, want);
    assert_eq!(rows.len(), 8);
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let cells: BTreeSet<usize> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
    assert_eq!(cells, (0..8).collect());
    let models: BTreeSet<&str> = rows.iter().map(|r| r[col("model")].as_str()).collect();
    assert_eq!(models, BTreeSet::from(["slab-8", "block-8"]));
    let seeds: BTreeSet<&str> = rows.iter().map(|r| r[col("seed")].as_str()).collect();
    assert_eq!(seeds, BTreeSet::from(["1", "2"]));
    for r in &rows {
        assert_eq!(r[col("complete")], "true", "{r:?}");
        let manual: usize = r[col("manual_steps")].parse().unwrap();
        assert_eq!(
            r[col("manual_positions")].split_whitespace().count(),
            manual
        );
        assert!(r[col("graph_nodes")].parse::<u64>().unwrap() > 8);
        assert_eq!(r[col("planner_k")].is_empty(), r[col("planner")] == "off");
    }
}

#[test]
fn an_interrupted_run_resumes_without_duplicating_rows() {
    let s = Study::load(Path::new(SMALL)).unwrap();
    let out = tmp("resume");
    study::run(&s, &opts(&out)).unwrap();
    let csv = out.join("runs.csv");
    let (h, full) = read(&csv);
    // Keep the header and three rows, and a torn fourth line, as a killed run would leave.
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let torn = &lines[4][..lines[4].len() / 2];
    std::fs::write(&csv, format!("{}\n{torn}", lines[..4].join("\n"))).unwrap();
    let sum = study::run(&s, &opts(&out)).unwrap();
    assert_eq!((sum.kept, sum.ran), (3, 5));
    let (h2, again) = read(&csv);
    assert_eq!(h2, h);
    assert_eq!(again.len(), 8);
    let cells: BTreeSet<&str> = again.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(cells.len(), 8);
    // The three kept rows are kept as they were (timings included).
    for r in &full[..3] {
        assert!(again.contains(r));
    }
    assert_eq!(untimed(&h, &again), untimed(&h, &full));
    // A third run has nothing to do.
    let sum = study::run(&s, &opts(&out)).unwrap();
    assert_eq!((sum.kept, sum.ran), (8, 0));
    assert_eq!(read(&csv).1.len(), 8);
}

#[test]
fn shards_merged_equal_the_unsharded_run() {
    let s = Study::load(Path::new(SMALL)).unwrap();
    let whole = tmp("whole");
    study::run(&s, &opts(&whole)).unwrap();
    let sharded = tmp("sharded");
    let mut sizes = Vec::new();
    for i in 1..=3 {
        let o = RunOptions {
            shard: Some((i, 3)),
            ..opts(&sharded)
        };
        sizes.push(study::run(&s, &o).unwrap().ran);
    }
    assert_eq!(sizes.iter().sum::<usize>(), 8);
    let merged = tmp("merged");
    assert_eq!(study::merge(&[sharded], &merged).unwrap(), 8);
    let (h, a) = read(&whole.join("runs.csv"));
    let (h2, b) = read(&merged.join("runs.csv"));
    assert_eq!(h, h2);
    assert_eq!(untimed(&h, &a), untimed(&h, &b));
    // Merged rows are in cell order.
    let idx: Vec<usize> = b.iter().map(|r| r[0].parse().unwrap()).collect();
    assert!(idx.windows(2).all(|w| w[0] < w[1]));
}

#[test]
fn paired_bootstrap_is_seeded_and_brackets_the_mean() {
    let off = [3.0, 4.0, 2.0, 5.0, 3.0, 4.0];
    let on = [1.0, 2.0, 2.0, 3.0, 1.0, 3.0];
    let a = study::report::paired(&off, &on, 500, 7).unwrap();
    let b = study::report::paired(&off, &on, 500, 7).unwrap();
    assert_eq!(a.ci, b.ci);
    let diff: f64 = on.iter().zip(&off).map(|(x, y)| x - y).sum::<f64>() / 6.0;
    assert!((a.diff - diff).abs() < 1e-12);
    assert!(a.ci.0 <= a.diff && a.diff <= a.ci.1);
    assert_eq!(a.fewer_equal_more, (5, 1, 0));
    assert!(a.dz.unwrap() < 0.0);
}

fn cli() -> Command {
    Command::cargo_bin("cognicell").unwrap()
}

/// `cognicell study run` on a study file written with `text` as `name` in folder `d`.
fn run_study_text(d: &Path, name: &str, text: &str) -> std::process::Output {
    let f = d.join(name);
    std::fs::write(&f, text).unwrap();
    cli()
        .args(["study", "run"])
        .arg(&f)
        .arg("--out")
        .arg(d.join("out"))
        .output()
        .unwrap()
}

#[test]
fn bad_study_files_exit_2_naming_the_field() {
    let d = tmp("bad");
    let cases = [
        ("typo = 1\n", "typo"),
        (
            "models = [\"plane-4\"]\nsupply = [\"sometimes\"]\nk = [1]\nplanner = [\"off\"]\nseeds = [1]\n[levels]\na = [\"basic\"]\n",
            "supply",
        ),
        (
            "models = [\"plane-4\"]\nsupply = [\"stochastic\"]\nk = [1]\nplanner = [\"off\"]\nseeds = [1]\n[levels]\na = [\"basic\", \"nope\"]\n",
            "levels.a",
        ),
        (
            "types = [9]\nsizes = [4]\nsupply = [\"stochastic\"]\nk = [1]\nplanner = [\"off\"]\nseeds = [1]\n[levels]\na = [\"basic\"]\n",
            "types",
        ),
        (
            "models = [\"plane-4\"]\nsupply = [\"stochastic\"]\nk = [1]\nplanner = [\"off\"]\nseeds = [1]\ndistractors = 4294967295\n[levels]\na = [\"basic\"]\n",
            "distractors: 4294967295: expected at most 10000",
        ),
        (
            "models = [\"plane-4\"]\nsupply = [\"stochastic\"]\nk = [18446744073709551615]\nplanner = [\"off\"]\nseeds = [1]\n[levels]\na = [\"basic\"]\n",
            "k: 18446744073709551615: expected 1 to 1000",
        ),
    ];
    for (i, (text, field)) in cases.iter().enumerate() {
        let out = run_study_text(&d, &format!("bad{i}.toml"), text);
        assert_eq!(out.status.code(), Some(2), "{text}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(field), "{field} not in {err}");
    }
    let out = cli()
        .args(["study", "run", SMALL, "--shard", "4/3"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    // A hundred thousand threads would take minutes to start for eight runs.
    let out = cli()
        .args(["study", "run", SMALL, "--jobs", "100000", "--out"])
        .arg(d.join("jobs"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--jobs 100000: expected at most 1024"),
        "{err}"
    );
}

#[test]
fn study_report_writes_the_tables_and_figures() {
    let d = tmp("report");
    cli()
        .args(["study", "run", SMALL, "--out"])
        .arg(&d)
        .assert()
        .success();
    cli().args(["study", "report"]).arg(&d).assert().success();
    let md = std::fs::read_to_string(d.join("report.md")).unwrap();
    for want in [
        "## Figure 5",
        "## Figure 6",
        "## Figure 7",
        "Paired comparison",
        "| 2 | 8 |",
    ] {
        assert!(md.contains(want), "{want} not in report");
    }
    for f in [
        "fig5-state-graphs.svg",
        "fig6-assembly-time.svg",
        "fig7-manual-steps.svg",
    ] {
        let svg = std::fs::read_to_string(d.join(f)).unwrap();
        assert!(
            svg.contains("<svg") && svg.contains("planner") || f.starts_with("fig5"),
            "{f}"
        );
        assert!(
            svg.contains("<polyline") || svg.contains("<path"),
            "{f} has no lines"
        );
    }
}

#[test]
fn shards_partition_the_design_for_any_count() {
    let s = Study::load(Path::new("examples/studies/paper1.toml")).unwrap();
    // 420 model/k pairs × 2 level sets × 2 supplies × planner off/on × 10 seeds.
    assert_eq!(s.cells().len(), 420 * 2 * 2 * 2 * 10);
    assert!(
        s.cells()
            .iter()
            .all(|c| c.k <= s.models[c.model].product.len())
    );
    for n in [1, 2, 3, 7, 64] {
        let mut seen = vec![0u8; s.cells().len()];
        for i in 1..=n {
            for c in s.shard(i, n) {
                seen[c.index] += 1;
            }
        }
        assert!(
            seen.iter().all(|&x| x == 1),
            "shards of {n} do not partition"
        );
    }
}

#[test]
fn cli_shards_and_merge_equal_the_unsharded_cli_run() {
    let d = tmp("cli-shards");
    let (a, b) = (d.join("a"), d.join("b"));
    cli()
        .args(["study", "run", SMALL, "--jobs", "1", "--out"])
        .arg(&a)
        .assert()
        .success();
    for sh in ["1/2", "2/2"] {
        cli()
            .args(["study", "run", SMALL, "--shard", sh, "--out"])
            .arg(&b)
            .assert()
            .success();
    }
    cli().args(["study", "merge"]).arg(&b).assert().success();
    let (h, x) = read(&a.join("runs.csv"));
    let (h2, y) = read(&b.join("runs.csv"));
    assert_eq!(h, h2);
    assert_eq!(x.len(), 8);
    assert_eq!(untimed(&h, &x), untimed(&h, &y));
}

/// A model whose state graph is far too large to count (a 64-part plate under the
/// adjacency rule) fails its cell within seconds, naming the limit, instead of holding
/// the study for hours (its states once also fell into one hash chain).
#[test]
fn a_graph_too_large_to_count_fails_its_cell_naming_the_limit() {
    let out = run_study_text(
        &tmp("huge-graph"),
        "huge.toml",
        "types = [1]\nsizes = [64]\nsupply = [\"deterministic\"]\nk = [1]\nplanner = [\"off\"]\nseeds = [1]\n[levels]\nscenario-1 = [\"basic\", \"adjacency\"]\n",
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("plane-64"), "{err}");
    assert!(err.contains("more than 20000000 states"), "{err}");
}
