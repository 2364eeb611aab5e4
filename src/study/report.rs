//! `cognicell study report`: paper 1's analyses of a study's CSV as Markdown tables and SVG
//! plots (Figure 5: state graphs, Figure 6: assembly time, Figure 7: manual steps), plus the
//! paired comparison of manual steps with the planner and without.

use super::{StudyError, Table, read_dirs};
use plotters::prelude::*;
use rand::RngExt;
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;
use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// One run, as the report needs it.
#[derive(Clone, Debug)]
struct Run {
    model: String,
    mtype: u8,
    size: usize,
    levels: String,
    supply: String,
    k: usize,
    planner: bool,
    seed: String,
    basic_nodes: Option<f64>,
    basic_s: Option<f64>,
    nodes: Option<f64>,
    prepare_s: Option<f64>,
    kernel_s: Option<f64>,
    planner_s: Option<f64>,
    complete: Option<bool>,
    refused: Option<f64>,
    manual: Option<f64>,
    positions: Vec<f64>,
}

fn runs(t: &Table) -> Result<Vec<Run>, StudyError> {
    let need = |n: &str| {
        t.col(n)
            .ok_or_else(|| StudyError::Input(format!("the CSV has no `{n}` column")))
    };
    let (model, mtype, size, levels, supply, k, planner, seed) = (
        need("model")?,
        need("type")?,
        need("size")?,
        need("levels")?,
        need("supply")?,
        need("k")?,
        need("planner")?,
        need("seed")?,
    );
    let opt = |n: &str| t.col(n);
    let (basic_nodes, basic_s, nodes, prep, kern, plan, complete, refused, manual, pos) = (
        opt("basic_nodes"),
        opt("basic_seconds"),
        opt("graph_nodes"),
        opt("prepare_seconds"),
        opt("kernel_seconds"),
        opt("planner_seconds"),
        opt("complete"),
        opt("refused"),
        opt("manual_steps"),
        opt("manual_positions"),
    );
    let f = |r: &[String], c: Option<usize>| c.and_then(|c| r[c].parse::<f64>().ok());
    Ok(t.rows
        .iter()
        .map(|r| Run {
            model: r[model].clone(),
            mtype: r[mtype].parse().unwrap_or(0),
            size: r[size].parse().unwrap_or(0),
            levels: r[levels].clone(),
            supply: r[supply].clone(),
            k: r[k].parse().unwrap_or(0),
            planner: r[planner] == "on",
            seed: r[seed].clone(),
            basic_nodes: f(r, basic_nodes),
            basic_s: f(r, basic_s),
            nodes: f(r, nodes),
            prepare_s: f(r, prep),
            kernel_s: f(r, kern),
            planner_s: f(r, plan),
            complete: complete.map(|c| r[c] == "true"),
            refused: f(r, refused),
            manual: f(r, manual),
            positions: {
                let size: f64 = r[size].parse().unwrap_or(1.0);
                pos.map(|c| {
                    r[c].split_whitespace()
                        .filter_map(|p| p.parse::<f64>().ok())
                        .map(|p| p / size.max(1.0))
                        .collect()
                })
                .unwrap_or_default()
            },
        })
        .collect())
}

fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

fn sd(v: &[f64]) -> Option<f64> {
    let m = mean(v)?;
    (v.len() > 1)
        .then(|| (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt())
}

/// A Markdown table of series (rows) over the x values `xs` (columns headed `{x}={value}`),
/// each cell the series' y at that x with `digits` decimals, then a blank line.
fn series_table(md: &mut String, x: &str, xs: &[usize], series: &[Series], digits: usize) {
    let _ = write!(md, "| series |");
    for v in xs {
        let _ = write!(md, " {x}={v} |");
    }
    let _ = writeln!(md);
    let _ = writeln!(md, "|---|{}", "---:|".repeat(xs.len()));
    for (name, points) in series {
        let _ = write!(md, "| {name} |");
        for v in xs {
            let y = points.iter().find(|p| p.0 == *v as f64).map(|p| p.1);
            let _ = write!(md, " {} |", fmt(y, digits));
        }
        let _ = writeln!(md);
    }
    let _ = writeln!(md);
}

fn fmt(v: Option<f64>, d: usize) -> String {
    v.map_or("–".into(), |x| format!("{x:.d$}"))
}

/// The paired comparison of manual steps, planner on vs off.
#[derive(Clone, Debug)]
pub struct Paired {
    /// Pairs (same model, levels, supply, k, seed).
    pub n: usize,
    /// Mean manual steps without the planner.
    pub off: f64,
    /// With it.
    pub on: f64,
    /// Mean difference on − off.
    pub diff: f64,
    /// Standardized mean difference d_z = mean / sd of the differences.
    pub dz: Option<f64>,
    /// 95 % bootstrap confidence interval of the mean difference.
    pub ci: (f64, f64),
    /// Pairs where the planner gave fewer, equal, more manual steps.
    pub fewer_equal_more: (usize, usize, usize),
}

/// Mean of `diffs`, effect size and a seeded percentile-bootstrap 95 % CI.
pub fn paired(off: &[f64], on: &[f64], resamples: usize, seed: u64) -> Option<Paired> {
    if off.is_empty() || off.len() != on.len() {
        return None;
    }
    let d: Vec<f64> = on.iter().zip(off).map(|(a, b)| a - b).collect();
    let n = d.len();
    let m = mean(&d)?;
    let dz = sd(&d).filter(|s| *s > 0.0).map(|s| m / s);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut means: Vec<f64> = (0..resamples)
        .map(|_| (0..n).map(|_| d[rng.random_range(0..n)]).sum::<f64>() / n as f64)
        .collect();
    means.sort_by(f64::total_cmp);
    let q = |p: f64| means[((p * (means.len() - 1) as f64).round() as usize).min(means.len() - 1)];
    let ci = if means.is_empty() {
        (m, m)
    } else {
        (q(0.025), q(0.975))
    };
    Some(Paired {
        n,
        off: mean(off)?,
        on: mean(on)?,
        diff: m,
        dz,
        ci,
        fewer_equal_more: (
            d.iter().filter(|x| **x < 0.0).count(),
            d.iter().filter(|x| **x == 0.0).count(),
            d.iter().filter(|x| **x > 0.0).count(),
        ),
    })
}

type Series = (String, Vec<(f64, f64)>);

const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

fn draw_err(e: impl std::fmt::Display) -> StudyError {
    StudyError::Runtime(format!("plot: {e}"))
}

/// Axis numbers: plain below 10 000, powers of ten above.
fn ylabel_fmt(v: &f64) -> String {
    if v.abs() >= 1e4 {
        format!("{v:.0e}")
    } else if v.fract() == 0.0 {
        format!("{v:.0}")
    } else {
        format!("{v}")
    }
}

/// Draw line series in one panel.
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    xlabel: &str,
    ylabel: &str,
    series: &[Series],
    log_y: bool,
) -> Result<(), StudyError>
where
    DB::ErrorType: 'static,
{
    let pts: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.1.iter().copied())
        .filter(|p| p.1.is_finite() && (!log_y || p.1 > 0.0))
        .collect();
    if pts.is_empty() {
        return Ok(());
    }
    let (x0, x1) = pts
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let (y0, y1) = pts
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
    let x1 = if x1 > x0 { x1 } else { x0 + 1.0 };
    let mut b = ChartBuilder::on(area);
    b.caption(title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(60);
    macro_rules! body {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .x_desc(xlabel)
                .y_desc(ylabel)
                .x_label_formatter(&ylabel_fmt)
                .y_label_formatter(&ylabel_fmt)
                .draw()
                .map_err(draw_err)?;
            for (i, (name, s)) in series.iter().enumerate() {
                let c = COLORS[i % COLORS.len()];
                let s: Vec<(f64, f64)> = s
                    .iter()
                    .copied()
                    .filter(|p| p.1.is_finite() && (!log_y || p.1 > 0.0))
                    .collect();
                chart
                    .draw_series(LineSeries::new(s.clone(), c.stroke_width(2)))
                    .map_err(draw_err)?
                    .label(name.clone())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2))
                    });
                chart
                    .draw_series(s.iter().map(|p| Circle::new(*p, 3, c.filled())))
                    .map_err(draw_err)?;
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperLeft)
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(draw_err)?;
        }};
    }
    if log_y {
        let (lo, hi) = (y0 / 2.0, y1 * 2.0);
        body!(
            b.build_cartesian_2d(x0..x1, (lo..hi).log_scale())
                .map_err(draw_err)?
        );
    } else {
        let hi = if y1 > 0.0 { y1 * 1.1 } else { 1.0 };
        body!(b.build_cartesian_2d(x0..x1, 0.0..hi).map_err(draw_err)?);
    }
    Ok(())
}

/// Panels side by side in one SVG file.
fn svg(path: &Path, panels: &[(String, &str, &str, Vec<Series>, bool)]) -> Result<(), StudyError> {
    let w = 520 * panels.len() as u32;
    let root = SVGBackend::new(path, (w, 420)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err)?;
    let areas = root.split_evenly((1, panels.len()));
    for (a, (t, x, y, s, log)) in areas.iter().zip(panels) {
        panel(a, t, x, y, s, *log)?;
    }
    root.present().map_err(draw_err)?;
    Ok(())
}

fn group<K: Ord, F: Fn(&Run) -> Option<f64>>(
    runs: &[&Run],
    key: impl Fn(&Run) -> K,
    val: F,
) -> BTreeMap<K, Vec<f64>> {
    let mut m: BTreeMap<K, Vec<f64>> = BTreeMap::new();
    for r in runs {
        if let Some(v) = val(r) {
            m.entry(key(r)).or_default().push(v);
        }
    }
    m
}

/// Manual steps of the pairs in `rs` (same model, supply, k, seed; planner off and on).
fn pairs_of(rs: &[&Run]) -> (Vec<f64>, Vec<f64>) {
    let mut pairs: BTreeMap<(&str, &str, usize, &str), [Option<f64>; 2]> = BTreeMap::new();
    for r in rs {
        if let Some(v) = r.manual {
            let e = pairs
                .entry((&r.model, &r.supply, r.k, &r.seed))
                .or_default();
            e[r.planner as usize].get_or_insert(v);
        }
    }
    pairs
        .values()
        .filter_map(|[a, b]| Some(((*a)?, (*b)?)))
        .unzip()
}

fn time_ms(r: &Run) -> Option<f64> {
    Some((r.kernel_s? + r.planner_s.unwrap_or(0.0)) * 1e3)
}

/// What the report wrote.
#[derive(Clone, Debug)]
pub struct ReportOutput {
    /// The Markdown file.
    pub markdown: PathBuf,
    /// The SVG files.
    pub svgs: Vec<PathBuf>,
    /// Runs read.
    pub runs: usize,
}

/// Read the CSVs of `dir` and write `report.md` and the figures into `out`.
pub fn report(dir: &Path, out: &Path, title: &str) -> Result<ReportOutput, StudyError> {
    let table = read_dirs(&[dir.to_path_buf()])?;
    let all = runs(&table)?;
    std::fs::create_dir_all(out)
        .map_err(|e| StudyError::Runtime(format!("{}: {e}", out.display())))?;
    let mut md = String::new();
    let mut svgs = Vec::new();
    let refs: Vec<&Run> = all.iter().collect();
    let sets: Vec<String> = {
        let mut v: Vec<String> = Vec::new();
        for r in &all {
            if !v.contains(&r.levels) {
                v.push(r.levels.clone());
            }
        }
        v
    };
    let _ = writeln!(md, "# {title}\n");
    let _ = writeln!(
        md,
        "{} runs: {} models, level sets {}, supplies {}, k = {}…{}.\n",
        all.len(),
        group(&refs, |r| r.model.clone(), |_| Some(0.0)).len(),
        sets.join(", "),
        group(&refs, |r| r.supply.clone(), |_| Some(0.0))
            .keys()
            .cloned()
            .collect::<Vec<_>>()
            .join(", "),
        all.iter().map(|r| r.k).min().unwrap_or(0),
        all.iter().map(|r| r.k).max().unwrap_or(0),
    );

    // Correctness.
    let _ = writeln!(md, "## Correctness\n");
    let _ = writeln!(
        md,
        "| level set | planner | runs | complete | refused commands |"
    );
    let _ = writeln!(md, "|---|---|---:|---:|---:|");
    for s in &sets {
        for p in [false, true] {
            let rs: Vec<&&Run> = refs
                .iter()
                .filter(|r| &r.levels == s && r.planner == p)
                .collect();
            if rs.is_empty() {
                continue;
            }
            let _ = writeln!(
                md,
                "| {s} | {} | {} | {} | {} |",
                if p { "on" } else { "off" },
                rs.len(),
                rs.iter().filter(|r| r.complete == Some(true)).count(),
                rs.iter().filter_map(|r| r.refused).sum::<f64>()
            );
        }
    }
    let _ = writeln!(md);

    // Figure 5: state graphs per model: under the basic rule alone (as the paper) and under
    // each level set's planning criteria (hard criteria such as adjacency remove states).
    let _ = writeln!(md, "## Figure 5: state graphs\n");
    let basic_n = group(&refs, |r| (r.mtype, r.size), |r| r.basic_nodes);
    let basic_t = group(&refs, |r| (r.mtype, r.size), |r| r.basic_s);
    let set_n: Vec<BTreeMap<(u8, usize), Vec<f64>>> = sets
        .iter()
        .map(|s| {
            group(
                &refs,
                |r| (r.mtype, r.size),
                |r| r.nodes.filter(|_| &r.levels == s),
            )
        })
        .collect();
    let set_p: Vec<BTreeMap<(u8, usize), Vec<f64>>> = sets
        .iter()
        .map(|s| {
            group(
                &refs,
                |r| (r.mtype, r.size),
                |r| r.prepare_s.filter(|_| r.planner && &r.levels == s),
            )
        })
        .collect();
    let mut keys: Vec<(u8, usize)> = refs.iter().map(|r| (r.mtype, r.size)).collect();
    keys.sort();
    keys.dedup();
    let _ = write!(md, "| type | size | nodes (basic rule) | counting, ms |");
    for s in &sets {
        let _ = write!(md, " nodes ({s}) | planner preparation ({s}), ms |");
    }
    let _ = writeln!(md);
    let _ = writeln!(
        md,
        "|---:|---:|---:|---:|{}",
        "---:|---:|".repeat(sets.len())
    );
    let first = |m: &BTreeMap<(u8, usize), Vec<f64>>, k: &(u8, usize)| {
        m.get(k).and_then(|v| v.first().copied())
    };
    let avg = |m: &BTreeMap<(u8, usize), Vec<f64>>, k: &(u8, usize)| m.get(k).and_then(|v| mean(v));
    let mut by_type_n: BTreeMap<u8, Vec<(f64, f64)>> = BTreeMap::new();
    let mut by_type_t: BTreeMap<u8, Vec<(f64, f64)>> = BTreeMap::new();
    for k in &keys {
        let n = first(&basic_n, k);
        let t = avg(&basic_t, k).map(|x| x * 1e3);
        let _ = write!(md, "| {} | {} | {} | {} |", k.0, k.1, fmt(n, 0), fmt(t, 3));
        for i in 0..sets.len() {
            let _ = write!(
                md,
                " {} | {} |",
                fmt(first(&set_n[i], k), 0),
                fmt(avg(&set_p[i], k).map(|x| x * 1e3), 1)
            );
        }
        let _ = writeln!(md);
        if let Some(n) = n {
            by_type_n.entry(k.0).or_default().push((k.1 as f64, n));
        }
        if let Some(t) = t {
            by_type_t.entry(k.0).or_default().push((k.1 as f64, t));
        }
    }
    let _ = writeln!(md);
    let ser = |m: &BTreeMap<u8, Vec<(f64, f64)>>| -> Vec<Series> {
        m.iter()
            .map(|(t, v)| (format!("type {t}"), v.clone()))
            .collect()
    };
    if !by_type_n.is_empty() {
        let p = out.join("fig5-state-graphs.svg");
        svg(
            &p,
            &[
                (
                    "state-graph nodes (basic rule)".into(),
                    "components",
                    "nodes",
                    ser(&by_type_n),
                    true,
                ),
                (
                    "counting time (basic rule)".into(),
                    "components",
                    "ms",
                    ser(&by_type_t),
                    true,
                ),
            ],
        )?;
        let _ = writeln!(md, "![Figure 5](fig5-state-graphs.svg)\n");
        svgs.push(p);
    }

    // Figure 6: assembly time.
    let _ = writeln!(
        md,
        "## Figure 6: assembly time (kernel + planner CPU per run)\n"
    );
    let keyname = |p: bool, s: &str| format!("{} {s}", if p { "planner" } else { "kernel alone" });
    let by_size = group(&refs, |r| (r.planner, r.supply.clone(), r.size), time_ms);
    let max_size = all.iter().map(|r| r.size).max().unwrap_or(0);
    let largest: Vec<&Run> = refs
        .iter()
        .copied()
        .filter(|r| r.size == max_size)
        .collect();
    let by_k = group(&largest, |r| (r.planner, r.supply.clone(), r.k), time_ms);
    let to_series = |m: &BTreeMap<(bool, String, usize), Vec<f64>>| -> Vec<Series> {
        let mut s: BTreeMap<(bool, String), Vec<(f64, f64)>> = BTreeMap::new();
        for ((p, sup, x), v) in m {
            if let Some(y) = mean(v) {
                s.entry((*p, sup.clone())).or_default().push((*x as f64, y));
            }
        }
        s.into_iter()
            .map(|((p, sup), v)| (keyname(p, &sup), v))
            .collect()
    };
    let s6a = to_series(&by_size);
    let s6b = to_series(&by_k);
    if !s6a.is_empty() {
        let _ = writeln!(
            md,
            "Mean CPU milliseconds per run (kernel, plus planner queries when on; the planner's one-time preparation per model is in Figure 5's table):\n"
        );
        let sizes: Vec<usize> = {
            let mut v: Vec<usize> = all.iter().map(|r| r.size).collect();
            v.sort();
            v.dedup();
            v
        };
        series_table(&mut md, "n", &sizes, &s6a, 2);
        let over = |p: bool| {
            mean(
                &refs
                    .iter()
                    .filter(|r| r.planner == p)
                    .filter_map(|r| time_ms(r))
                    .collect::<Vec<_>>(),
            )
        };
        let qtime = mean(
            &refs
                .iter()
                .filter(|r| r.planner)
                .filter_map(|r| r.planner_s.map(|x| x * 1e3))
                .collect::<Vec<_>>(),
        );
        let _ = writeln!(
            md,
            "Over all runs: {} ms without the planner, {} ms with it (of which planner queries {} ms).\n",
            fmt(over(false), 2),
            fmt(over(true), 2),
            fmt(qtime, 2)
        );
        let ks: Vec<usize> = {
            let mut v: Vec<usize> = largest.iter().map(|r| r.k).collect();
            v.sort();
            v.dedup();
            v
        };
        let _ = writeln!(
            md,
            "At size {max_size}, by k (components fed at a time), ms per run:\n"
        );
        series_table(&mut md, "k", &ks, &s6b, 1);
        let p = out.join("fig6-assembly-time.svg");
        svg(
            &p,
            &[
                (
                    "assembly time vs size (mean over k, types)".into(),
                    "components",
                    "ms per run",
                    s6a,
                    false,
                ),
                (
                    format!("assembly time vs k (size {max_size})"),
                    "k (components fed at a time)",
                    "ms per run",
                    s6b,
                    false,
                ),
            ],
        )?;
        let _ = writeln!(md, "![Figure 6](fig6-assembly-time.svg)\n");
        svgs.push(p);
    }

    // Figure 7: manual steps, for level sets where any run had a manual step.
    let _ = writeln!(md, "## Figure 7: manual steps\n");
    let manual_sets: Vec<&String> = sets
        .iter()
        .filter(|s| {
            refs.iter()
                .any(|r| &r.levels == *s && r.manual.unwrap_or(0.0) > 0.0)
        })
        .collect();
    if manual_sets.is_empty() {
        let _ = writeln!(md, "No run had a manual step.\n");
    }
    let mut fig7: Vec<(String, &str, &str, Vec<Series>, bool)> = Vec::new();
    for s in &manual_sets {
        let rs: Vec<&Run> = refs.iter().copied().filter(|r| &r.levels == *s).collect();
        let m = group(&rs, |r| (r.planner, r.size), |r| r.manual);
        let _ = writeln!(md, "Level set `{s}`: mean manual steps per run\n");
        let _ = writeln!(md, "| size | planner off | planner on | change |");
        let _ = writeln!(md, "|---:|---:|---:|---:|");
        let sizes: Vec<usize> = {
            let mut v: Vec<usize> = rs.iter().map(|r| r.size).collect();
            v.sort();
            v.dedup();
            v
        };
        let (mut soff, mut son) = (Vec::new(), Vec::new());
        for size in &sizes {
            let off = m.get(&(false, *size)).and_then(|v| mean(v));
            let on = m.get(&(true, *size)).and_then(|v| mean(v));
            let ch = match (off, on) {
                (Some(a), Some(b)) if a > 0.0 => Some((b - a) / a * 100.0),
                _ => None,
            };
            let _ = writeln!(
                md,
                "| {size} | {} | {} | {} % |",
                fmt(off, 2),
                fmt(on, 2),
                fmt(ch, 1)
            );
            if let Some(v) = off {
                soff.push((*size as f64, v));
            }
            if let Some(v) = on {
                son.push((*size as f64, v));
            }
        }
        let _ = writeln!(md);
        // By type.
        let bt = group(&rs, |r| (r.mtype, r.planner), |r| r.manual);
        let _ = writeln!(md, "| type | planner off | planner on | change |");
        let _ = writeln!(md, "|---:|---:|---:|---:|");
        let types: Vec<u8> = {
            let mut v: Vec<u8> = rs.iter().map(|r| r.mtype).collect();
            v.sort();
            v.dedup();
            v
        };
        for t in types {
            let off = bt.get(&(t, false)).and_then(|v| mean(v));
            let on = bt.get(&(t, true)).and_then(|v| mean(v));
            let ch = match (off, on) {
                (Some(a), Some(b)) if a > 0.0 => Some((b - a) / a * 100.0),
                _ => None,
            };
            let _ = writeln!(
                md,
                "| {t} | {} | {} | {} % |",
                fmt(off, 2),
                fmt(on, 2),
                fmt(ch, 1)
            );
        }
        let _ = writeln!(md);
        // Positions.
        let pos = |p: bool| -> Vec<f64> {
            rs.iter()
                .filter(|r| r.planner == p)
                .flat_map(|r| r.positions.iter().copied())
                .collect()
        };
        let (poff, pon) = (pos(false), pos(true));
        let _ = writeln!(
            md,
            "Position of a manual step in the sequence (1 = the last step), pooled: without the planner mean {} (sd {}, {} steps), with it mean {} (sd {}, {} steps).\n",
            fmt(mean(&poff), 3),
            fmt(sd(&poff), 3),
            poff.len(),
            fmt(mean(&pon), 3),
            fmt(sd(&pon), 3),
            pon.len()
        );
        let hist = |v: &[f64]| -> Vec<(f64, f64)> {
            let mut b = [0usize; 10];
            for x in v {
                b[(((x - 1e-9) * 10.0).floor().max(0.0) as usize).min(9)] += 1;
            }
            let n = v.len().max(1) as f64;
            b.iter()
                .enumerate()
                .map(|(i, c)| ((i as f64 + 0.5) / 10.0, *c as f64 / n))
                .collect()
        };
        // Paired comparison, over the models that need the human at all (the paper leaves
        // out size 4 and type 5 for this reason).
        let needing: std::collections::BTreeSet<&str> = rs
            .iter()
            .filter(|r| r.manual.unwrap_or(0.0) > 0.0)
            .map(|r| r.model.as_str())
            .collect();
        let excluded: std::collections::BTreeSet<&str> = rs
            .iter()
            .map(|r| r.model.as_str())
            .filter(|m| !needing.contains(m))
            .collect();
        let rs_need: Vec<&Run> = rs
            .iter()
            .copied()
            .filter(|r| needing.contains(r.model.as_str()))
            .collect();
        let (off, on) = pairs_of(&rs_need);
        if !excluded.is_empty() {
            let _ = writeln!(
                md,
                "Models without any manual step in any run (left out of the paired comparison): {}.\n",
                excluded.iter().copied().collect::<Vec<_>>().join(", ")
            );
        }
        if let Some(p) = paired(&off, &on, 2000, 1) {
            let _ = writeln!(
                md,
                "Paired comparison (same model, supply, k and seed; planner on − off): {} pairs, mean manual steps {:.3} → {:.3}, difference {:.3} (95 % bootstrap CI {:.3} … {:.3}, 2000 resamples, seed 1), {} % change, effect size d_z = {}; the planner gave fewer manual steps in {}, as many in {}, more in {} pairs.\n",
                p.n,
                p.off,
                p.on,
                p.diff,
                p.ci.0,
                p.ci.1,
                fmt((p.off > 0.0).then(|| p.diff / p.off * 100.0), 1),
                fmt(p.dz, 2),
                p.fewer_equal_more.0,
                p.fewer_equal_more.1,
                p.fewer_equal_more.2
            );
        }
        let _ = writeln!(
            md,
            "| size | pairs | off | on | difference | 95 % CI | change | d_z | human position off (mean ± sd) | on |"
        );
        let _ = writeln!(md, "|---:|---:|---:|---:|---:|---|---:|---:|---|---|");
        for size in &sizes {
            let sub: Vec<&Run> = rs_need
                .iter()
                .copied()
                .filter(|r| r.size == *size)
                .collect();
            let (a, b) = pairs_of(&sub);
            let Some(p) = paired(&a, &b, 2000, 1) else {
                continue;
            };
            let ps = |pl: bool| -> String {
                let v: Vec<f64> = sub
                    .iter()
                    .filter(|r| r.planner == pl)
                    .flat_map(|r| r.positions.iter().copied())
                    .collect();
                format!("{} ± {}", fmt(mean(&v), 2), fmt(sd(&v), 2))
            };
            let _ = writeln!(
                md,
                "| {size} | {} | {:.2} | {:.2} | {:.2} | {:.2} … {:.2} | {} % | {} | {} | {} |",
                p.n,
                p.off,
                p.on,
                p.diff,
                p.ci.0,
                p.ci.1,
                fmt((p.off > 0.0).then(|| p.diff / p.off * 100.0), 1),
                fmt(p.dz, 2),
                ps(false),
                ps(true)
            );
        }
        let _ = writeln!(md);
        let per_model = group(&rs_need, |r| (r.model.clone(), r.planner), |r| r.manual);
        let mut best: Option<(String, f64)> = None;
        for m in &needing {
            let off = per_model.get(&(m.to_string(), false)).and_then(|v| mean(v));
            let on = per_model.get(&(m.to_string(), true)).and_then(|v| mean(v));
            if let (Some(a), Some(b)) = (off, on)
                && a > 0.0
            {
                let ch = (b - a) / a * 100.0;
                if best.as_ref().is_none_or(|x| ch < x.1) {
                    best = Some((m.to_string(), ch));
                }
            }
        }
        if let Some((m, ch)) = best {
            let _ = writeln!(
                md,
                "Largest reduction of the mean manual steps of one model: {ch:.1} % ({m}).\n"
            );
        }
        if fig7.is_empty() {
            fig7.push((
                format!("mean manual steps ({s})"),
                "components",
                "manual steps per run",
                vec![("planner off".into(), soff), ("planner on".into(), son)],
                false,
            ));
            fig7.push((
                format!("positions of manual steps ({s})"),
                "position in the sequence (fraction)",
                "share of manual steps",
                vec![
                    ("planner off".into(), hist(&poff)),
                    ("planner on".into(), hist(&pon)),
                ],
                false,
            ));
        }
    }
    if !fig7.is_empty() {
        let p = out.join("fig7-manual-steps.svg");
        svg(&p, &fig7)?;
        let _ = writeln!(md, "![Figure 7](fig7-manual-steps.svg)\n");
        svgs.push(p);
    }
    let mdp = out.join("report.md");
    std::fs::write(&mdp, md).map_err(|e| StudyError::Runtime(format!("{}: {e}", mdp.display())))?;
    Ok(ReportOutput {
        markdown: mdp,
        svgs,
        runs: all.len(),
    })
}
