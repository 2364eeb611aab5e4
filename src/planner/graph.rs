//! The explicit state graph (petgraph) of a small product, built by assembly-by-disassembly,
//! for statistics and for drawing paper 1's Figure 3 as DOT or as SVG.
//!
//! Starting from the finished product, components with no neighbour above are removed one
//! at a time; every set reached is a state (equal sets are one node) and every removal,
//! read backwards, an assembly step. Steps that hard criteria forbid are left out, and so
//! are states that cannot be reached from the empty state. An edge is *manual* (drawn
//! dashed) when the gripper rule forces the human to place the component.

use super::bits::{ComponentSet, StateSet};
use super::criteria::Criteria;
use super::error::PlanError;
use super::model::StepModel;
use crate::cell::{ComponentId, Neighbours, Product, gripper_can_place};
use petgraph::Direction as Dir;
use petgraph::graph::{DiGraph, NodeIndex};
use std::collections::{BTreeMap, BTreeSet, HashMap, HashSet, VecDeque};
use std::fmt::Write;

/// A node: the set of placed components.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GraphState {
    /// Placed components.
    pub placed: ComponentSet,
}

/// An edge: one assembly step.
#[derive(Clone, Debug, PartialEq)]
pub struct GraphStep {
    /// The component placed.
    pub component: ComponentId,
    /// Whether the gripper rule makes it a manual step.
    pub manual: bool,
    /// Its cost under the criteria (basic plus soft penalties, no changeover).
    pub cost: f64,
}

/// The explicit state graph of a product.
#[derive(Clone, Debug)]
pub struct StateGraph {
    /// The graph; node 0 is the empty state.
    pub graph: DiGraph<GraphState, GraphStep>,
    /// The product's name.
    pub product: String,
    /// Number of components.
    pub components: usize,
}

impl StateGraph {
    /// Build the graph of `product` under `criteria`, failing beyond `max_states` states
    /// or 64 components.
    pub fn build(
        product: &Product,
        criteria: &Criteria,
        max_states: u64,
    ) -> Result<StateGraph, PlanError> {
        if product.len() > 64 {
            return Err(PlanError::TooManyComponents {
                components: product.len(),
                max: 64,
            });
        }
        let m = StepModel::<u64>::new(product, criteria)?;
        let neighbours = Neighbours::of(product);
        let top: Vec<u64> = product
            .ids()
            .map(|c| {
                neighbours
                    .top(c)
                    .iter()
                    .fold(0u64, |a, t| a.with(t.index()))
            })
            .collect();
        // disassembly: predecessors of each state
        let mut preds: HashMap<u64, Vec<(u64, usize)>> = HashMap::new();
        let mut queue = VecDeque::from([m.full]);
        preds.insert(m.full, Vec::new());
        while let Some(s) = queue.pop_front() {
            let mut list = Vec::new();
            s.for_each(|c| {
                let p = s.without(c);
                if !top[c].intersects(s) && m.rate(p, c).is_some() {
                    list.push((p, c));
                }
            });
            for &(p, _) in &list {
                if !preds.contains_key(&p) {
                    if preds.len() as u64 >= max_states {
                        return Err(PlanError::TooManyStates {
                            limit: max_states,
                            found: preds.len() as u64,
                            hint: "use `graph stats` to count large graphs",
                        });
                    }
                    preds.insert(p, Vec::new());
                    queue.push_back(p);
                }
            }
            preds.insert(s, list);
        }
        // keep what is reachable from the empty state
        let mut succ: BTreeMap<u64, Vec<(u64, usize)>> = BTreeMap::new();
        for (&s, list) in &preds {
            for &(p, c) in list {
                succ.entry(p).or_default().push((s, c));
            }
        }
        let mut reach: BTreeSet<(u32, u64)> = BTreeSet::new();
        let mut stack = vec![0u64];
        let mut seen = HashSet::from([0u64]);
        while let Some(s) = stack.pop() {
            reach.insert((s.count(), s));
            for &(t, _) in succ.get(&s).map_or(&[][..], |v| v.as_slice()) {
                if seen.insert(t) {
                    stack.push(t);
                }
            }
        }
        let mut graph = DiGraph::new();
        let mut ids: HashMap<u64, NodeIndex> = HashMap::new();
        for &(_, s) in &reach {
            let placed = ComponentSet::from_state(s);
            ids.insert(s, graph.add_node(GraphState { placed }));
        }
        let placed_of =
            |s: u64| -> Vec<bool> { (0..product.len()).map(|i| s.contains(i)).collect() };
        for &(_, s) in &reach {
            let mut out = succ.get(&s).cloned().unwrap_or_default();
            out.sort_by_key(|&(_, c)| c);
            for (t, c) in out {
                let Some(&to) = ids.get(&t) else { continue };
                let id = ComponentId(c as u32);
                let manual = !gripper_can_place(&neighbours, &placed_of(s), id);
                let cost = m.rate(s, c).map_or(0.0, |r| m.to_cost(u64::from(r.cost)));
                graph.add_edge(
                    ids[&s],
                    to,
                    GraphStep {
                        component: id,
                        manual,
                        cost,
                    },
                );
            }
        }
        Ok(StateGraph {
            graph,
            product: product.name().to_string(),
            components: product.len(),
        })
    }

    /// Number of states.
    pub fn state_count(&self) -> usize {
        self.graph.node_count()
    }

    /// Number of steps.
    pub fn edge_count(&self) -> usize {
        self.graph.edge_count()
    }

    fn label(&self, n: NodeIndex) -> String {
        let s = &self.graph[n].placed;
        if s.is_empty() {
            "∅".into()
        } else {
            s.iter()
                .map(|c| (c.index() + 1).to_string())
                .collect::<Vec<_>>()
                .join(" ")
        }
    }

    /// Graphviz DOT text: one rank per number of placed components, manual steps dashed.
    pub fn to_dot(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(out, "digraph \"{}\" {{", self.product.replace('"', "'"));
        let _ = writeln!(
            out,
            "  // states are labelled with the placed components (1-based); dashed = manual step"
        );
        out.push_str("  rankdir=TB;\n  node [shape=box, style=rounded, fontname=\"Helvetica\"];\n");
        out.push_str("  edge [fontname=\"Helvetica\", fontsize=10];\n");
        let mut layers: BTreeMap<usize, Vec<NodeIndex>> = BTreeMap::new();
        for n in self.graph.node_indices() {
            layers
                .entry(self.graph[n].placed.len())
                .or_default()
                .push(n);
            let _ = writeln!(out, "  s{} [label=\"{}\"];", n.index(), self.label(n));
        }
        for nodes in layers.values() {
            let names: Vec<String> = nodes.iter().map(|n| format!("s{}", n.index())).collect();
            let _ = writeln!(out, "  {{ rank=same; {}; }}", names.join("; "));
        }
        for e in self.graph.edge_indices() {
            let (a, b) = self.graph.edge_endpoints(e).expect("edge exists");
            let w = &self.graph[e];
            let style = if w.manual { ", style=dashed" } else { "" };
            let _ = writeln!(
                out,
                "  s{} -> s{} [label=\"{}\"{}];",
                a.index(),
                b.index(),
                w.component.index() + 1,
                style
            );
        }
        out.push_str("}\n");
        out
    }

    /// A self-contained SVG picture: layers by number of placed components (empty state on
    /// top), nodes ordered by the mean position of their predecessors, manual steps dashed.
    pub fn to_svg(&self) -> String {
        let mut layers: BTreeMap<usize, Vec<NodeIndex>> = BTreeMap::new();
        for n in self.graph.node_indices() {
            layers
                .entry(self.graph[n].placed.len())
                .or_default()
                .push(n);
        }
        let widths: HashMap<NodeIndex, f64> = self
            .graph
            .node_indices()
            .map(|n| (n, 14.0 + 7.5 * self.label(n).chars().count() as f64))
            .collect();
        let gap = 14.0;
        let layer_width = |nodes: &[NodeIndex]| nodes.iter().map(|n| widths[n] + gap).sum::<f64>();
        let total_width = layers.values().map(|l| layer_width(l)).fold(0.0, f64::max) + 40.0;
        let mut x: HashMap<NodeIndex, f64> = HashMap::new();
        let mut y: HashMap<NodeIndex, f64> = HashMap::new();
        for (row, nodes) in layers.values_mut().enumerate() {
            // barycentre of the predecessors, computed from the layer above
            let bary = |n: &NodeIndex| {
                let xs: Vec<f64> = self
                    .graph
                    .neighbors_directed(*n, Dir::Incoming)
                    .filter_map(|p| x.get(&p).copied())
                    .collect();
                if xs.is_empty() {
                    0.0
                } else {
                    xs.iter().sum::<f64>() / xs.len() as f64
                }
            };
            let mut keyed: Vec<(f64, usize, NodeIndex)> =
                nodes.iter().map(|n| (bary(n), n.index(), *n)).collect();
            keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            *nodes = keyed.into_iter().map(|k| k.2).collect();
            let mut cx = (total_width - layer_width(nodes)) / 2.0 + gap / 2.0;
            for n in nodes.iter() {
                x.insert(*n, cx + widths[n] / 2.0);
                y.insert(*n, 30.0 + 90.0 * row as f64);
                cx += widths[n] + gap;
            }
        }
        let height = 60.0 + 90.0 * layers.len().saturating_sub(1) as f64;
        let mut svg = String::new();
        let _ = writeln!(
            svg,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{total_width:.0}" height="{height:.0}" viewBox="0 0 {total_width:.0} {height:.0}" font-family="Helvetica, Arial, sans-serif" font-size="12">"#
        );
        let _ = writeln!(
            svg,
            "<title>State graph of {} ({} states, {} steps; dashed = manual step)</title>",
            self.product,
            self.state_count(),
            self.edge_count()
        );
        svg.push_str(r##"<defs><marker id="arrow" viewBox="0 0 10 10" refX="10" refY="5" markerWidth="7" markerHeight="7" orient="auto-start-reverse"><path d="M 0 0 L 10 5 L 0 10 z" fill="#555"/></marker></defs>"##);
        svg.push('\n');
        let labels = self.edge_count() <= 120;
        for e in self.graph.edge_indices() {
            let (a, b) = self.graph.edge_endpoints(e).expect("edge exists");
            let w = &self.graph[e];
            let (x1, y1, x2, y2) = (x[&a], y[&a] + 11.0, x[&b], y[&b] - 11.0);
            let dash = if w.manual {
                r#" stroke-dasharray="5,4""#
            } else {
                ""
            };
            let _ = writeln!(
                svg,
                r##"<line x1="{x1:.1}" y1="{y1:.1}" x2="{x2:.1}" y2="{y2:.1}" stroke="#555" stroke-width="1"{dash} marker-end="url(#arrow)"/>"##
            );
            if labels {
                let (mx, my) = (x1 + (x2 - x1) * 0.6, y1 + (y2 - y1) * 0.6);
                let _ = writeln!(
                    svg,
                    r##"<text x="{mx:.1}" y="{my:.1}" fill="#a33" font-size="10" text-anchor="middle">{}</text>"##,
                    w.component.index() + 1
                );
            }
        }
        for n in self.graph.node_indices() {
            let (cx, cy, w) = (x[&n], y[&n], widths[&n]);
            let _ = writeln!(
                svg,
                r##"<rect x="{:.1}" y="{:.1}" width="{w:.1}" height="22" rx="6" fill="#eef3fb" stroke="#335"/><text x="{cx:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
                cx - w / 2.0,
                cy - 11.0,
                cy + 4.0,
                self.label(n)
            );
        }
        svg.push_str("</svg>\n");
        svg
    }
}
