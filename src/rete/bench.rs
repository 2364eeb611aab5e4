//! Benchmark workloads for the RETE, shared by the criterion benchmarks
//! (`benches/rete.rs`) and `cognicell bench rete` ([`run`]).
//!
//! - [`Churn`]: 1,000 productions `(state <s> ^task t_i) (<s> ^item <x>) (<x> ^color c_i)`
//!   over 100 items, a tenth of them active (their task is in working memory); the
//!   stream adds and removes `(X_j ^color c_k)` for random `j`, `k`, so a tenth of the
//!   changes make or break an instantiation and the rest stop in the alpha network or at
//!   an unlinked node. Per WME change.
//! - [`CrossProduct`]: the assembly case, `n` parts × `n` positions proposed together
//!   (`n`² instantiations); an update is one part becoming available or unavailable,
//!   which asserts or retracts `n` instantiations. Per update.
//! - Scaling: the churn stream against 100 active productions plus `N` productions on
//!   the same attribute whose alpha tests the stream never passes; per WME change.

use super::{Cond, Ctx, MatchChange, Matcher, Operand, Pattern, Rete, Rule, Test};
use crate::wm::{Symbol, Symbols, WmeId, WorkingMemory};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use std::time::Instant;

fn var(v: u16) -> Vec<Test> {
    vec![Test::Eq(Operand::Var(v))]
}

fn konst(s: Symbol) -> Vec<Test> {
    vec![Test::Eq(Operand::Const(s))]
}

fn state(v: u16) -> Vec<Test> {
    vec![Test::Eq(Operand::Var(v)), Test::Goal]
}

fn pos(id: Vec<Test>, attr: Vec<Test>, value: Vec<Test>) -> Cond {
    Cond::Pos(Pattern {
        id,
        attr,
        value,
        acceptable: false,
    })
}

fn rule(name: String, conds: Vec<Cond>, vars: &[&str]) -> Rule {
    Rule {
        name,
        conds,
        nvars: vars.len() as u16,
        var_names: vars.iter().map(|v| v.to_string()).collect(),
    }
}

/// Symbols, working memory and a RETE, fed together.
pub struct World {
    /// The symbol table.
    pub syms: Symbols,
    /// Working memory.
    pub wm: WorkingMemory,
    /// The matcher.
    pub rete: Rete,
    changes: Vec<MatchChange>,
}

impl World {
    fn new() -> World {
        World {
            syms: Symbols::new(),
            wm: WorkingMemory::new(),
            rete: Rete::new(),
            changes: Vec::new(),
        }
    }

    fn add(&mut self, id: Symbol, attr: Symbol, value: Symbol) -> WmeId {
        let w = self.wm.add(id, attr, value, false);
        self.rete.add_wme(w, &Ctx::new(&self.wm, &self.syms));
        w
    }

    fn remove(&mut self, w: WmeId) {
        self.rete.remove_wme(w, &Ctx::new(&self.wm, &self.syms));
        self.wm.remove(w);
    }

    fn rule(&mut self, r: Rule) {
        self.rete.add_rule(r, &Ctx::new(&self.wm, &self.syms));
    }

    /// Collect and drop the pending changes (as the kernel would consume them); their
    /// number.
    fn drain(&mut self) -> usize {
        self.rete.take_changes(&mut self.changes);
        let n = self.changes.len();
        self.changes.clear();
        n
    }
}

/// The WME-churn workload (see the module docs).
pub struct Churn {
    /// The network and its memory.
    pub world: World,
    items: Vec<Symbol>,
    colors: Vec<Symbol>,
    color: Symbol,
    rng: ChaCha8Rng,
}

impl Churn {
    /// `productions` churn productions of which every `1/active_every` is active, plus
    /// `inert` productions the stream never reaches; 100 items.
    pub fn new(productions: usize, active_every: usize, inert: usize, seed: u64) -> Churn {
        let mut w = World::new();
        let s1 = w.syms.new_id('s');
        w.syms.mark(s1, true, false);
        let (task, item, color, watch) = (
            w.syms.str("task"),
            w.syms.str("item"),
            w.syms.str("color"),
            w.syms.str("watch"),
        );
        let items: Vec<Symbol> = (0..100).map(|_| w.syms.new_id('x')).collect();
        let colors: Vec<Symbol> = (0..productions)
            .map(|i| w.syms.str(&format!("c{i}")))
            .collect();
        for (i, &c) in colors.iter().enumerate() {
            let t = w.syms.str(&format!("t{i}"));
            let conds = vec![
                pos(state(0), konst(task), konst(t)),
                pos(var(0), konst(item), var(1)),
                pos(var(1), konst(color), konst(c)),
            ];
            w.rule(rule(format!("churn*{i}"), conds, &["<s>", "<x>"]));
        }
        for i in 0..inert {
            let (wv, d) = (w.syms.str(&format!("w{i}")), w.syms.str(&format!("d{i}")));
            let conds = vec![
                pos(state(0), konst(watch), konst(wv)),
                pos(var(0), konst(item), var(1)),
                pos(var(1), konst(color), konst(d)),
            ];
            w.rule(rule(format!("inert*{i}"), conds, &["<s>", "<x>"]));
        }
        for &x in &items {
            w.add(s1, item, x);
        }
        for i in (0..productions).step_by(active_every.max(1)) {
            let t = w.syms.str(&format!("t{i}"));
            w.add(s1, task, t);
        }
        w.drain();
        Churn {
            world: w,
            items,
            colors,
            color,
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// `n` add/remove pairs of random color WMEs; returns the match changes seen.
    pub fn pairs(&mut self, n: usize) -> usize {
        let mut changes = 0;
        for _ in 0..n {
            let x = self.items[self.rng.random_range(0..self.items.len())];
            let c = self.colors[self.rng.random_range(0..self.colors.len())];
            let wme = self.world.add(x, self.color, c);
            self.world.remove(wme);
            changes += self.world.drain();
        }
        changes
    }
}

/// The assembly cross product (see the module docs).
pub struct CrossProduct {
    /// The network and its memory.
    pub world: World,
    parts: Vec<Symbol>,
    status: Vec<Option<WmeId>>,
    attr: Symbol,
    available: Symbol,
    rng: ChaCha8Rng,
}

impl CrossProduct {
    /// `n` parts and `n` positions, all available and free: `n`² instantiations of
    /// `(state <s> ^part <p> ^position <q>) (<p> ^status available) (<q> ^status free)
    /// -(<q> ^blocked yes)`.
    pub fn new(n: usize, seed: u64) -> CrossProduct {
        let mut w = World::new();
        let s1 = w.syms.new_id('s');
        w.syms.mark(s1, true, false);
        let [part, position, status, available, free, blocked, yes] = [
            "part",
            "position",
            "status",
            "available",
            "free",
            "blocked",
            "yes",
        ]
        .map(|s| w.syms.str(s));
        let conds = vec![
            pos(state(0), konst(part), var(1)),
            pos(state(0), konst(position), var(2)),
            pos(var(1), konst(status), konst(available)),
            pos(var(2), konst(status), konst(free)),
            Cond::Neg(Pattern {
                id: var(2),
                attr: konst(blocked),
                value: konst(yes),
                acceptable: false,
            }),
        ];
        w.rule(rule(
            "assembly*propose*place".into(),
            conds,
            &["<s>", "<p>", "<q>"],
        ));
        let parts: Vec<Symbol> = (0..n).map(|_| w.syms.new_id('p')).collect();
        let positions: Vec<Symbol> = (0..n).map(|_| w.syms.new_id('q')).collect();
        let mut st = Vec::new();
        for i in 0..n {
            w.add(s1, part, parts[i]);
            w.add(s1, position, positions[i]);
            st.push(Some(w.add(parts[i], status, available)));
            w.add(positions[i], status, free);
        }
        w.drain();
        CrossProduct {
            world: w,
            parts,
            status: st,
            attr: status,
            available,
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// Number of instantiations.
    pub fn instantiations(&self) -> usize {
        self.world.rete.match_set(super::RuleId(0)).len()
    }

    /// One random part leaves (if available) or arrives; returns the match changes.
    pub fn update(&mut self) -> usize {
        let k = self.rng.random_range(0..self.parts.len());
        match self.status[k].take() {
            Some(w) => self.world.remove(w),
            None => self.status[k] = Some(self.world.add(self.parts[k], self.attr, self.available)),
        }
        self.world.drain()
    }
}

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    if n % 2 == 1 {
        xs[n / 2]
    } else {
        (xs[n / 2 - 1] + xs[n / 2]) / 2.0
    }
}

/// Time `f` `runs` times; the median of its result per unit, in microseconds.
fn micros(runs: usize, units: f64, mut f: impl FnMut()) -> f64 {
    let mut xs = Vec::with_capacity(runs);
    for _ in 0..runs {
        let t = Instant::now();
        f();
        xs.push(t.elapsed().as_secs_f64() * 1e6 / units);
    }
    median(xs)
}

/// The workloads, each run several times: (name, median, unit and what was measured).
/// Meant for release builds (`cognicell bench rete`).
pub fn run() -> Vec<(String, f64, String)> {
    let mut out = Vec::new();
    let runs = 5;
    let pairs = 1_000_000;
    let mut churn = Churn::new(1000, 10, 0, 1);
    let per_change = micros(runs, 2.0 * pairs as f64, || {
        churn.pairs(pairs);
    });
    out.push((
        "churn: 1,000 productions, 1,000,000 add/remove pairs".into(),
        per_change,
        "µs per WME change (median of 5 runs)".into(),
    ));
    // Memory on a fuller network: every churn production active (100,000 tokens).
    let full = Churn::new(1000, 1, 0, 4);
    let st = full.world.rete.stats();
    out.push((
        "memory: bytes per token".into(),
        st.bytes_per_token(),
        format!(
            "bytes per beta-memory token ({} tokens; record {} bytes + buckets + hash entries)",
            st.tokens, st.token_size
        ),
    ));
    out.push((
        "memory: alpha bytes per WME".into(),
        st.alpha_bytes_per_wme(),
        format!(
            "bytes of alpha-memory entries, buckets and hash entries per WME ({} WMEs, {} entries)",
            st.wmes, st.alpha_entries
        ),
    ));
    let mut cross = CrossProduct::new(24, 2);
    let updates = 2000;
    let per_update = micros(runs, updates as f64, || {
        for _ in 0..updates {
            cross.update();
        }
    });
    out.push((
        "cross product: 24 parts x 24 positions (576 instantiations)".into(),
        per_update,
        "µs per update (a part arrives or leaves: 24 instantiations asserted or retracted)".into(),
    ));
    for n in [100, 1_000, 10_000, 100_000] {
        let mut s = Churn::new(100, 1, n, 3);
        let pairs = 200_000;
        let us = micros(runs, 2.0 * pairs as f64, || {
            s.pairs(pairs);
        });
        out.push((
            format!("scaling: {n} productions the stream never reaches"),
            us,
            "µs per WME change (100 active productions; median of 5 runs)".into(),
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn churn_makes_and_breaks_instantiations() {
        let mut c = Churn::new(50, 5, 10, 7);
        let changes = c.pairs(200);
        // A tenth to a fifth of the pairs hit an active production: each makes an assert
        // and a retract.
        assert!(changes > 0 && changes.is_multiple_of(2), "{changes}");
        assert_eq!(c.world.rete.stats().productions, 60);
    }

    #[test]
    fn cross_product_updates_move_a_row() {
        let mut x = CrossProduct::new(6, 1);
        assert_eq!(x.instantiations(), 36);
        assert_eq!(x.update(), 6);
        assert_eq!(x.instantiations(), 30);
    }
}
