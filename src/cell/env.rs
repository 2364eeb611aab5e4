//! The assembly cell as an [`Environment`]: the product, the conveyor, the buffer store,
//! the robot's gripper and the human operator, seen and driven through the I/O links.
//!
//! Each input phase mirrors the cell's state on the input link (layout in
//! `rules/README.md`); each output phase reads the commands on the output link, checks
//! each one physically, applies it or refuses it, and answers on the command itself with
//! `^status complete` or `^status error ^reason <why>`. Refused commands are counted and
//! never applied.

use super::advice::{Advisor, PlannerLink, Shape};
use super::buffer::Buffer;
use super::conveyor::{Conveyor, Part, Supply};
use super::motion::{Motion, MotionTimes};
use super::{ComponentId, Direction, Neighbours, Product, gripper_can_place, supported};
use crate::env::Environment;
use crate::kernel::Agent;
use crate::wm::{Symbol, WmeId};
use indexmap::IndexMap;
use std::collections::{HashMap, HashSet};

/// How the cell is set up for one run.
#[derive(Clone, Debug, serde::Serialize)]
pub struct CellConfig {
    /// Parts within reach on the conveyor at a time (k).
    pub feed: usize,
    /// Deterministic or stochastic supply.
    pub supply: Supply,
    /// Seed of the stochastic supply order.
    pub seed: u64,
    /// Parts of a kind the product does not need, mixed into stochastic supply.
    pub distractors: usize,
    /// Places in the buffer store.
    pub buffer_capacity: usize,
    /// Whether the robot's gripper rule holds physically (study scenario 2).
    pub gripper_rule: bool,
    /// Motion-time settings (distances, robot and human speed factors).
    pub times: MotionTimes,
}

/// The most parts within reach at a time (`feed`, k): each is a slot on the input link.
pub const MAX_FEED: usize = 1_000;

/// The most distractor parts mixed into stochastic supply.
pub const MAX_DISTRACTORS: usize = 10_000;

/// The most places in the buffer store.
pub const MAX_BUFFER: usize = 1_000;

impl CellConfig {
    /// Check the sizes a user gives (the command line, a study file): the one out of
    /// range, its value and what is allowed. A cell set up past these would only spend
    /// memory (slots, conveyor places) no assembly uses.
    pub fn validate(&self) -> Result<(), String> {
        let check = |what: &str, v: usize, max: usize| {
            if v > max {
                Err(format!("{what} is {v}; at most {max}"))
            } else {
                Ok(())
            }
        };
        check("feed (parts within reach, k)", self.feed, MAX_FEED)?;
        check("distractors", self.distractors, MAX_DISTRACTORS)?;
        check("buffer capacity", self.buffer_capacity, MAX_BUFFER)
    }
}

impl Default for CellConfig {
    fn default() -> Self {
        CellConfig {
            feed: 4,
            supply: Supply::Deterministic,
            seed: 1,
            distractors: 0,
            buffer_capacity: 4,
            gripper_rule: true,
            times: MotionTimes::default(),
        }
    }
}

/// Who performed an assembly step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Actor {
    /// The robot with its two-finger gripper.
    Robot,
    /// The human operator (a manual step).
    Human,
}

/// One accepted placement.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Step {
    /// Index of the component in the product.
    pub index: usize,
    /// The component's name.
    pub component: String,
    /// Its position (minimum corner).
    pub position: [f64; 3],
    /// Robot or human.
    pub by: Actor,
    /// The MTM time of the step in seconds (already scaled for the actor).
    pub seconds: f64,
    /// Whether the gripper rule allowed the robot to place it at that moment.
    pub robot_could: bool,
    /// The rank of this component among the planner's suggestions shown when it was
    /// placed (`None`: not suggested, or no planner).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub suggested_rank: Option<usize>,
    /// How much more than the best suggestion that suggestion cost (0: a best one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub suggested_delta: Option<f64>,
}

/// One refused command.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Refusal {
    /// The command name (`build`, `reach`, ...).
    pub command: String,
    /// Why it was refused (also put on the command as `^reason`).
    pub reason: String,
    /// The decision count when it was refused.
    pub decision: u64,
}

/// Symbols of the input-link structure that stay for the whole run.
struct Links {
    comp: Vec<Symbol>,
    comp_of: HashMap<Symbol, usize>,
    part: HashMap<u32, Symbol>,
    part_of: HashMap<Symbol, u32>,
    root: Symbol,
    conveyor: Symbol,
    buffer: Symbol,
    gripper: Symbol,
    slots: Vec<Symbol>,
    supply: Vec<(String, Symbol)>,
    planner: Option<Symbol>,
}

/// The cell: state, counters and the link bookkeeping.
pub struct CellEnv {
    product: Product,
    neighbours: Neighbours,
    config: CellConfig,
    placed: Vec<bool>,
    conveyor: Conveyor,
    buffer: Buffer,
    holding: Option<Part>,
    motion: Motion,
    motion_seconds: f64,
    last_placed: Option<usize>,
    steps: Vec<Step>,
    refusals: Vec<Refusal>,
    commands: usize,
    rotations: u64,
    links: Option<Links>,
    shown: IndexMap<(Symbol, Symbol, Symbol), WmeId>,
    handled: IndexMap<Symbol, Vec<WmeId>>,
    advisor: Option<Advisor>,
    positions: Vec<[f64; 3]>,
}

impl CellEnv {
    /// A cell to assemble `product` under `config`.
    pub fn new(product: Product, config: CellConfig) -> CellEnv {
        let neighbours = Neighbours::of(&product);
        let mut order: Vec<usize> = (0..product.len()).collect();
        order.sort_by(|&a, &b| {
            let (ca, cb) = (&product.components()[a], &product.components()[b]);
            ca.min.z.total_cmp(&cb.min.z).then(a.cmp(&b))
        });
        let kinds: Vec<String> = order
            .iter()
            .map(|&i| product.components()[i].kind.clone())
            .collect();
        let kinds = Conveyor::arrange(&kinds, config.supply, config.distractors, config.seed);
        CellEnv {
            placed: vec![false; product.len()],
            conveyor: Conveyor::new(kinds, config.feed),
            buffer: Buffer::new(config.buffer_capacity),
            holding: None,
            motion: Motion::Idle,
            motion_seconds: 0.0,
            last_placed: None,
            steps: Vec::new(),
            refusals: Vec::new(),
            commands: 0,
            rotations: 0,
            links: None,
            shown: IndexMap::new(),
            handled: IndexMap::new(),
            advisor: None,
            positions: product
                .components()
                .iter()
                .map(|c| [c.min.x, c.min.y, c.min.z])
                .collect(),
            neighbours,
            product,
            config,
        }
    }

    /// A cell that consults the graph-based planner each input phase while it is idle and
    /// shows its suggestions on the input link (`^planner`). The planner must have been
    /// prepared for `product`.
    pub fn with_planner(product: Product, config: CellConfig, link: PlannerLink) -> CellEnv {
        let mut env = CellEnv::new(product, config);
        env.advisor = Some(Advisor::new(link));
        env
    }

    /// Time spent asking the planner (queries and the feasibility check).
    pub fn planner_time(&self) -> std::time::Duration {
        self.advisor
            .as_ref()
            .map_or(std::time::Duration::ZERO, |a| a.time)
    }

    /// Queries made to the planner.
    pub fn planner_queries(&self) -> u64 {
        self.advisor.as_ref().map_or(0, |a| a.queries)
    }

    /// Queries the planner refused (their messages).
    pub fn planner_errors(&self) -> &[String] {
        self.advisor.as_ref().map_or(&[], |a| &a.errors)
    }

    /// How the planner is consulted, if it is.
    pub fn planner_link(&self) -> Option<&PlannerLink> {
        self.advisor.as_ref().map(|a| a.link())
    }

    /// The components the planner rules out as next steps now (empty without a planner).
    pub fn planner_infeasible(&self) -> Vec<ComponentId> {
        self.advisor
            .as_ref()
            .map_or_else(Vec::new, |a| a.infeasible().collect())
    }

    /// The product being assembled.
    pub fn product(&self) -> &Product {
        &self.product
    }
    /// The neighbour relation of the product.
    pub fn neighbours(&self) -> &Neighbours {
        &self.neighbours
    }
    /// The configuration.
    pub fn config(&self) -> &CellConfig {
        &self.config
    }
    /// The accepted placements in order.
    pub fn steps(&self) -> &[Step] {
        &self.steps
    }
    /// The refused commands in order.
    pub fn refusals(&self) -> &[Refusal] {
        &self.refusals
    }
    /// Commands read from the output link in all.
    pub fn commands(&self) -> usize {
        self.commands
    }
    /// Times the conveyor was advanced.
    pub fn rotations(&self) -> u64 {
        self.rotations
    }
    /// Whether every component is placed.
    pub fn complete(&self) -> bool {
        self.placed.iter().all(|&p| p)
    }

    fn sym(agent: &mut Agent, s: &str) -> Symbol {
        agent.syms.str(s)
    }

    /// Build the parts of the input link that never change.
    fn build_static(&mut self, agent: &mut Agent) {
        let il = agent.input_link;
        let root = il;
        let product = agent.new_input_id('P');
        let conveyor = agent.new_input_id('C');
        let buffer = agent.new_input_id('B');
        let gripper = agent.new_input_id('G');
        for (a, v) in [
            ("product", product),
            ("conveyor", conveyor),
            ("buffer", buffer),
            ("gripper", gripper),
        ] {
            let a = Self::sym(agent, a);
            agent.add_input(root, a, v);
        }
        let comp: Vec<Symbol> = (0..self.product.len())
            .map(|_| agent.new_input_id('X'))
            .collect();
        let n = &self.neighbours;
        for (i, c) in self.product.components().iter().enumerate() {
            let x = comp[i];
            let attr = |agent: &mut Agent, s: &str| agent.syms.str(s);
            let a = attr(agent, "component");
            agent.add_input(product, a, x);
            let name = agent.syms.str(&c.name);
            let kind = agent.syms.str(&c.kind);
            for (a, v) in [
                ("name", name),
                ("kind", kind),
                ("x", Symbol::float(c.min.x)),
                ("y", Symbol::float(c.min.y)),
                ("z", Symbol::float(c.min.z)),
            ] {
                let a = attr(agent, a);
                agent.add_input(x, a, v);
            }
            let id = ComponentId(i as u32);
            let horiz = [
                Direction::PosX,
                Direction::NegX,
                Direction::PosY,
                Direction::NegY,
            ]
            .iter()
            .map(|&d| n.get(id, d).len())
            .sum::<usize>();
            let a = attr(agent, "horizontal-neighbours");
            agent.add_input(x, a, Symbol::int(horiz as i64));
            for (d, an) in [
                (Direction::NegZ, "below"),
                (Direction::PosX, "neighbour-x"),
                (Direction::NegX, "neighbour-x"),
                (Direction::PosY, "neighbour-y"),
                (Direction::NegY, "neighbour-y"),
            ] {
                let a = attr(agent, an);
                for m in n.get(id, d) {
                    agent.add_input(x, a, comp[m.index()]);
                }
            }
            let a = attr(agent, "neighbour");
            for m in n.all(id) {
                agent.add_input(x, a, comp[m.index()]);
            }
        }
        let slots = (0..self.config.feed.max(1))
            .map(|i| {
                let s = agent.new_input_id('S');
                let a = agent.syms.str("slot");
                agent.add_input(conveyor, a, s);
                let a = agent.syms.str("index");
                agent.add_input(s, a, Symbol::int(i as i64 + 1));
                s
            })
            .collect();
        let planner = self.advisor.is_some().then(|| {
            let p = agent.new_input_id('N');
            let a = agent.syms.str("planner");
            agent.add_input(root, a, p);
            p
        });
        let mut kinds: Vec<String> = self.product.kinds().iter().map(|s| s.to_string()).collect();
        if self.config.supply == Supply::Stochastic && self.config.distractors > 0 {
            kinds.push("distractor".into());
        }
        let supply = kinds
            .into_iter()
            .map(|k| {
                let s = agent.new_input_id('K');
                let a = agent.syms.str("kind");
                let v = agent.syms.str(&k);
                agent.add_input(s, a, v);
                (k, s)
            })
            .collect();
        self.links = Some(Links {
            comp_of: comp.iter().enumerate().map(|(i, &s)| (s, i)).collect(),
            comp,
            part: HashMap::new(),
            part_of: HashMap::new(),
            root,
            conveyor,
            buffer,
            gripper,
            slots,
            supply,
            planner,
        });
    }

    /// The identifier of a part on the input link (made when first seen).
    fn part_sym(&mut self, agent: &mut Agent, p: &Part) -> Symbol {
        let links = self.links.as_mut().expect("links built");
        if let Some(&s) = links.part.get(&p.id) {
            return s;
        }
        let s = agent.new_input_id('Q');
        let (a, v) = (
            agent.syms.str("name"),
            agent.syms.str(&format!("p{}", p.id)),
        );
        agent.add_input(s, a, v);
        let (a, v) = (agent.syms.str("kind"), agent.syms.str(&p.kind));
        agent.add_input(s, a, v);
        links.part.insert(p.id, s);
        links.part_of.insert(s, p.id);
        s
    }

    /// The changing part of the input link as (id, attribute, value) triples.
    fn dynamic(&mut self, agent: &mut Agent) -> Vec<(Symbol, Symbol, Symbol)> {
        let mut out = Vec::new();
        let yes = agent.syms.str("yes");
        let no = agent.syms.str("no");
        let built = agent.syms.str("built");
        let comp = self.links.as_ref().expect("links").comp.clone();
        for (i, &x) in comp.iter().enumerate() {
            out.push((x, built, if self.placed[i] { yes } else { no }));
        }
        let l = self.links.as_ref().expect("links");
        let (root, conveyor, buffer, gripper) = (l.root, l.conveyor, l.buffer, l.gripper);
        let slots = l.slots.clone();
        let supply = l.supply.clone();
        let visible: Vec<Part> = self.conveyor.visible().cloned().collect();
        let a_part = agent.syms.str("part");
        let mut best: IndexMap<String, Symbol> = IndexMap::new();
        if let Some(h) = self.holding.clone() {
            let s = self.part_sym(agent, &h);
            let a = agent.syms.str("holding");
            out.push((gripper, a, s));
            best.insert(h.kind.clone(), s);
        } else {
            let (a, v) = (agent.syms.str("holding"), agent.syms.str("nothing"));
            out.push((gripper, a, v));
        }
        let (a, v) = (agent.syms.str("motion"), agent.syms.str(self.motion.name()));
        out.push((gripper, a, v));
        for p in self.buffer.parts().to_vec() {
            let s = self.part_sym(agent, &p);
            out.push((buffer, a_part, s));
            best.entry(p.kind.clone()).or_insert(s);
        }
        let a = agent.syms.str("room");
        out.push((buffer, a, if self.buffer.has_room() { yes } else { no }));
        for (slot, p) in slots.iter().zip(&visible) {
            let s = self.part_sym(agent, p);
            out.push((*slot, a_part, s));
            best.entry(p.kind.clone()).or_insert(s);
        }
        let a_supply = agent.syms.str("supply");
        for (k, s) in supply {
            if let Some(&p) = best.get(&k) {
                out.push((root, a_supply, s));
                out.push((s, a_part, p));
            }
        }
        let a = agent.syms.str("turns");
        out.push((conveyor, a, Symbol::int(self.rotations as i64)));
        let n = self.placed.iter().filter(|&&p| p).count();
        let a = agent.syms.str("placed");
        out.push((root, a, Symbol::int(n as i64)));
        let a = agent.syms.str("remaining");
        out.push((root, a, Symbol::int((self.placed.len() - n) as i64)));
        if let Some(i) = self.last_placed {
            let a = agent.syms.str("last-placed");
            out.push((root, a, comp[i]));
        }
        self.advise(agent, &comp, &mut out);
        out
    }

    /// Ask the planner while the cell is idle (no motion under way) and show its answer.
    fn advise(
        &mut self,
        agent: &mut Agent,
        comp: &[Symbol],
        out: &mut Vec<(Symbol, Symbol, Symbol)>,
    ) {
        let Some(root) = self.links.as_ref().and_then(|l| l.planner) else {
            return;
        };
        let Some(advisor) = self.advisor.as_mut() else {
            return;
        };
        let shape = Shape {
            comp,
            positions: &self.positions,
        };
        if self.motion == Motion::Idle {
            let built = crate::planner::ComponentSet::from_ids(
                (0..self.placed.len())
                    .filter(|&i| self.placed[i])
                    .map(|i| ComponentId(i as u32)),
            );
            let mut available: Vec<(String, usize)> = Vec::new();
            for p in self
                .holding
                .iter()
                .chain(self.buffer.parts())
                .chain(self.conveyor.visible())
            {
                match available.iter_mut().find(|(k, _)| *k == p.kind) {
                    Some(e) => e.1 += 1,
                    None => available.push((p.kind.clone(), 1)),
                }
            }
            available.sort();
            let last = self.steps.last().map(|s| match s.by {
                Actor::Robot => crate::planner::Agent::Robot,
                Actor::Human => crate::planner::Agent::Human,
            });
            advisor.update(agent, built, available, last, &shape);
        }
        out.extend(advisor.triples(agent, root, &shape));
    }

    fn refuse(&mut self, agent: &mut Agent, cmd: Symbol, name: &str, reason: &str) {
        self.refusals.push(Refusal {
            command: name.to_string(),
            reason: reason.to_string(),
            decision: agent.stats.decisions,
        });
        let (a, v) = (agent.syms.str("status"), agent.syms.str("error"));
        let w1 = agent.add_input(cmd, a, v);
        let (a, v) = (agent.syms.str("reason"), agent.syms.str(reason));
        let w2 = agent.add_input(cmd, a, v);
        self.handled.entry(cmd).or_default().extend([w1, w2]);
    }

    fn accept(&mut self, agent: &mut Agent, cmd: Symbol) {
        let (a, v) = (agent.syms.str("status"), agent.syms.str("complete"));
        let w = agent.add_input(cmd, a, v);
        self.handled.entry(cmd).or_default().push(w);
    }

    /// A parameter of a command, as its symbol.
    fn param(agent: &Agent, cmd: Symbol, name: &str) -> Option<Symbol> {
        let a = agent.syms.find_str(name)?;
        agent
            .children(cmd)
            .into_iter()
            .find(|(at, _, _)| *at == a)
            .map(|(_, v, _)| v)
    }

    fn component_param(&self, agent: &Agent, cmd: Symbol) -> Result<usize, &'static str> {
        let v = Self::param(agent, cmd, "component").ok_or("missing-component")?;
        let l = self.links.as_ref().expect("links");
        if let Some(&i) = l.comp_of.get(&v) {
            return Ok(i);
        }
        let text = agent.syms.to_text(v).trim_matches('|').to_string();
        self.product
            .find(&text)
            .map(|c| c.index())
            .ok_or("unknown-component")
    }

    fn part_param(&self, agent: &Agent, cmd: Symbol) -> Result<Option<u32>, &'static str> {
        let Some(v) = Self::param(agent, cmd, "part") else {
            return Ok(None);
        };
        let l = self.links.as_ref().expect("links");
        if let Some(&p) = l.part_of.get(&v) {
            return Ok(Some(p));
        }
        let text = agent.syms.to_text(v).trim_matches('|').to_string();
        text.strip_prefix('p')
            .and_then(|n| n.parse().ok())
            .map(Some)
            .ok_or("unknown-part")
    }

    /// Where part `id` is: held, in the buffer, or within reach on the conveyor.
    fn available(&self, id: u32) -> Option<&Part> {
        self.holding
            .as_ref()
            .filter(|p| p.id == id)
            .or_else(|| self.buffer.parts().iter().find(|p| p.id == id))
            .or_else(|| self.conveyor.visible().find(|p| p.id == id))
    }

    /// A part of `kind` available anywhere (held first, then buffer, then conveyor).
    fn any_of_kind(&self, kind: &str) -> Option<u32> {
        self.holding
            .iter()
            .chain(self.buffer.parts())
            .chain(self.conveyor.visible())
            .find(|p| p.kind == kind)
            .map(|p| p.id)
    }

    /// Remove part `id` from wherever it is.
    fn take_part(&mut self, id: u32) -> Option<Part> {
        if self.holding.as_ref().is_some_and(|p| p.id == id) {
            return self.holding.take();
        }
        self.buffer.take(id).or_else(|| self.conveyor.take(id))
    }

    /// Check that component `c` can be placed now with part `part` (or any of its kind).
    fn check_place(&self, c: usize, part: Option<u32>) -> Result<u32, &'static str> {
        if self.placed[c] {
            return Err("already-built");
        }
        if !supported(&self.neighbours, &self.placed, ComponentId(c as u32)) {
            return Err("bottom-neighbour-missing");
        }
        let kind = &self.product.components()[c].kind;
        let id = match part {
            Some(id) => {
                let p = self.available(id).ok_or("part-not-available")?;
                if &p.kind != kind {
                    return Err("wrong-kind");
                }
                id
            }
            None => self.any_of_kind(kind).ok_or("part-not-available")?,
        };
        Ok(id)
    }

    fn robot_can(&self, c: usize) -> bool {
        gripper_can_place(&self.neighbours, &self.placed, ComponentId(c as u32))
    }

    fn place(&mut self, c: usize, part: u32, by: Actor, seconds: f64) {
        let robot_could = self.robot_can(c);
        let advice = self.advisor.as_ref().and_then(|a| a.rank_of(c));
        self.take_part(part);
        self.placed[c] = true;
        self.last_placed = Some(c);
        let comp = &self.product.components()[c];
        self.steps.push(Step {
            index: c,
            component: comp.name.clone(),
            position: [comp.min.x, comp.min.y, comp.min.z],
            by,
            seconds,
            robot_could,
            suggested_rank: advice.map(|a| a.0),
            suggested_delta: advice.map(|a| a.1),
        });
    }

    /// Execute one command; Err is the refusal reason.
    fn execute(&mut self, agent: &Agent, name: &str, cmd: Symbol) -> Result<(), &'static str> {
        match name {
            "build" | "request-human" => {
                let c = self.component_param(agent, cmd)?;
                let part = self.check_place(c, self.part_param(agent, cmd)?)?;
                let human = name == "request-human";
                if !human && self.config.gripper_rule && !self.robot_can(c) {
                    return Err("gripper-blocked");
                }
                if !human && self.holding.as_ref().is_some_and(|p| p.id != part) {
                    return Err("gripper-full");
                }
                let by = if human { Actor::Human } else { Actor::Robot };
                let secs = self.config.times.placement(&self.product, c, by);
                self.place(c, part, by, secs);
                self.motion = Motion::Idle;
                Ok(())
            }
            "store" => {
                let id = self.part_param(agent, cmd)?.ok_or("missing-part")?;
                if !self.buffer.has_room() {
                    return Err("buffer-full");
                }
                let in_reach = self.conveyor.visible().any(|p| p.id == id);
                let held = self.holding.as_ref().is_some_and(|p| p.id == id);
                if !in_reach && !held {
                    return Err("part-not-available");
                }
                let p = self.take_part(id).ok_or("part-not-available")?;
                let _ = self.buffer.store(p);
                self.motion = Motion::Idle;
                Ok(())
            }
            "fetch" => {
                let id = self.part_param(agent, cmd)?.ok_or("missing-part")?;
                if self.holding.is_some() {
                    return Err("gripper-full");
                }
                let p = self.buffer.take(id).ok_or("part-not-in-buffer")?;
                self.holding = Some(p);
                self.motion = Motion::Grasped;
                Ok(())
            }
            "rotate" => {
                self.conveyor.rotate();
                self.rotations += 1;
                Ok(())
            }
            "reach" | "grasp" | "move" | "position" | "release" => {
                self.motion_command(agent, name, cmd)
            }
            _ => Err("unknown-command"),
        }
    }

    /// The MTM-level motions: REACH → GRASP → MOVE → POSITION → RELEASE.
    fn motion_command(
        &mut self,
        agent: &Agent,
        name: &str,
        cmd: Symbol,
    ) -> Result<(), &'static str> {
        let t = self.config.times;
        match (name, self.motion) {
            ("reach", Motion::Idle) => {
                let id = self.part_param(agent, cmd)?.ok_or("missing-part")?;
                self.available(id).ok_or("part-not-available")?;
                self.motion_seconds = t.reach_s();
                self.motion = Motion::Reached(id);
                Ok(())
            }
            ("grasp", Motion::Reached(id)) => {
                let p = self.take_part(id).ok_or("part-not-available")?;
                self.holding = Some(p);
                self.motion_seconds += t.grasp_s();
                self.motion = Motion::Grasped;
                Ok(())
            }
            ("move", Motion::Grasped) => {
                let c = self.component_param(agent, cmd)?;
                self.motion_seconds += t.move_s(&self.product, c);
                self.motion = Motion::Moved(c);
                Ok(())
            }
            ("position", Motion::Moved(c)) => {
                let held = self.holding.as_ref().map(|p| p.id);
                self.check_place(c, held)?;
                if self.config.gripper_rule && !self.robot_can(c) {
                    return Err("gripper-blocked");
                }
                self.motion_seconds += t.position_s();
                self.motion = Motion::Positioned(c);
                Ok(())
            }
            ("release", Motion::Positioned(c)) => {
                let part = self.holding.as_ref().map(|p| p.id).ok_or("gripper-empty")?;
                let secs = (self.motion_seconds + t.release_s()) * t.robot_factor;
                self.place(c, part, Actor::Robot, secs);
                self.motion = Motion::Idle;
                self.motion_seconds = 0.0;
                Ok(())
            }
            _ => Err("motion-out-of-order"),
        }
    }
}

impl Environment for CellEnv {
    fn input(&mut self, agent: &mut Agent) {
        if self.links.is_none() {
            self.build_static(agent);
        }
        let want = self.dynamic(agent);
        let want_set: HashSet<_> = want.iter().copied().collect();
        let stale: Vec<_> = self
            .shown
            .keys()
            .filter(|k| !want_set.contains(k))
            .copied()
            .collect();
        for k in stale {
            if let Some(w) = self.shown.shift_remove(&k) {
                agent.remove_input(w);
            }
        }
        for t in want {
            if !self.shown.contains_key(&t) {
                let w = agent.add_input(t.0, t.1, t.2);
                self.shown.insert(t, w);
            }
        }
    }

    fn output(&mut self, agent: &mut Agent) {
        let ol = agent.output_link;
        let present: Vec<(Symbol, Symbol, WmeId)> = agent.children(ol);
        let live: HashSet<Symbol> = present.iter().map(|c| c.1).collect();
        let gone: Vec<Symbol> = self
            .handled
            .keys()
            .filter(|k| !live.contains(k))
            .copied()
            .collect();
        for g in gone {
            for w in self.handled.shift_remove(&g).unwrap_or_default() {
                if agent.wm.get(w).is_some() {
                    agent.remove_input(w);
                }
            }
        }
        for (attr, cmd, _) in present {
            if !cmd.is_id() || self.handled.contains_key(&cmd) {
                continue;
            }
            self.commands += 1;
            let name = agent.syms.to_text(attr);
            match self.execute(agent, &name, cmd) {
                Ok(()) => self.accept(agent, cmd),
                Err(reason) => self.refuse(agent, cmd, &name, reason),
            }
        }
    }

    fn done(&self) -> bool {
        self.complete()
    }
}
