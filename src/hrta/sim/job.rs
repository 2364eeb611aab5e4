//! Job execution logic (paper 2's Fig. 2): which task and skill is active, where the skill
//! must be done (Table 2 destinations, resolved against where objects are now), whether the
//! agent has arrived, progress, and attaching or detaching objects when a skill completes.

use super::Simulator;
use super::record::{PlannedPath, Recorder, SkillRow};
use super::state::{Loc, Phase, SimState};
use crate::hrta::allocation::Allocation;
use crate::hrta::destination::{Category, Destination, ObjectKind};
use crate::hrta::geom::{Vec2, unit_or_zero, v2};
use crate::hrta::nav::{Frame, Waypoint};
use crate::hrta::workplace::AgentKind;

/// What the destination of a skill is right now.
enum Resolved {
    /// Go here.
    Go(Waypoint),
    /// The object is with another agent.
    Blocked,
}

impl Simulator<'_> {
    /// Run agent `a`'s job logic at the current time: as many instant transitions as apply.
    pub(super) fn job<R: Recorder>(
        &self,
        a: usize,
        alloc: &Allocation,
        st: &mut SimState,
        rec: &mut R,
    ) {
        let wp = self.wp;
        let seq = &alloc.sequences[a];
        for _ in 0..16 {
            let g = &st.agents[a];
            let (phase, seq_pos, task, skill, progress) =
                (g.phase, g.seq_pos, g.task, g.skill, g.progress);
            match phase {
                Phase::NextTask => {
                    if seq_pos >= seq.len() {
                        let home = wp.agents[a].start;
                        self.set_goal(
                            a,
                            st,
                            rec,
                            Waypoint {
                                frame: Frame::World,
                                local: home,
                            },
                        );
                        st.agents[a].phase = Phase::Returning;
                        continue;
                    }
                    let task = seq[seq_pos];
                    let ag = &mut st.agents[a];
                    ag.task = task;
                    ag.skill = 0;
                    ag.phase = Phase::WaitPrecedence;
                }
                Phase::WaitPrecedence => {
                    let need = wp.tasks[task].after_mask;
                    if need & !st.tasks_done != 0 {
                        return;
                    }
                    st.agents[a].phase = Phase::StartSkill;
                }
                Phase::StartSkill | Phase::WaitResource => match self.resolve(a, st) {
                    Resolved::Blocked => {
                        st.agents[a].phase = Phase::WaitResource;
                        return;
                    }
                    Resolved::Go(goal) => {
                        self.set_goal(a, st, rec, goal);
                        st.agents[a].phase = Phase::Approach;
                    }
                },
                Phase::Approach => {
                    if !self.arrived(a, st) {
                        if self.goal_left_area(a, st) {
                            st.agents[a].phase = Phase::Stranded;
                        }
                        return;
                    }
                    let ag = &mut st.agents[a];
                    ag.phase = Phase::Execute;
                    ag.progress = 0.0;
                    ag.path.clear();
                    ag.path_i = 0;
                }
                Phase::Execute => {
                    let skill = &wp.tasks[task].skills[skill];
                    if progress + 1e-9 < skill.time_for(wp.agents[a].kind) {
                        return;
                    }
                    self.complete_skill(a, st, rec);
                }
                Phase::Returning => {
                    if !self.arrived(a, st) {
                        return;
                    }
                    let t = st.t;
                    let ag = &mut st.agents[a];
                    ag.phase = Phase::Done;
                    ag.done_at = Some(t);
                    ag.path.clear();
                    if R::ACTIVE {
                        let row = self.row(a, st, wp.tasks.len() + 1, 1, "Initial position");
                        rec.skill_done(row);
                    }
                    return;
                }
                Phase::Done | Phase::Stranded => return,
            }
        }
    }

    /// True when the goal is outside the area and moving further out with a car.
    fn goal_left_area(&self, a: usize, st: &SimState) -> bool {
        let wp = self.wp;
        let goal = st.agents[a].goal;
        let p = st.world(wp, goal);
        let (lo, hi) = wp.area;
        let outside = p.x < lo.x || p.y < lo.y || p.x > hi.x || p.y > hi.y;
        outside
            && st
                .frame_velocity(wp, goal.frame)
                .dot(&(p - (lo + hi) / 2.0))
                > 0.0
    }

    fn arrived(&self, a: usize, st: &SimState) -> bool {
        let g = &st.agents[a];
        (g.pos - st.world(self.wp, g.goal)).norm() <= self.wp.settings.arrive_m
    }

    /// A timeline row for agent `a` ending now, and advance its increments.
    fn row(&self, a: usize, st: &mut SimState, task: usize, skill: usize, name: &str) -> SkillRow {
        let t = st.t;
        let g = &mut st.agents[a];
        let (t0, d0, w0) = g.last_row;
        g.last_row = (t, g.walked, g.waiting);
        SkillRow {
            agent: a,
            task,
            skill,
            name: name.to_string(),
            incr_s: t - t0,
            total_s: t,
            incr_m: g.walked - d0,
            total_m: g.walked,
            wait_s: g.waiting - w0,
        }
    }

    fn complete_skill<R: Recorder>(&self, a: usize, st: &mut SimState, rec: &mut R) {
        let wp = self.wp;
        let (task, si) = (st.agents[a].task, st.agents[a].skill);
        let skill = &wp.tasks[task].skills[si];
        if let Some(o) = skill.object {
            self.attach_detach(a, st, skill.category, o, wp.tasks[task].mount);
        }
        let in_cycle = st.t <= wp.cycle_time_s + 1e-9;
        let worker = wp.agents[a].kind == AgentKind::Worker;
        let g = &mut st.agents[a];
        g.skills_done += 1;
        g.skills_in_cycle += usize::from(in_cycle);
        if worker {
            g.ergo += skill.ergo;
        }
        if R::ACTIVE {
            let row = self.row(a, st, task + 1, si + 1, &skill.name);
            rec.skill_done(row);
        }
        let g = &mut st.agents[a];
        g.skill += 1;
        if g.skill == wp.tasks[task].skills.len() {
            g.tasks_done += 1;
            g.seq_pos += 1;
            g.task = usize::MAX;
            g.phase = Phase::NextTask;
            st.tasks_done |= 1u64 << task;
        } else {
            g.phase = Phase::StartSkill;
        }
    }

    fn attach_detach(&self, a: usize, st: &mut SimState, cat: Category, o: usize, mount: usize) {
        let wp = self.wp;
        let obj = &wp.objects[o];
        let n = wp.objects.len();
        match (cat, obj.kind) {
            (Category::Pick, ObjectKind::Tool) => st.tools[o] = Loc::Held(a as u16, Vec2::zeros()),
            (Category::Place, ObjectKind::Tool) => st.tools[o] = Loc::Home,
            (Category::Pick, ObjectKind::Part) => st.parts[a * n + o] += 1,
            (Category::Place, ObjectKind::Part) => {
                st.parts[a * n + o] = st.parts[a * n + o].saturating_sub(1);
            }
            (Category::Pick, ObjectKind::Container) => {
                let c = obj.container.unwrap_or(0);
                let off = match wp.containers[c].half {
                    Some(_) => st.container_center(wp, c) - st.agents[a].pos,
                    None => Vec2::zeros(),
                };
                st.containers[c] = Loc::Held(a as u16, off);
            }
            (Category::Place, ObjectKind::Container) => {
                st.containers[obj.container.unwrap_or(0)] = Loc::Home;
            }
            (Category::Handle, ObjectKind::Container) => {
                let c = obj.container.unwrap_or(0);
                if matches!(st.containers[c], Loc::Held(x, _) if x as usize == a) {
                    // A handled container is coupled to the car, like a trolley docked to
                    // the line: it travels with it from now on.
                    let k = wp.mounts[mount].car;
                    let off = st.container_center(wp, c) - st.shifts[k];
                    st.containers[c] = Loc::Car(k as u16, off);
                }
            }
            _ => {}
        }
    }

    /// Set a new destination and plan the path to it.
    fn set_goal<R: Recorder>(&self, a: usize, st: &mut SimState, rec: &mut R, goal: Waypoint) {
        st.agents[a].goal = goal;
        self.replan(a, st);
        if R::ACTIVE {
            let g = &st.agents[a];
            let pts: Vec<Vec2> = g.path.iter().map(|w| st.world(self.wp, *w)).collect();
            rec.planned(PlannedPath {
                agent: a,
                t: st.t,
                from: g.pos,
                waypoints: pts,
                goal: st.world(self.wp, g.goal),
            });
        }
    }

    /// Re-plan while walking: keep the current path if it is still free (cars move), unless
    /// the straight line has become free; plan anew only when the path is blocked.
    pub(super) fn refresh_path(&self, a: usize, st: &mut SimState) {
        let wp = self.wp;
        let g = &st.agents[a];
        let nav = &self.navs[a];
        let goal = st.world(wp, g.goal);
        let mut from = g.pos;
        let mut free = true;
        let ignore = nav.containing(from, &st.shifts) | nav.containing(goal, &st.shifts);
        for w in &g.path[g.path_i..] {
            let p = st.world(wp, *w);
            free &= !nav.blocked(from, p, &st.shifts, ignore);
            from = p;
        }
        free &= !nav.blocked(from, goal, &st.shifts, ignore);
        if free && g.path_i < g.path.len() && nav.blocked(g.pos, goal, &st.shifts, ignore) {
            st.agents[a].planned_at = st.t;
            return;
        }
        if free && g.path_i >= g.path.len() {
            st.agents[a].planned_at = st.t;
            return;
        }
        self.replan(a, st);
    }

    /// Plan (again) from where agent `a` is to its goal.
    pub(super) fn replan(&self, a: usize, st: &mut SimState) {
        let goal = st.world(self.wp, st.agents[a].goal);
        let start = st.agents[a].pos;
        let SimState {
            agents,
            shifts,
            nav,
            t,
            ..
        } = st;
        let g = &mut agents[a];
        self.navs[a].plan(start, goal, shifts, nav, &mut g.path);
        g.path_i = 0;
        g.planned_at = *t;
    }

    /// The destination of agent `a`'s current skill (paper 2's Table 2, resolved now).
    fn resolve(&self, a: usize, st: &SimState) -> Resolved {
        let wp = self.wp;
        let g = &st.agents[a];
        let task = &wp.tasks[g.task];
        let skill = &task.skills[g.skill];
        let here = Resolved::Go(Waypoint {
            frame: Frame::World,
            local: g.pos,
        });
        match skill.destination {
            Destination::Here => here,
            Destination::Mount => Resolved::Go(self.mount_goal(a, st, task.mount)),
            Destination::HolderOf | Destination::HomeOf => {
                let o = skill.object.unwrap_or(0);
                let obj = &wp.objects[o];
                if skill.destination == Destination::HolderOf && obj.kind == ObjectKind::Tool {
                    match st.tools[o] {
                        Loc::Held(x, _) if x as usize == a => return here,
                        Loc::Held(..) => return Resolved::Blocked,
                        _ => {}
                    }
                }
                match obj.home {
                    Some(c) => self.container_goal(a, st, c),
                    None => here,
                }
            }
            Destination::Container => {
                let c = wp.objects[skill.object.unwrap_or(0)].container.unwrap_or(0);
                self.container_goal(a, st, c)
            }
            Destination::ContainerHome => {
                let c = wp.objects[skill.object.unwrap_or(0)].container.unwrap_or(0);
                let k = &wp.containers[c];
                // Back into the container it came from, or to its initial place.
                if let Some(parent) = k.parent {
                    return self.container_goal(a, st, parent);
                }
                let goal = match k.access {
                    Some(acc) => self.push_out(a, st, k.center + acc),
                    None => self.reach_goal(a, st, k.center, k.half.unwrap_or(Vec2::zeros())),
                };
                Resolved::Go(Waypoint {
                    frame: Frame::World,
                    local: goal,
                })
            }
        }
    }

    /// Within reach of container `c`, in the container's frame (it may move).
    fn container_goal(&self, a: usize, st: &SimState, c: usize) -> Resolved {
        let wp = self.wp;
        match st.container_carrier(wp, c) {
            Some(x) if x == a => {
                return Resolved::Go(Waypoint {
                    frame: Frame::World,
                    local: st.agents[a].pos,
                });
            }
            Some(_) => return Resolved::Blocked,
            None => {}
        }
        // The innermost container with an outline (or that has moved on its own).
        let mut k = c;
        while wp.containers[k].half.is_none() && st.containers[k] == Loc::Home {
            match wp.containers[k].parent {
                Some(p) => k = p,
                None => break,
            }
        }
        let center = st.container_center(wp, k);
        let local = match wp.containers[k].access {
            Some(acc) => self.push_out(a, st, center + acc) - center,
            None => {
                let half = wp.containers[k].half.unwrap_or(Vec2::zeros());
                self.reach_goal(a, st, center, half) - center
            }
        };
        Resolved::Go(Waypoint {
            frame: Frame::Container(k as u16),
            local,
        })
    }

    /// The nearest free standing point from which agent `a` reaches the rectangle.
    fn reach_goal(&self, a: usize, st: &SimState, center: Vec2, half: Vec2) -> Vec2 {
        let wp = self.wp;
        let p = st.agents[a].pos;
        let q = v2(
            p.x.clamp(center.x - half.x, center.x + half.x),
            p.y.clamp(center.y - half.y, center.y + half.y),
        );
        let reach = wp.agents[a].reach_m - 2.0 * wp.settings.arrive_m;
        if (p - q).norm() <= reach {
            return p;
        }
        let mut dir = unit_or_zero(p - q);
        if dir == Vec2::zeros() {
            dir = v2(0.0, -1.0);
        }
        self.push_out(a, st, q + dir * reach)
    }

    /// The standing point for a mounting location, in the car's frame.
    fn mount_goal(&self, a: usize, st: &SimState, m: usize) -> Waypoint {
        let wp = self.wp;
        let mount = &wp.mounts[m];
        let k = mount.car;
        let shift = st.shifts[k];
        if let Some(stand) = mount.stand {
            // A bigger body stands a little further out than the one the point was set for.
            return Waypoint {
                frame: Frame::Car(k as u16),
                local: self.push_out(a, st, shift + stand) - shift,
            };
        }
        let at = shift + mount.at;
        let p = st.agents[a].pos;
        let reach = wp.agents[a].reach_m - 2.0 * wp.settings.arrive_m;
        let grown = &self.navs[a].grown_cars()[k];
        let mut dir = unit_or_zero(p - at);
        if dir == Vec2::zeros() {
            dir = v2(0.0, -1.0);
        }
        let exit = grown.exit_distance(at, dir, shift);
        let goal = if (p - at).norm() <= reach && !grown.contains_strict(p, shift, 1e-9) {
            p
        } else {
            at + dir * reach.max(exit + 1e-3)
        };
        Waypoint {
            frame: Frame::Car(k as u16),
            local: self.push_out(a, st, goal) - shift,
        }
    }

    /// Move a standing point out of any grown fixed obstacle or car it falls into.
    fn push_out(&self, a: usize, st: &SimState, mut p: Vec2) -> Vec2 {
        let nav = &self.navs[a];
        for _ in 0..3 {
            let mut moved = false;
            let zero = Vec2::zeros();
            let shapes = nav
                .grown_statics()
                .iter()
                .map(|s| (s, zero))
                .chain(nav.grown_cars().iter().zip(st.shifts.iter().copied()));
            for (shape, shift) in shapes {
                if shape.contains_strict(p, shift, 1e-9) {
                    let (_, q) = shape.signed_distance(p, shift);
                    p = q + unit_or_zero(q - p) * 1e-3;
                    moved = true;
                }
            }
            if !moved {
                break;
            }
        }
        p
    }
}
