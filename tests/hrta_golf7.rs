//! The validated workplace of paper 2 (`examples/workplaces/golf7.toml`): the simulated
//! timeline has the rows of Tables 4 and 5, the total time is within 1.0 s of the measured
//! 57.85 s, and the walking distance is closer to the measured 13.85 m than the paper's
//! simulator (10.10 m). Prints the per-skill comparison. The measured figures are read from
//! `../shared/reference/hrta-tables.md`; without that file the comparison is skipped.

use cognicell::hrta::report::Report;
use cognicell::hrta::{EndReason, load};
use std::path::Path;

const REFERENCE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../shared/reference/hrta-tables.md"
);
const GOLF7: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/examples/workplaces/golf7.toml"
);

/// One row of a reference table: task, skill, label, then the numeric columns.
type Row = (usize, usize, String, Vec<f64>);

/// The rows of the markdown table under `heading`.
fn table(text: &str, heading: &str) -> Vec<Row> {
    let body = &text[text.find(heading).expect("table heading")..];
    body.lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .filter_map(|l| {
            let cells: Vec<&str> = l.trim_matches('|').split('|').map(str::trim).collect();
            let task = cells.first()?.parse().ok()?;
            let skill = cells.get(1)?.parse().ok()?;
            let nums = cells[3..].iter().filter_map(|c| c.parse().ok()).collect();
            Some((task, skill, cells[2].to_string(), nums))
        })
        .collect()
}

#[test]
fn golf7_reproduces_the_measured_cycle() {
    let Ok(reference) = std::fs::read_to_string(REFERENCE) else {
        eprintln!("skipped: {REFERENCE} not found (the shared reference data is absent)");
        return;
    };
    let times = table(&reference, "## Table 4");
    let dists = table(&reference, "## Table 5");
    assert_eq!(times.len(), 16);
    let wp = load(Path::new(GOLF7)).unwrap();
    let alloc = wp.default_allocation.clone().unwrap();
    let report = Report::simulate(&wp, &alloc, &wp.weights);
    assert_eq!(report.outcome.end, EndReason::Finished);
    let rows: Vec<_> = report.rows_of(0).collect();
    assert_eq!(
        rows.len(),
        times.len(),
        "one row per terminated skill of Table 4"
    );

    eprintln!(
        "{:>2} {:>2} {:<27} | {:>6} {:>6} {:>6} | {:>6} {:>6} {:>6} | {:>5} {:>5} {:>5} | {:>5} {:>5} {:>5}",
        "t",
        "s",
        "terminated skill",
        "meas",
        "paper",
        "ours",
        "meas",
        "paper",
        "ours",
        "meas",
        "paper",
        "ours",
        "meas",
        "paper",
        "ours"
    );
    eprintln!(
        "{:>34} | {:^20} | {:^20} | {:^17} | {:^17}",
        "", "incr s", "total s", "incr m", "total m"
    );
    for ((r, t), d) in rows.iter().zip(&times).zip(&dists) {
        assert_eq!((r.task, r.skill), (t.0, t.1));
        assert_eq!(r.name, t.2, "skill labels follow the paper's table");
        // Table 4 columns: meas incr, meas total, σ incr, σ total, sim incr, sim total.
        // Table 5 columns: meas incr, meas total, sim incr, sim total.
        eprintln!(
            "{:>2} {:>2} {:<27} | {:>6.2} {:>6.2} {:>6.2} | {:>6.2} {:>6.2} {:>6.2} | {:>5.2} {:>5.2} {:>5.2} | {:>5.2} {:>5.2} {:>5.2}",
            r.task,
            r.skill,
            r.name,
            t.3[0],
            t.3[4],
            r.incr_s,
            t.3[1],
            t.3[5],
            r.total_s,
            d.3[0],
            d.3[2],
            r.incr_m,
            d.3[1],
            d.3[3],
            r.total_m
        );
    }
    let mae = |f: &dyn Fn(usize) -> f64| (0..rows.len()).map(f).sum::<f64>() / rows.len() as f64;
    eprintln!(
        "mean |error| per skill: time paper {:.2} s, ours {:.2} s; distance paper {:.2} m, ours {:.2} m",
        mae(&|i| (times[i].3[4] - times[i].3[0]).abs()),
        mae(&|i| (rows[i].incr_s - times[i].3[0]).abs()),
        mae(&|i| (dists[i].3[2] - dists[i].3[0]).abs()),
        mae(&|i| (rows[i].incr_m - dists[i].3[0]).abs()),
    );
    // Screwing and clip mounting take workplan times (the measured means): leave them out
    // to see how well MTM-UAS codes plus simulated walking predict the rest.
    let calibrated = |i: usize| {
        let (t, k) = (rows[i].task, rows[i].skill);
        (1..=wp.tasks.len()).contains(&t) && {
            let s = &wp.tasks[t - 1].skills[k - 1];
            s.mtm.is_none() && s.time_s[0] > 0.0
        }
    };
    let rest: Vec<usize> = (0..rows.len()).filter(|&i| !calibrated(i)).collect();
    let mae_rest =
        |f: &dyn Fn(usize) -> f64| rest.iter().map(|&i| f(i)).sum::<f64>() / rest.len() as f64;
    eprintln!(
        "without the {} workplan-time skills: time paper {:.2} s, ours {:.2} s",
        rows.len() - rest.len(),
        mae_rest(&|i| (times[i].3[4] - times[i].3[0]).abs()),
        mae_rest(&|i| (rows[i].incr_s - times[i].3[0]).abs()),
    );
    let measured_time = times.last().unwrap().3[1];
    let measured_dist = dists.last().unwrap().3[1];
    let paper_dist = dists.last().unwrap().3[3];
    let ours = report.outcome.agents[0].clone();
    let time_err = ours.time_s - measured_time;
    let dist_err = ours.walking_m - measured_dist;
    eprintln!(
        "total: {:.2} s vs {measured_time} s measured ({time_err:+.2} s); walking {:.2} m vs {measured_dist} m measured ({:+.1} %), paper's simulator {paper_dist} m ({:+.1} %)",
        ours.time_s,
        ours.walking_m,
        100.0 * dist_err / measured_dist,
        100.0 * (paper_dist - measured_dist) / measured_dist
    );
    assert!(time_err.abs() < 1.0, "total time {:.2} s", ours.time_s);
    assert!(
        dist_err.abs() < (paper_dist - measured_dist).abs() / 2.0,
        "walking {:.2} m should be at least twice as close to {measured_dist} m as {paper_dist} m",
        ours.walking_m
    );
}
