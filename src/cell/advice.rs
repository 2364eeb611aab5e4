//! The graph-based planner's voice in the cell: each input phase while the cell is idle, the
//! planner is asked for the best continuations from the built set with the parts at hand,
//! and its answer is shown on the input link under `^planner` (layout in `rules/README.md`).
//!
//! The planner is asked again only when what it sees changes (the built set, the parts
//! available per kind, who placed the last component); suggestions that stay the same keep
//! their identifiers, changed ones are replaced. The time spent here is counted apart from
//! the kernel's.

use super::ComponentId;
use crate::kernel::Agent as Kernel;
use crate::planner::{Agent, Availability, ComponentSet, Plan, Planner, Query};
use crate::wm::Symbol;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How the cell consults the planner.
#[derive(Clone)]
pub struct PlannerLink {
    /// The prepared planner (one product, one knowledge level); shared between runs.
    pub planner: Arc<Planner>,
    /// Distinct first steps to ask for (K).
    pub k: usize,
    /// Shown on the input link as `^planner.threshold`: `rules/planner.soar` rejects
    /// suggestions costing more than this above the best.
    pub threshold: Option<f64>,
}

impl std::fmt::Debug for PlannerLink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PlannerLink")
            .field("k", &self.k)
            .field("threshold", &self.threshold)
            .field("preparation", self.planner.preparation())
            .finish()
    }
}

/// What the planner is asked about.
#[derive(Clone, Debug, PartialEq)]
struct Seen {
    built: ComponentSet,
    available: Vec<(String, usize)>,
    last: Option<Agent>,
}

/// The planner's state in one run.
pub(crate) struct Advisor {
    link: PlannerLink,
    seen: Option<Seen>,
    /// Per component: the identifiers of its suggestion and of the suggestion's position,
    /// made when the component is first suggested and kept, so that a suggestion that
    /// stays changes only the values that change.
    ids: Vec<Option<(Symbol, Symbol)>>,
    /// The suggestions' WMEs as (identifier, attribute, value).
    shown: Vec<Triple>,
    infeasible: Vec<usize>,
    plan: Option<Plan>,
    /// Time in queries (and in the feasibility check).
    pub time: Duration,
    /// Queries made.
    pub queries: u64,
    /// Queries that failed (the built set or availability was rejected): no suggestions.
    pub errors: Vec<String>,
}

impl Advisor {
    pub fn new(link: PlannerLink) -> Advisor {
        Advisor {
            link,
            seen: None,
            ids: Vec::new(),
            shown: Vec::new(),
            infeasible: Vec::new(),
            plan: None,
            time: Duration::ZERO,
            queries: 0,
            errors: Vec::new(),
        }
    }

    pub fn link(&self) -> &PlannerLink {
        &self.link
    }

    /// The rank of component `c` among the shown suggestions and its cost above the best.
    pub fn rank_of(&self, c: usize) -> Option<(usize, f64)> {
        let plan = self.plan.as_ref()?;
        let best = plan.suggestions.first()?.cost;
        plan.suggestions
            .iter()
            .find(|s| s.component.index() == c)
            .map(|s| (s.rank, s.cost - best))
    }

    /// Ask the planner again if what it sees changed; returns whether it was asked.
    pub fn update(
        &mut self,
        agent: &mut Kernel,
        built: ComponentSet,
        available: Vec<(String, usize)>,
        last: Option<Agent>,
        shape: &Shape<'_>,
    ) -> bool {
        let seen = Seen {
            built,
            available,
            last,
        };
        if self.seen.as_ref() == Some(&seen) {
            return false;
        }
        let start = Instant::now();
        let query = Query {
            built: seen.built.clone(),
            available: Availability::Kinds(seen.available.clone()),
            k: self.link.k,
            last_agent: seen.last,
        };
        let planner = &self.link.planner;
        let answer = planner.suggest(&query).and_then(|plan| {
            let bad = planner.infeasible_steps(&seen.built, &plan)?;
            Ok((plan, bad))
        });
        self.time += start.elapsed();
        self.queries += 1;
        let (plan, bad) = match answer {
            Ok(x) => x,
            Err(e) => {
                self.errors.push(e.to_string());
                (
                    Plan {
                        suggestions: Vec::new(),
                        expansions: 0,
                        exact: false,
                        seconds: 0.0,
                    },
                    Vec::new(),
                )
            }
        };
        // Without a suggestion the planner has nothing better to offer: the rules decide.
        self.infeasible = if plan.suggestions.is_empty() {
            Vec::new()
        } else {
            bad.iter().map(|c| c.index()).collect()
        };
        self.show(agent, &plan, shape);
        self.plan = Some(plan);
        self.seen = Some(seen);
        true
    }

    /// The WMEs of the suggestions.
    fn show(&mut self, agent: &mut Kernel, plan: &Plan, shape: &Shape<'_>) {
        let best = plan.suggestions.first().map_or(0.0, |s| s.cost);
        self.ids.resize(shape.comp.len(), None);
        self.shown.clear();
        let attr = |agent: &mut Kernel, a: &str| agent.syms.str(a);
        for s in &plan.suggestions {
            let c = s.component.index();
            let (g, v) = *self.ids[c]
                .get_or_insert_with(|| (agent.new_input_id('A'), agent.new_input_id('V')));
            let p = shape.positions[c];
            let name = agent.syms.str(&s.name);
            let manual = agent.syms.str(if s.manual { "yes" } else { "no" });
            let t = [
                (g, attr(agent, "component"), shape.comp[c]),
                (g, attr(agent, "name"), name),
                (g, attr(agent, "position"), v),
                (v, attr(agent, "x"), Symbol::float(p[0])),
                (v, attr(agent, "y"), Symbol::float(p[1])),
                (v, attr(agent, "z"), Symbol::float(p[2])),
                (g, attr(agent, "cost"), Symbol::float(s.cost)),
                (g, attr(agent, "delta"), Symbol::float(s.cost - best)),
                (g, attr(agent, "rank"), Symbol::int(s.rank as i64)),
                (g, attr(agent, "manual"), manual),
            ];
            self.shown.extend(t);
        }
    }

    /// The `^planner` structure to show now, under `root`.
    pub fn triples(&self, agent: &mut Kernel, root: Symbol, shape: &Shape<'_>) -> Vec<Triple> {
        let mut out = Vec::new();
        let a = agent.syms.str("suggestion");
        let c = agent.syms.str("component");
        for t in &self.shown {
            if t.1 == c {
                out.push((root, a, t.0));
            }
        }
        out.extend(self.shown.iter().copied());
        let a = agent.syms.str("infeasible");
        for &c in &self.infeasible {
            out.push((root, a, shape.comp[c]));
        }
        if let Some(t) = self.link.threshold {
            let a = agent.syms.str("threshold");
            out.push((root, a, Symbol::float(t)));
        }
        let a = agent.syms.str("k");
        out.push((root, a, Symbol::int(self.link.k as i64)));
        out
    }

    /// The components ruled out now.
    pub fn infeasible(&self) -> impl Iterator<Item = ComponentId> + '_ {
        self.infeasible.iter().map(|&c| ComponentId(c as u32))
    }
}

/// An input-link triple.
pub(crate) type Triple = (Symbol, Symbol, Symbol);

/// What the advisor needs of the product's input-link shape.
pub(crate) struct Shape<'a> {
    /// The component identifiers, by index.
    pub comp: &'a [Symbol],
    /// The components' positions (minimum corners), by index.
    pub positions: &'a [[f64; 3]],
}
