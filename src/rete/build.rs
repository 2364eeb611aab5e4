//! Adding a production: its conditions, in the planned order, become a chain of nodes
//! (shared with other productions where the chain so far is the same), and the new nodes
//! are filled with the matches already in working memory.
//!
//! Variables become locations: a variable is bound by the first equality test on it in
//! the chain; a later equality test on it is a join key (hashed) or, within the same
//! pattern, an alpha test between two fields. A relational test whose variable is bound
//! further down the chain is moved to the node that binds it. Inside a negation, a
//! variable bound by nothing above is local to it.

use super::alpha::{AlphaTest, AmemSpec, ConstTest};
use super::beta::{BetaTest, JoinSpec, Kind, Loc, Node};
use super::cond::{Cond, Operand, Pattern, Rel, Rule, Test, Var};
use super::network::{Prod, Rete};
use super::order::{Hints, eq_vars, plan};
use super::store::NONE;
use super::{Ctx, RuleId};

/// What makes two join or negative nodes the same node.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(crate) struct ShareKey {
    parent: u32,
    neg: bool,
    spec: JoinSpec,
}

/// What a node of a production stands for, for [`Rete::describe`].
#[derive(Clone, Debug)]
pub(crate) struct Step {
    /// The node.
    pub node: u32,
    /// Nesting: 0 at the top, 1 in a conjunctive negation's subnetwork, ...
    pub nest: u8,
    /// Which condition (indices down the condition tree), empty for partner and
    /// production nodes.
    pub path: Vec<u16>,
    /// The hashed join tests: incoming WME field and the variable it must equal.
    pub hash: Vec<(u8, Var)>,
}

/// A relational test waiting for its variable to be bound further down.
struct Deferred {
    var: Var,
    rel: Rel,
    val: Loc,
}

/// A pattern turned into alpha and join tests.
struct Compiled {
    spec: AmemSpec,
    mask: u8,
    locs: [Loc; 3],
    tests: Vec<BetaTest>,
    hash: Vec<(u8, Var)>,
}

/// The state of one production's construction.
struct Builder {
    hints: Hints,
    var_loc: Vec<Option<Loc>>,
    nodes: Vec<u32>,
    steps: Vec<Step>,
    first_new: u32,
    slots: Vec<(u16, u16)>,
}

const ORIGIN: Loc = Loc { depth: 0, field: 0 };

impl Rete {
    /// Add `rule`: build its nodes, fill them from working memory, return its id.
    pub(crate) fn build(&mut self, rule: Rule, cx: &Ctx) -> RuleId {
        let id = RuleId(self.prods.len() as u32);
        let mut b = Builder {
            hints: Hints::for_rule(
                &rule,
                &self.multi,
                &self.single,
                &self.flags,
                cx.syms.find_str("operator"),
            ),
            var_loc: vec![None; rule.nvars as usize],
            nodes: Vec::new(),
            steps: Vec::new(),
            first_new: NONE,
            slots: Vec::new(),
        };
        let (last, depth) = self.build_level(&mut b, &rule.conds, &[], (NONE, 0), None, cx);
        let mut slots = std::mem::take(&mut b.slots);
        slots.sort_by_key(|s| std::cmp::Reverse(s.0));
        let kind = Kind::Prod {
            rule: id.0,
            slots: slots.into_boxed_slice(),
        };
        let p = self.new_node(&mut b, kind, last, depth, true);
        b.steps.push(Step {
            node: p,
            nest: 0,
            path: vec![],
            hash: vec![],
        });
        let first = b.first_new;
        match self.nodes[first].parent {
            NONE => self.activate(first, NONE, NONE, cx),
            _ if self.nodes[first].left_unlinked => {}
            parent => self.feed(parent, first, None, cx),
        }
        let (nodes, steps) = (b.nodes, b.steps);
        self.prods.push(Some(Prod {
            rule,
            pnode: p,
            nodes,
            steps,
        }));
        id
    }

    /// Build the conditions of one level below `at` = (parent, depth); for a conjunctive
    /// negation's body, `ncc` is its node (the first node built is the subnetwork's
    /// entry). Returns the last node and the depth below it.
    fn build_level(
        &mut self,
        b: &mut Builder,
        conds: &[Cond],
        path: &[u16],
        at: (u32, u16),
        ncc: Option<u32>,
        cx: &Ctx,
    ) -> (u32, u16) {
        let (mut parent, mut depth) = at;
        let bound: Vec<bool> = b.var_loc.iter().map(Option::is_some).collect();
        let order = plan(conds, &bound, &b.hints);
        let mut deferred = Vec::new();
        for (k, &i) in order.iter().enumerate() {
            let entry = k == 0 && ncc.is_some();
            let mut here = path.to_vec();
            here.push(i as u16);
            let node = match &conds[i] {
                Cond::Pos(p) => {
                    let mut later = vec![false; b.var_loc.len()];
                    for &j in &order[k + 1..] {
                        if let Cond::Pos(q) = &conds[j] {
                            eq_vars(q)
                                .for_each(|v| later[v as usize] = b.var_loc[v as usize].is_none());
                        }
                    }
                    let n = self.pattern_node(
                        b,
                        p,
                        (parent, depth),
                        false,
                        &later,
                        &mut deferred,
                        entry,
                        here,
                        cx,
                    );
                    if ncc.is_none() {
                        let ordinal = conds[..i]
                            .iter()
                            .filter(|c| matches!(c, Cond::Pos(_)))
                            .count();
                        b.slots.push((depth, ordinal as u16));
                    }
                    n
                }
                Cond::Neg(p) => self.pattern_node(
                    b,
                    p,
                    (parent, depth),
                    true,
                    &[],
                    &mut deferred,
                    entry,
                    here,
                    cx,
                ),
                Cond::Ncc(cs) => self.ncc_node(b, cs, here, (parent, depth), entry, cx),
            };
            if entry
                && let Some(ncc) = ncc
                && let Kind::Ncc { entry, .. } = &mut self.nodes[ncc].kind
            {
                *entry = node;
            }
            parent = node;
            depth += 1;
        }
        (parent, depth)
    }

    /// A conjunctive negation: its node, its subnetwork and the partner.
    fn ncc_node(
        &mut self,
        b: &mut Builder,
        cs: &[Cond],
        path: Vec<u16>,
        at: (u32, u16),
        entry: bool,
        cx: &Ctx,
    ) -> u32 {
        let (parent, depth) = at;
        let kind = Kind::Ncc {
            entry: NONE,
            partner: NONE,
        };
        let ncc = self.new_node(b, kind, parent, depth, !entry);
        let nest = path.len() as u8 - 1;
        b.steps.push(Step {
            node: ncc,
            nest,
            path: path.clone(),
            hash: vec![],
        });
        let saved = b.var_loc.clone();
        let (last, d) = self.build_level(b, cs, &path, (ncc, depth + 1), Some(ncc), cx);
        let partner = self.new_node(b, Kind::Partner { ncc }, last, d, last != ncc);
        b.steps.push(Step {
            node: partner,
            nest: nest + 1,
            path: vec![],
            hash: vec![],
        });
        b.var_loc = saved;
        if let Kind::Ncc { entry, partner: p } = &mut self.nodes[ncc].kind {
            if last == ncc {
                *entry = partner;
            }
            *p = partner;
        }
        ncc
    }

    /// A positive or negated pattern's node (shared if an equal one is there).
    #[allow(clippy::too_many_arguments)]
    fn pattern_node(
        &mut self,
        b: &mut Builder,
        p: &Pattern,
        at: (u32, u16),
        negated: bool,
        later: &[bool],
        deferred: &mut Vec<Deferred>,
        entry: bool,
        path: Vec<u16>,
        cx: &Ctx,
    ) -> u32 {
        let (parent, depth) = at;
        let c = compile_pattern(b, p, depth, negated, later, deferred);
        let amem = self
            .alpha
            .acquire(c.spec, Rete::live_wmes(&self.known, cx), cx.syms, cx.wm);
        let index = self.alpha.acquire_index(amem, c.mask, cx.wm);
        let spec = JoinSpec {
            amem,
            index,
            mask: c.mask,
            locs: c.locs,
            tests: c.tests.into_boxed_slice(),
        };
        let nest = path.len() as u8 - 1;
        let shareable = nest == 0;
        let key = ShareKey {
            parent,
            neg: negated,
            spec: spec.clone(),
        };
        if shareable
            && b.first_new == NONE
            && let Some(&n) = self.share.get(&key)
        {
            self.alpha.release_index(index, cx.wm);
            self.alpha.release(amem, cx.wm);
            self.nodes[n].refs += 1;
            b.nodes.push(n);
            b.steps.push(Step {
                node: n,
                nest,
                path,
                hash: c.hash,
            });
            return n;
        }
        let kind = if negated {
            Kind::Neg(spec)
        } else {
            Kind::Join(spec)
        };
        let n = self.new_node(b, kind, parent, depth, !entry);
        self.nodes[n].in_subnetwork = nest > 0;
        if !negated
            && nest == 0
            && parent != NONE
            && self.nodes[parent].depth == 0
            && matches!(self.nodes[parent].kind, Kind::Join(_))
        {
            self.alpha.amems[amem].waiting.push(n);
            if self.alpha.amems[amem].count == 0 {
                self.set_left_unlinked(n, true);
            }
        }
        if shareable {
            self.share.insert(key, n);
        }
        b.steps.push(Step {
            node: n,
            nest,
            path,
            hash: c.hash,
        });
        n
    }

    /// A new node below `parent` (a child of it unless it is a subnetwork's entry).
    fn new_node(
        &mut self,
        b: &mut Builder,
        kind: Kind,
        parent: u32,
        depth: u16,
        child: bool,
    ) -> u32 {
        // Every memory starts as one list (a hashed one only becomes hashed as it grows).
        let single = self.buckets.alloc(super::beta::BBucket {
            key: [super::alpha::PAD; 3],
            head: NONE,
            len: 0,
            next: NONE,
            prev: NONE,
        });
        let n = self.nodes.alloc(Node {
            kind,
            parent,
            depth,
            first_bucket: single,
            single,
            refs: 1,
            ..Node::default()
        });
        if child && parent != NONE {
            self.nodes[parent].children.push(n);
        }
        if b.first_new == NONE {
            b.first_new = n;
        }
        b.nodes.push(n);
        n
    }

    /// The sharing key of join or negative `node`.
    pub(crate) fn share_key_of(&self, node: u32) -> Option<ShareKey> {
        let n = self.nodes.get(node)?;
        let (neg, spec) = match &n.kind {
            Kind::Join(s) => (false, s.clone()),
            Kind::Neg(s) => (true, s.clone()),
            _ => return None,
        };
        Some(ShareKey {
            parent: n.parent,
            neg,
            spec,
        })
    }
}

/// Turn pattern `p`, matched by the node at `depth`, into alpha tests, hashed join
/// tests and other join tests; record the variables it binds (unless negated).
fn compile_pattern(
    b: &mut Builder,
    p: &Pattern,
    depth: u16,
    negated: bool,
    later: &[bool],
    deferred: &mut Vec<Deferred>,
) -> Compiled {
    // Variables first bound here: at the first field with an equality test on them.
    let mut here: Vec<(Var, u8)> = Vec::new();
    for (f, tests) in p.fields().into_iter().enumerate() {
        for t in tests {
            if let Test::Eq(Operand::Var(v)) = t
                && b.var_loc[*v as usize].is_none()
                && !here.iter().any(|(x, _)| x == v)
            {
                here.push((*v, f as u8));
            }
        }
    }
    let here_field = |v: Var| here.iter().find(|(x, _)| *x == v).map(|(_, f)| *f);
    let mut c = Compiled {
        spec: AmemSpec {
            acceptable: p.acceptable,
            consts: [None; 3],
            tests: Vec::new(),
        },
        mask: 0,
        locs: [ORIGIN; 3],
        tests: Vec::new(),
        hash: Vec::new(),
    };
    for (f, tests) in p.fields().into_iter().enumerate() {
        let field = f as u8;
        let konst = |test| AlphaTest::Const { field, test };
        for t in tests {
            match t {
                Test::Eq(Operand::Const(k)) => match c.spec.consts[f] {
                    None => c.spec.consts[f] = Some(*k),
                    Some(x) if x != *k => c.spec.tests.push(konst(ConstTest::Eq(*k))),
                    Some(_) => {}
                },
                Test::Eq(Operand::Var(v)) => match b.var_loc[*v as usize] {
                    Some(loc) if c.mask & (1 << f) == 0 => {
                        c.mask |= 1 << f;
                        c.locs[f] = loc;
                        c.hash.push((field, *v));
                    }
                    Some(loc) if c.locs[f] != loc => c.tests.push(BetaTest {
                        field,
                        rel: None,
                        loc,
                        wme_is_val: true,
                    }),
                    Some(_) => {}
                    None => {
                        let g = here_field(*v).expect("bound here");
                        if g != field {
                            c.spec.tests.push(AlphaTest::Intra {
                                val: field,
                                rel: None,
                                other: g,
                            });
                        }
                    }
                },
                Test::Rel(r, Operand::Const(k)) => c.spec.tests.push(konst(ConstTest::Rel(*r, *k))),
                Test::Rel(r, Operand::Var(v)) => {
                    if let Some(loc) = b.var_loc[*v as usize] {
                        c.tests.push(BetaTest {
                            field,
                            rel: Some(*r),
                            loc,
                            wme_is_val: true,
                        });
                    } else if let Some(g) = here_field(*v) {
                        c.spec.tests.push(AlphaTest::Intra {
                            val: field,
                            rel: Some(*r),
                            other: g,
                        });
                    } else if !negated && later.get(*v as usize).copied().unwrap_or(false) {
                        deferred.push(Deferred {
                            var: *v,
                            rel: *r,
                            val: Loc { depth, field },
                        });
                    } else {
                        c.spec.tests.push(konst(ConstTest::Never));
                    }
                }
                Test::OneOf(cs) => c
                    .spec
                    .tests
                    .push(konst(ConstTest::OneOf(cs.clone().into()))),
                Test::Goal => c.spec.tests.push(konst(ConstTest::Goal)),
                Test::Impasse => c.spec.tests.push(konst(ConstTest::Impasse)),
            }
        }
    }
    let mut seen = Vec::new();
    c.spec.tests.retain(|t| {
        let new = !seen.contains(t);
        if new {
            seen.push(t.clone());
        }
        new
    });
    if !negated {
        deferred.retain(|d| match here_field(d.var) {
            Some(g) => {
                c.tests.push(BetaTest {
                    field: g,
                    rel: Some(d.rel),
                    loc: d.val,
                    wme_is_val: false,
                });
                false
            }
            None => true,
        });
        for &(v, f) in &here {
            b.var_loc[v as usize] = Some(Loc { depth, field: f });
        }
    }
    c
}
