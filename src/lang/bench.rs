//! Workloads for measuring the rule language: a generated file of many productions (each
//! about 8 conditions and 4 actions, the shape of real agents' rules), parsed and checked.
//! Used by `benches/parse.rs` (criterion) and by `cognicell bench lang` via [`run`].

use super::check;
use super::load::{self, LoadOptions};
use super::parse_str;
use std::fmt::Write;
use std::time::Instant;

/// A rule file with `n` productions, each 8 conditions (one negation, one conjunctive
/// negation, tests with predicates and disjunctions) and 4-5 actions (preferences, function
/// calls, a new identifier, a `write`). The text only depends on `n`.
pub fn generate(n: usize) -> String {
    let mut out = String::with_capacity(n * 620);
    out.push_str("# generated benchmark rules\nmulti-attributes item 4\n\n");
    for i in 0..n {
        let _ = write!(
            out,
            "sp {{bench*rule*{i}\n    \"generated rule {i}\"\n    (state <s> ^name task-{m} ^operator <o> +)\n    (<o> ^name op-{i} ^target <t>)\n    (<t> ^x <x> ^y {{ > <x> <y> }})\n    (<s> ^items <it> ^mode << fast slow {m} >>)\n    (<it> ^item <a> <b>)\n    (<a> ^value {{ <> <b> >= 3 }} ^weight .5)\n    -(<b> ^blocked *yes*)\n    -{{ (<s> ^done <d>)\n       (<d> ^id {i}) }}\n-->\n    (<s> ^operator <o> = 0.{d})\n    (<t> ^visited *yes* ^count (+ <x> 1))\n    (<s> ^result <r>)\n    (<r> ^value (* <y> 2) ^name |result {i}|)\n    (write (crlf) |fired | {i})\n}}\n\n",
            m = i % 50,
            d = 1 + i % 9,
        );
    }
    out
}

/// Median of `runs` timings of `f`, in seconds (what `f` returns is dropped after the
/// clock stops: freeing the AST is not part of parsing it).
fn median_secs<T>(runs: usize, mut f: impl FnMut() -> T) -> f64 {
    let mut t: Vec<f64> = (0..runs.max(1))
        .map(|_| {
            let start = Instant::now();
            let out = f();
            let secs = start.elapsed().as_secs_f64();
            drop(out);
            secs
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

/// The rule-language workloads: `(name, median seconds, note)`.
pub fn run() -> Vec<(String, f64, String)> {
    const N: usize = 10_000;
    let text = generate(N);
    let note = format!("{N} productions, {} KiB, median of 5", text.len() / 1024);
    let parse = median_secs(5, || {
        let (items, _) = parse_str(&text);
        assert_eq!(items.len(), N + 1);
        items
    });
    let parse_check = median_secs(5, || {
        let loaded = load::load_str("bench.soar", &text, &LoadOptions::default());
        let diags = check::check(&loaded);
        assert!(!loaded.has_errors() && diags.is_empty());
        loaded
    });
    let (items, _) = parse_str(&text);
    let print = median_secs(5, || {
        let printed = super::print::print_items(&items);
        assert!(printed.len() > text.len() / 2);
        printed
    });
    vec![
        ("lang.parse_10k".into(), parse, note.clone()),
        ("lang.parse_check_10k".into(), parse_check, note.clone()),
        ("lang.print_10k".into(), print, note),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generated_rules_are_clean() {
        let text = generate(20);
        let loaded = load::load_str("bench.soar", &text, &LoadOptions::default());
        assert!(
            loaded.diagnostics.is_empty(),
            "{}",
            loaded.render_diagnostics(false)
        );
        assert_eq!(loaded.productions().count(), 20);
        assert!(check::check(&loaded).is_empty());
        let (p, _) = loaded.productions().next().unwrap();
        assert_eq!(p.conditions.len(), 8);
        assert_eq!(p.actions.len(), 5);
    }
}
