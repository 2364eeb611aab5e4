//! Loading a workplace file: TOML → [`FileDoc`] (serde, unknown fields refused) → checks →
//! [`Workplace`]. Every error names the file, line, column and field.

use super::allocation::Allocation;
use super::destination::{Category, ObjectKind, destination};
use super::error::{HrtaError, Location};
use super::file::*;
use super::geom::{ConvexPolygon, Vec2, v2};
use super::locate::{FieldPath, line_col, locate};
use super::mtm_uas;
use super::workplace::*;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The most simulation steps (`max_time_s / dt_s`) a workplace may ask for: the default
/// (5 cycles at 0.05 s) is a few thousand; ten million take seconds.
pub const MAX_STEPS: f64 = 1e7;

/// Top-level keys that belong to the layout (and may come from a separate layout file).
const LAYOUT_KEYS: [&str; 9] = [
    "area",
    "line",
    "cars",
    "obstacles",
    "containers",
    "tools",
    "parts",
    "mounts",
    "agents",
];

/// Read and check a workplace file (and the layout file it names, if any).
pub fn load(path: &Path) -> Result<Workplace, HrtaError> {
    let text = read(path)?;
    parse(&text, path)
}

/// Check a workplace given as text; `path` names it in messages and anchors a relative
/// `layout = "..."` reference, which is read from disk.
pub fn parse(text: &str, path: &Path) -> Result<Workplace, HrtaError> {
    parse_with(text, path, &|p: &Path| crate::input::read_to_string(p))
}

/// Like [`parse`], reading a referenced layout file with `read_layout` (so that embedded
/// examples and tests need no files).
pub fn parse_with(
    text: &str,
    path: &Path,
    read_layout: &dyn Fn(&Path) -> std::io::Result<String>,
) -> Result<Workplace, HrtaError> {
    let mut doc: FileDoc = from_toml(text, path)?;
    let mut layout_src: Option<(PathBuf, String)> = None;
    if let Some(rel) = doc.layout.clone() {
        let here = FieldPath::root();
        if let Some(k) = layout_keys_present(&doc).first() {
            return Err(invalid(
                path,
                text,
                &here.key(k),
                format!("`{k}` is defined here although `layout` names a layout file"),
            ));
        }
        let lpath = path.parent().unwrap_or(Path::new(".")).join(&rel);
        let ltext = read_layout(&lpath).map_err(|source| HrtaError::Invalid {
            at: locate(path, text, &here.key("layout")),
            message: format!("cannot read layout file {}: {source}", lpath.display()),
        })?;
        let ldoc: FileDoc = from_toml(&ltext, &lpath)?;
        if let Some(k) = work_keys_present(&ldoc).first() {
            return Err(invalid(
                &lpath,
                &ltext,
                &here.key(k),
                format!(
                    "a layout file holds only {}; `{k}` belongs in the workplace file",
                    LAYOUT_KEYS.join(", ")
                ),
            ));
        }
        merge_layout(&mut doc, ldoc);
        layout_src = Some((lpath, ltext));
    }
    let ctx = Ctx {
        work: (path, text),
        layout: layout_src.as_ref().map(|(p, t)| (p.as_path(), t.as_str())),
    };
    Builder::new(&ctx, &doc).build()
}

fn read(path: &Path) -> Result<String, HrtaError> {
    crate::input::read_to_string(path).map_err(|source| HrtaError::Io {
        path: path.to_path_buf(),
        source,
    })
}

fn from_toml(text: &str, path: &Path) -> Result<FileDoc, HrtaError> {
    toml::from_str(text).map_err(|e| {
        let (line, column) = e.span().map_or((1, 1), |s| line_col(text, s.start));
        HrtaError::Syntax {
            at: Location {
                file: path.to_path_buf(),
                line,
                column,
                field: String::new(),
            },
            message: e.message().trim().to_string(),
        }
    })
}

fn invalid(file: &Path, text: &str, at: &FieldPath, message: String) -> HrtaError {
    HrtaError::Invalid {
        at: locate(file, text, at),
        message,
    }
}

fn layout_keys_present(d: &FileDoc) -> Vec<&'static str> {
    let mut v = Vec::new();
    let flags = [
        d.area.is_some(),
        d.line.is_some(),
        !d.cars.is_empty(),
        !d.obstacles.is_empty(),
        !d.containers.is_empty(),
        !d.tools.is_empty(),
        !d.parts.is_empty(),
        !d.mounts.is_empty(),
        !d.agents.is_empty(),
    ];
    for (k, f) in LAYOUT_KEYS.iter().zip(flags) {
        if f {
            v.push(*k);
        }
    }
    v
}

fn work_keys_present(d: &FileDoc) -> Vec<&'static str> {
    let mut v = Vec::new();
    let pairs = [
        ("workplace", d.workplace.is_some()),
        ("layout", d.layout.is_some()),
        ("simulation", d.simulation.is_some()),
        ("fitness", d.fitness.is_some()),
        ("tasks", !d.tasks.is_empty()),
        ("precedence", d.precedence.is_some()),
        ("allocation", d.allocation.is_some()),
    ];
    for (k, f) in pairs {
        if f {
            v.push(k);
        }
    }
    v
}

fn merge_layout(doc: &mut FileDoc, l: FileDoc) {
    doc.area = l.area;
    doc.line = l.line;
    doc.cars = l.cars;
    doc.obstacles = l.obstacles;
    doc.containers = l.containers;
    doc.tools = l.tools;
    doc.parts = l.parts;
    doc.mounts = l.mounts;
    doc.agents = l.agents;
}

/// The source texts, to turn field paths into locations.
struct Ctx<'a> {
    work: (&'a Path, &'a str),
    layout: Option<(&'a Path, &'a str)>,
}

impl Ctx<'_> {
    fn err(&self, at: &FieldPath, message: impl Into<String>) -> HrtaError {
        let in_layout =
            matches!(at.0.first(), Some(super::locate::Seg::Key(k)) if LAYOUT_KEYS.contains(k));
        let (file, text) = match (in_layout, self.layout) {
            (true, Some(l)) => l,
            _ => self.work,
        };
        invalid(file, text, at, message.into())
    }
}

type R<T> = Result<T, HrtaError>;

struct Builder<'a> {
    ctx: &'a Ctx<'a>,
    doc: &'a FileDoc,
    object_ids: HashMap<&'a str, usize>,
    objects: Vec<Object>,
    containers: Vec<Container>,
    cars: Vec<Car>,
}

fn p(a: P2) -> Vec2 {
    v2(a[0], a[1])
}

impl<'a> Builder<'a> {
    fn new(ctx: &'a Ctx<'a>, doc: &'a FileDoc) -> Self {
        Self {
            ctx,
            doc,
            object_ids: HashMap::new(),
            objects: Vec::new(),
            containers: Vec::new(),
            cars: Vec::new(),
        }
    }

    fn positive(&self, x: f64, at: FieldPath, what: &str) -> R<f64> {
        if x.is_finite() && x > 0.0 {
            Ok(x)
        } else {
            Err(self
                .ctx
                .err(&at, format!("{what} must be a positive number, got {x}")))
        }
    }

    fn non_negative(&self, x: f64, at: FieldPath, what: &str) -> R<f64> {
        if x.is_finite() && x >= 0.0 {
            Ok(x)
        } else {
            Err(self
                .ctx
                .err(&at, format!("{what} must be zero or positive, got {x}")))
        }
    }

    fn finite2(&self, a: P2, at: FieldPath) -> R<Vec2> {
        if a.iter().all(|x| x.is_finite()) {
            Ok(p(a))
        } else {
            Err(self.ctx.err(&at, "coordinates must be finite numbers"))
        }
    }

    fn polygon(&self, pts: &[P2], at: FieldPath) -> R<ConvexPolygon> {
        let v: Vec<Vec2> = pts.iter().map(|&a| p(a)).collect();
        ConvexPolygon::new(&v).map_err(|e| self.ctx.err(&at, e.to_string()))
    }

    fn build(mut self) -> R<Workplace> {
        let root = FieldPath::root();
        let doc = self.doc;
        let meta = doc.workplace.as_ref().ok_or_else(|| {
            self.ctx.err(
                &root,
                "missing `[workplace]` table (with `name` and `cycle_time_s`)",
            )
        })?;
        let cycle = self.positive(
            meta.cycle_time_s,
            root.key("workplace").key("cycle_time_s"),
            "cycle_time_s",
        )?;
        let settings = self.settings(cycle)?;
        let weights = self.weights()?;
        let area = self.area()?;
        let (line_direction, line_speed) = self.line()?;
        self.cars()?;
        let obstacles = self.obstacles()?;
        self.objects()?;
        let mounts = self.mounts()?;
        let agents = self.agents(area)?;
        let tasks = self.tasks()?;
        let tasks = self.precedence(tasks)?;
        let mut wp = Workplace {
            name: meta.name.clone(),
            description: meta.description.clone(),
            source: self.ctx.work.0.to_path_buf(),
            cycle_time_s: cycle,
            settings,
            weights,
            area,
            line_direction,
            line_speed,
            cars: std::mem::take(&mut self.cars),
            obstacles,
            objects: std::mem::take(&mut self.objects),
            containers: std::mem::take(&mut self.containers),
            mounts,
            agents,
            tasks,
            default_allocation: None,
        };
        mark_movable(&mut wp);
        wp.default_allocation = self.allocation(&wp)?;
        Ok(wp)
    }

    fn settings(&self, cycle: f64) -> R<Settings> {
        let at = FieldPath::root().key("simulation");
        let d = FileSim::default();
        let s = self.doc.simulation.as_ref().unwrap_or(&d);
        let dt = self.positive(s.dt_s.unwrap_or(0.05), at.key("dt_s"), "dt_s")?;
        if dt > 1.0 {
            return Err(self.ctx.err(
                &at.key("dt_s"),
                format!("dt_s = {dt} is too coarse (at most 1 s)"),
            ));
        }
        let max_time = self.positive(
            s.max_time_s.unwrap_or(5.0 * cycle),
            at.key("max_time_s"),
            "max_time_s",
        )?;
        // A simulation is one step per dt up to max_time: bound the steps, so that a tiny
        // dt (1e-9 s) or a huge horizon is an error and not a run of hours.
        let steps = max_time / dt;
        if steps > MAX_STEPS {
            let field = if s.dt_s.is_some() {
                "dt_s"
            } else {
                "max_time_s"
            };
            return Err(self.ctx.err(
                &at.key(field),
                format!(
                    "max_time_s / dt_s = {max_time} s / {dt} s is {steps:.0} steps; at most {MAX_STEPS:.0} (raise dt_s or lower max_time_s)"
                ),
            ));
        }
        Ok(Settings {
            dt_s: dt,
            max_time_s: max_time,
            arrive_m: self.positive(s.arrive_m.unwrap_or(0.05), at.key("arrive_m"), "arrive_m")?,
            clearance_m: self.non_negative(
                s.clearance_m.unwrap_or(0.05),
                at.key("clearance_m"),
                "clearance_m",
            )?,
            replan_s: self.positive(s.replan_s.unwrap_or(0.5), at.key("replan_s"), "replan_s")?,
        })
    }

    fn weights(&self) -> R<Weights> {
        let at = FieldPath::root().key("fitness");
        let def = Weights::default();
        let Some(w) = &self.doc.fitness else {
            return Ok(def);
        };
        let out = Weights {
            progress: self.non_negative(
                w.progress.unwrap_or(def.progress),
                at.key("progress"),
                "progress",
            )?,
            waiting: self.non_negative(
                w.waiting.unwrap_or(def.waiting),
                at.key("waiting"),
                "waiting",
            )?,
            distance: self.non_negative(
                w.distance.unwrap_or(def.distance),
                at.key("distance"),
                "distance",
            )?,
        };
        if out.progress + out.waiting + out.distance <= 0.0 {
            return Err(self
                .ctx
                .err(&at, "at least one fitness weight must be positive"));
        }
        Ok(out)
    }

    fn area(&self) -> R<(Vec2, Vec2)> {
        let at = FieldPath::root().key("area");
        let a = self.doc.area.as_ref().ok_or_else(|| {
            self.ctx.err(
                &FieldPath::root(),
                "missing `[area]` (with `min` and `max` corners)",
            )
        })?;
        let (lo, hi) = (
            self.finite2(a.min, at.key("min"))?,
            self.finite2(a.max, at.key("max"))?,
        );
        if hi.x <= lo.x || hi.y <= lo.y {
            return Err(self
                .ctx
                .err(&at.key("max"), "`max` must be above and right of `min`"));
        }
        Ok((lo, hi))
    }

    fn line(&self) -> R<(Vec2, f64)> {
        let at = FieldPath::root().key("line");
        let l = self.doc.line.as_ref().ok_or_else(|| {
            self.ctx.err(
                &FieldPath::root(),
                "missing `[line]` (with `direction` and `speed_m_s`)",
            )
        })?;
        let d = self.finite2(l.direction, at.key("direction"))?;
        if d.norm() < 1e-12 {
            return Err(self
                .ctx
                .err(&at.key("direction"), "the line direction must not be zero"));
        }
        let s = self.non_negative(l.speed_m_s, at.key("speed_m_s"), "speed_m_s")?;
        Ok((d / d.norm(), s))
    }

    fn cars(&mut self) -> R<()> {
        let at = FieldPath::root().key("cars");
        for (i, c) in self.doc.cars.iter().enumerate() {
            let here = at.index(i);
            if self.cars.iter().any(|k| k.id == c.id) {
                return Err(self
                    .ctx
                    .err(&here.key("id"), format!("car `{}` is defined twice", c.id)));
            }
            let car = Car {
                id: c.id.clone(),
                origin: self.finite2(c.origin, here.key("origin"))?,
                outline: self.polygon(&c.outline, here.key("outline"))?,
            };
            self.cars.push(car);
        }
        Ok(())
    }

    fn obstacles(&self) -> R<Vec<Obstacle>> {
        let at = FieldPath::root().key("obstacles");
        let mut out: Vec<Obstacle> = Vec::new();
        for (i, o) in self.doc.obstacles.iter().enumerate() {
            let here = at.index(i);
            if out.iter().any(|k| k.id == o.id) {
                return Err(self.ctx.err(
                    &here.key("id"),
                    format!("obstacle `{}` is defined twice", o.id),
                ));
            }
            let shape = match (&o.outline, o.center, o.size) {
                (Some(pts), None, None) => self.polygon(pts, here.key("outline"))?,
                (None, Some(c), Some(s)) => {
                    let c = self.finite2(c, here.key("center"))?;
                    let s = self.size(s, here.key("size"))?;
                    ConvexPolygon::rect(c, s / 2.0)
                }
                _ => {
                    return Err(self
                        .ctx
                        .err(&here, "give either `outline` or both `center` and `size`"));
                }
            };
            out.push(Obstacle {
                id: o.id.clone(),
                shape,
            });
        }
        Ok(out)
    }

    fn size(&self, s: P2, at: FieldPath) -> R<Vec2> {
        if s.iter().all(|x| x.is_finite() && *x > 0.0) {
            Ok(p(s))
        } else {
            Err(self.ctx.err(&at, "sizes must be positive"))
        }
    }

    fn add_object(&mut self, id: &'a str, kind: ObjectKind, at: FieldPath) -> R<usize> {
        if self.object_ids.contains_key(id) {
            return Err(self.ctx.err(
                &at,
                format!("object id `{id}` is used twice (tools, parts and containers share one set of ids)"),
            ));
        }
        let idx = self.objects.len();
        self.object_ids.insert(id, idx);
        self.objects.push(Object {
            id: id.to_string(),
            kind,
            home: None,
            container: None,
        });
        Ok(idx)
    }

    fn objects(&mut self) -> R<()> {
        let root = FieldPath::root();
        let doc = self.doc;
        for (i, t) in doc.tools.iter().enumerate() {
            self.add_object(
                &t.id,
                ObjectKind::Tool,
                root.key("tools").index(i).key("id"),
            )?;
        }
        for (i, t) in doc.parts.iter().enumerate() {
            self.add_object(
                &t.id,
                ObjectKind::Part,
                root.key("parts").index(i).key("id"),
            )?;
        }
        for (i, c) in doc.containers.iter().enumerate() {
            let o = self.add_object(
                &c.id,
                ObjectKind::Container,
                root.key("containers").index(i).key("id"),
            )?;
            self.objects[o].container = Some(i);
            self.containers.push(Container {
                id: c.id.clone(),
                object: o,
                parent: None,
                center: Vec2::zeros(),
                half: None,
                access: None,
                movable: false,
            });
        }
        self.containment()?;
        self.place_all()?;
        self.every_object_somewhere()
    }

    /// Who holds what: homes, parents, and no container inside itself.
    fn containment(&mut self) -> R<()> {
        let root = FieldPath::root();
        let doc = self.doc;
        for (i, c) in doc.containers.iter().enumerate() {
            let here = root.key("containers").index(i).key("holds");
            for (j, held) in c.holds.iter().enumerate() {
                let at = here.index(j);
                let &o = self.object_ids.get(held.as_str()).ok_or_else(|| {
                    self.ctx.err(
                        &at,
                        format!(
                            "container `{}` holds `{held}`, which is no tool, part or container",
                            c.id
                        ),
                    )
                })?;
                if let Some(prev) = self.objects[o].home {
                    return Err(self.ctx.err(
                        &at,
                        format!("`{held}` is already in container `{}`; an object starts in one container", self.containers[prev].id),
                    ));
                }
                if o == self.containers[i].object {
                    return Err(self
                        .ctx
                        .err(&at, format!("container `{}` cannot hold itself", c.id)));
                }
                self.objects[o].home = Some(i);
                if let Some(ci) = self.objects[o].container {
                    self.containers[ci].parent = Some(i);
                }
            }
        }
        for (i, c) in doc.containers.iter().enumerate() {
            let mut seen = vec![false; self.containers.len()];
            let mut k = i;
            while let Some(par) = self.containers[k].parent {
                if seen[par] {
                    return Err(self.ctx.err(
                        &root.key("containers").index(i).key("holds"),
                        format!("container `{}` ends up inside itself", c.id),
                    ));
                }
                seen[par] = true;
                k = par;
            }
        }
        Ok(())
    }

    /// Resolve every container's geometry, parents before children.
    fn place_all(&mut self) -> R<()> {
        let depth = |mut k: usize, cs: &[Container]| {
            let mut d = 0;
            while let Some(par) = cs[k].parent {
                d += 1;
                k = par;
            }
            d
        };
        let mut order: Vec<usize> = (0..self.containers.len()).collect();
        order.sort_by_key(|&i| depth(i, &self.containers));
        for i in order {
            self.place_container(i)?;
        }
        Ok(())
    }

    /// Every tool and part starts in some container.
    fn every_object_somewhere(&self) -> R<()> {
        let root = FieldPath::root();
        let doc = self.doc;
        for obj in &self.objects {
            if obj.kind != ObjectKind::Container && obj.home.is_none() {
                let (key, idx) = match obj.kind {
                    ObjectKind::Tool => ("tools", doc.tools.iter().position(|t| t.id == obj.id)),
                    _ => ("parts", doc.parts.iter().position(|t| t.id == obj.id)),
                };
                return Err(self.ctx.err(
                    &root.key(key).index(idx.unwrap_or(0)).key("id"),
                    format!(
                        "`{}` is in no container: list it in some container's `holds`",
                        obj.id
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Resolve a container's geometry (parents first).
    fn place_container(&mut self, i: usize) -> R<()> {
        let c = &self.doc.containers[i];
        let at = FieldPath::root().key("containers").index(i);
        let parent_center = self.containers[i]
            .parent
            .map(|par| self.containers[par].center);
        let center = match (c.center, parent_center) {
            (Some(cc), _) => self.finite2(cc, at.key("center"))?,
            (None, Some(pc)) => pc,
            (None, None) => {
                return Err(self.ctx.err(
                    &at,
                    format!(
                        "container `{}` needs a `center` (it is inside no other container)",
                        c.id
                    ),
                ));
            }
        };
        let half = match c.size {
            Some(s) => Some(self.size(s, at.key("size"))? / 2.0),
            None if parent_center.is_some() => None,
            None => {
                return Err(self.ctx.err(
                    &at,
                    format!(
                        "container `{}` needs a `size` (it is inside no other container)",
                        c.id
                    ),
                ));
            }
        };
        let access = match c.access {
            Some(a) => Some(self.finite2(a, at.key("access"))?),
            None => None,
        };
        let k = &mut self.containers[i];
        k.center = center;
        k.half = half;
        k.access = access;
        Ok(())
    }

    fn mounts(&self) -> R<Vec<Mount>> {
        let at = FieldPath::root().key("mounts");
        let mut out: Vec<Mount> = Vec::new();
        for (i, m) in self.doc.mounts.iter().enumerate() {
            let here = at.index(i);
            if out.iter().any(|k| k.id == m.id) {
                return Err(self.ctx.err(
                    &here.key("id"),
                    format!("mount `{}` is defined twice", m.id),
                ));
            }
            let car = match &m.car {
                Some(id) => self.cars.iter().position(|c| &c.id == id).ok_or_else(|| {
                    self.ctx.err(
                        &here.key("car"),
                        format!("no car `{id}` (cars: {})", self.car_ids()),
                    )
                })?,
                None if !self.cars.is_empty() => 0,
                None => {
                    return Err(self.ctx.err(
                        &here,
                        "a mounting location needs a car, but there is no `[[cars]]`",
                    ));
                }
            };
            out.push(Mount {
                id: m.id.clone(),
                car,
                at: self.finite2(m.at, here.key("at"))?,
                stand: match m.stand {
                    Some(s) => Some(self.finite2(s, here.key("stand"))?),
                    None => None,
                },
            });
        }
        Ok(out)
    }

    fn car_ids(&self) -> String {
        self.cars
            .iter()
            .map(|c| c.id.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    }

    fn agents(&self, area: (Vec2, Vec2)) -> R<Vec<Agent>> {
        let at = FieldPath::root().key("agents");
        if self.doc.agents.is_empty() {
            return Err(self.ctx.err(
                &FieldPath::root(),
                "no `[[agents]]`: a workplace needs at least one worker or robot",
            ));
        }
        let mut out: Vec<Agent> = Vec::new();
        for (i, a) in self.doc.agents.iter().enumerate() {
            let here = at.index(i);
            if out.iter().any(|k| k.id == a.id) {
                return Err(self.ctx.err(
                    &here.key("id"),
                    format!("agent `{}` is defined twice", a.id),
                ));
            }
            let start = self.finite2(a.start, here.key("start"))?;
            if start.x < area.0.x || start.y < area.0.y || start.x > area.1.x || start.y > area.1.y
            {
                return Err(self.ctx.err(
                    &here.key("start"),
                    "the start position lies outside the `[area]`",
                ));
            }
            let radius = self.positive(a.radius_m, here.key("radius_m"), "radius_m")?;
            let reach = self.positive(a.reach_m.unwrap_or(0.6), here.key("reach_m"), "reach_m")?;
            if reach <= radius {
                return Err(self.ctx.err(
                    &here.key("reach_m"),
                    format!("reach_m ({reach}) must be larger than radius_m ({radius})"),
                ));
            }
            out.push(Agent {
                id: a.id.clone(),
                kind: a.kind,
                start,
                speed_m_s: self.positive(a.speed_m_s, here.key("speed_m_s"), "speed_m_s")?,
                accel_m_s2: self.positive(
                    a.accel_m_s2.unwrap_or(1.0),
                    here.key("accel_m_s2"),
                    "accel_m_s2",
                )?,
                radius_m: radius,
                reaction_m: self.non_negative(
                    a.reaction_m,
                    here.key("reaction_m"),
                    "reaction_m",
                )?,
                reach_m: reach,
                gain: self.positive(a.gain.unwrap_or(4.0), here.key("gain"), "gain")?,
            });
        }
        Ok(out)
    }

    fn tasks(&self) -> R<Vec<Task>> {
        let at = FieldPath::root().key("tasks");
        let doc = self.doc;
        if doc.tasks.is_empty() {
            return Err(self
                .ctx
                .err(&FieldPath::root(), "no `[[tasks]]` in the work description"));
        }
        if doc.tasks.len() > 64 {
            return Err(self
                .ctx
                .err(&at.index(64), "at most 64 tasks are supported"));
        }
        let n = doc.tasks.len();
        let mut out = Vec::with_capacity(n);
        for (i, t) in doc.tasks.iter().enumerate() {
            let here = at.index(i);
            let mount = self
                .doc
                .mounts
                .iter()
                .position(|m| m.id == t.mount)
                .ok_or_else(|| {
                    let ids: Vec<&str> = self.doc.mounts.iter().map(|m| m.id.as_str()).collect();
                    self.ctx.err(
                        &here.key("mount"),
                        format!(
                            "no mounting location `{}` (mounts: {})",
                            t.mount,
                            ids.join(", ")
                        ),
                    )
                })?;
            let who = t
                .who
                .clone()
                .unwrap_or(vec![AgentKind::Worker, AgentKind::Robot]);
            if who.is_empty() {
                return Err(self
                    .ctx
                    .err(&here.key("who"), "`who` must name at least one agent kind"));
            }
            let mut after = Vec::new();
            for (j, &a) in t.after.iter().enumerate() {
                if a == 0 || a > n {
                    return Err(self.ctx.err(
                        &here.key("after").index(j),
                        format!("task {a} does not exist (tasks are 1..{n})"),
                    ));
                }
                if a == i + 1 {
                    return Err(self.ctx.err(
                        &here.key("after").index(j),
                        "a task cannot come after itself",
                    ));
                }
                if !after.contains(&(a - 1)) {
                    after.push(a - 1);
                }
            }
            if t.skills.is_empty() {
                return Err(self
                    .ctx
                    .err(&here, format!("task {} has no `[[tasks.skills]]`", i + 1)));
            }
            let mut skills = Vec::with_capacity(t.skills.len());
            let mut robot_skills_ok = true;
            for (j, s) in t.skills.iter().enumerate() {
                let (skill, robot_ok) = self.skill(s, here.key("skills").index(j))?;
                robot_skills_ok &= robot_ok;
                skills.push(skill);
            }
            self.check_holding(&skills, &here)?;
            out.push(Task {
                name: t.name.clone(),
                mount,
                worker_ok: who.contains(&AgentKind::Worker),
                robot_ok: who.contains(&AgentKind::Robot) && robot_skills_ok,
                after_mask: after.iter().fold(0u64, |m, &a| m | (1u64 << a)),
                after,
                skills,
            });
        }
        Ok(out)
    }

    fn mtm_time(&self, codes: &MtmCodes, at: FieldPath) -> R<f64> {
        let list = codes.codes();
        if list.is_empty() {
            return Err(self.ctx.err(&at, "the list of MTM-UAS codes is empty"));
        }
        let mut total = 0.0;
        for (i, code) in list.iter().enumerate() {
            let here = match codes {
                MtmCodes::One(_) => at.clone(),
                MtmCodes::Many(_) => at.index(i),
            };
            total +=
                mtm_uas::standard_time_s(code).map_err(|e| self.ctx.err(&here, e.to_string()))?;
        }
        Ok(total)
    }

    fn skill(&self, s: &FileSkill, at: FieldPath) -> R<(Skill, bool)> {
        let object = match &s.object {
            Some(id) => Some(*self.object_ids.get(id.as_str()).ok_or_else(|| {
                self.ctx.err(
                    &at.key("object"),
                    format!("no tool, part or container `{id}`"),
                )
            })?),
            None => None,
        };
        let kind = object.map(|o| self.objects[o].kind);
        let dest =
            destination(s.category, kind).map_err(|m| self.ctx.err(&at.key("category"), m))?;
        let reps = s.repetitions.unwrap_or(1);
        if reps == 0 {
            return Err(self
                .ctx
                .err(&at.key("repetitions"), "repetitions must be at least 1"));
        }
        let base = match (&s.mtm, s.time_s) {
            (Some(_), Some(_)) => {
                return Err(self
                    .ctx
                    .err(&at.key("time_s"), "give either `mtm` or `time_s`, not both"));
            }
            (Some(code), None) => self.mtm_time(code, at.key("mtm"))?,
            (None, Some(t)) => self.non_negative(t, at.key("time_s"), "time_s")?,
            (None, None) if matches!(s.category, Category::Walk) => 0.0,
            (None, None) => {
                return Err(self.ctx.err(
                    &at,
                    format!(
                        "skill `{}` needs a standard time: `mtm = \"AA2\"` or `time_s = 1.5`",
                        s.name
                    ),
                ));
            }
        };
        let robot_base = match (&s.robot_mtm, s.robot_time_s) {
            (Some(_), Some(_)) => {
                return Err(self.ctx.err(
                    &at.key("robot_time_s"),
                    "give either `robot_mtm` or `robot_time_s`, not both",
                ));
            }
            (Some(code), None) => self.mtm_time(code, at.key("robot_mtm"))?,
            (None, Some(t)) => self.non_negative(t, at.key("robot_time_s"), "robot_time_s")?,
            (None, None) => base,
        };
        let ergo = self.non_negative(s.ergo.unwrap_or(0.0), at.key("ergo"), "ergo")?;
        let r = reps as f64;
        Ok((
            Skill {
                name: s.name.clone(),
                category: s.category,
                object,
                destination: dest,
                time_s: [base * r, robot_base * r],
                repetitions: reps,
                ergo: ergo * r,
                mtm: s.mtm.as_ref().map(MtmCodes::joined),
            },
            s.robot.unwrap_or(true),
        ))
    }

    /// A task is self-contained: what it places or handles it must have picked (the object
    /// itself or a container holding it) in an earlier skill.
    fn check_holding(&self, skills: &[Skill], task_at: &FieldPath) -> R<()> {
        let mut held: Vec<usize> = Vec::new();
        for (j, s) in skills.iter().enumerate() {
            let Some(o) = s.object else { continue };
            match s.category {
                Category::Pick => held.push(o),
                Category::Place | Category::Handle => {
                    if !self.ancestors_or_self(o).any(|a| held.contains(&a)) {
                        return Err(self.ctx.err(
                            &task_at.key("skills").index(j).key("object"),
                            format!(
                                "skill `{}` {}s `{}`, which no earlier skill of this task picks",
                                s.name,
                                s.category.name(),
                                self.objects[o].id
                            ),
                        ));
                    }
                    if s.category == Category::Place {
                        held.retain(|&h| h != o);
                    }
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// The object and the containers around it, innermost first.
    fn ancestors_or_self(&self, o: usize) -> impl Iterator<Item = usize> + '_ {
        let mut cur = Some(o);
        std::iter::from_fn(move || {
            let here = cur?;
            cur = self.objects[here].home.map(|c| self.containers[c].object);
            Some(here)
        })
    }

    fn precedence(&self, mut tasks: Vec<Task>) -> R<Vec<Task>> {
        let at = FieldPath::root().key("precedence");
        let n = tasks.len();
        if let Some(m) = &self.doc.precedence {
            if m.len() != n {
                return Err(self.ctx.err(
                    &at,
                    format!("the precedence matrix has {} rows for {n} tasks", m.len()),
                ));
            }
            for (i, row) in m.iter().enumerate() {
                if row.len() != n {
                    return Err(self.ctx.err(
                        &at.index(i),
                        format!("row {} has {} entries for {n} tasks", i + 1, row.len()),
                    ));
                }
                for (j, &x) in row.iter().enumerate() {
                    match (x, i == j) {
                        (0, _) => {}
                        (1, false) => {
                            if !tasks[j].after.contains(&i) {
                                tasks[j].after.push(i);
                                tasks[j].after_mask |= 1 << i;
                            }
                        }
                        (1, true) => {
                            return Err(self
                                .ctx
                                .err(&at.index(i).index(j), "a task cannot precede itself"));
                        }
                        _ => {
                            return Err(self.ctx.err(
                                &at.index(i).index(j),
                                format!("entries are 0 or 1, got {x}"),
                            ));
                        }
                    }
                }
            }
        }
        if let Some(cycle) = precedence_cycle(&tasks) {
            let names: Vec<String> = cycle.iter().map(|t| (t + 1).to_string()).collect();
            return Err(self.ctx.err(
                &FieldPath::root().key("tasks").index(cycle[0]).key("after"),
                format!(
                    "the precedence has a cycle: {} → {}",
                    names.join(" → "),
                    names[0]
                ),
            ));
        }
        Ok(tasks)
    }

    fn allocation(&self, wp: &Workplace) -> R<Option<Allocation>> {
        let Some(map) = &self.doc.allocation else {
            return Ok(None);
        };
        let at = FieldPath::root().key("allocation");
        let mut seqs = vec![Vec::new(); wp.agents.len()];
        for (id, tasks) in map {
            let a = wp
                .agent_index(id)
                .ok_or_else(|| self.ctx.err(&at.name(id), format!("no agent `{id}`")))?;
            for (j, &t) in tasks.iter().enumerate() {
                if t == 0 || t > wp.tasks.len() {
                    return Err(self
                        .ctx
                        .err(&at.name(id).index(j), format!("task {t} does not exist")));
                }
                seqs[a].push(t - 1);
            }
        }
        let alloc = Allocation { sequences: seqs };
        alloc
            .check(wp)
            .map_err(|e| self.ctx.err(&at, e.to_string()))?;
        Ok(Some(alloc))
    }
}

/// A cycle in the precedence relation, as 0-based tasks, if there is one.
fn precedence_cycle(tasks: &[Task]) -> Option<Vec<usize>> {
    let n = tasks.len();
    let mut state = vec![0u8; n];
    let mut stack = Vec::new();
    fn visit(
        u: usize,
        tasks: &[Task],
        state: &mut [u8],
        stack: &mut Vec<usize>,
    ) -> Option<Vec<usize>> {
        state[u] = 1;
        stack.push(u);
        for &p in &tasks[u].after {
            if state[p] == 1 {
                let from = stack.iter().position(|&x| x == p).unwrap_or(0);
                let mut c = stack[from..].to_vec();
                c.reverse();
                return Some(c);
            }
            if state[p] == 0
                && let Some(c) = visit(p, tasks, state, stack)
            {
                return Some(c);
            }
        }
        stack.pop();
        state[u] = 2;
        None
    }
    (0..n).find_map(|u| {
        if state[u] == 0 {
            visit(u, tasks, &mut state, &mut stack)
        } else {
            None
        }
    })
}

/// Containers that some skill picks, places or handles move around, and so does everything
/// inside them: they are no navigation obstacles.
fn mark_movable(wp: &mut Workplace) {
    for t in &wp.tasks {
        for s in &t.skills {
            if let (Some(o), Category::Pick | Category::Place | Category::Handle) =
                (s.object, s.category)
                && let Some(c) = wp.objects[o].container
            {
                wp.containers[c].movable = true;
            }
        }
    }
    for i in 0..wp.containers.len() {
        let mut k = i;
        while let Some(par) = wp.containers[k].parent {
            if wp.containers[par].movable {
                wp.containers[i].movable = true;
                break;
            }
            k = par;
        }
    }
}
