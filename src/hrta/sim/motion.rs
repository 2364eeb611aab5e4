//! Moving an agent one step: a proportional controller toward the next waypoint (top speed,
//! braking distance, feed-forward of a moving goal), potential-field evasion of other agents
//! (a robot yields to a worker, never the other way round) and of obstacles, an acceleration
//! limit, and hard constraints so that bodies never overlap.

use super::state::{Phase, SimState};
use super::{Simulator, yields};
use crate::hrta::geom::{ConvexPolygon, Vec2, unit_or_zero, v2};

impl Simulator<'_> {
    /// Move agent `a` over one step of `dt` seconds.
    pub(super) fn motion(&self, a: usize, st: &mut SimState, dt: f64) {
        let wp = self.wp;
        let spec = &wp.agents[a];
        let phase = st.agents[a].phase;
        let moving = matches!(phase, Phase::Approach | Phase::Returning);
        if moving && st.t - st.agents[a].planned_at >= wp.settings.replan_s - 1e-9 {
            self.refresh_path(a, st);
        }
        let mut v_des = if moving || phase == Phase::Execute {
            self.seek(a, st)
        } else {
            Vec2::zeros()
        };
        let (evade, slow) = self.evade_agents(a, st, v_des);
        v_des += evade;
        v_des += self.evade_obstacles(a, st);
        let vmax = spec.speed_m_s * slow;
        let n = v_des.norm();
        if n > vmax {
            v_des *= vmax / n;
        }
        let g = &st.agents[a];
        let mut dv = v_des - g.vel;
        let dv_max = spec.accel_m_s2 * dt;
        if dv.norm() > dv_max {
            dv *= dv_max / dv.norm();
        }
        let vel = g.vel + dv;
        let old = g.pos;
        let new = self.constrain(a, st, old + vel * dt);
        let g = &mut st.agents[a];
        g.vel = (new - old) / dt;
        g.walked += (new - old).norm();
        g.pos = new;
    }

    /// Desired velocity toward the goal along the planned waypoints.
    fn seek(&self, a: usize, st: &mut SimState) -> Vec2 {
        let wp = self.wp;
        let spec = &wp.agents[a];
        let tol = (2.0 * wp.settings.arrive_m).max(0.1);
        let g = &st.agents[a];
        let pos = g.pos;
        let mut i = g.path_i;
        while i < g.path.len() && (st.world(wp, g.path[i]) - pos).norm() < tol {
            i += 1;
        }
        let goal = st.world(wp, g.goal);
        let target = if i < g.path.len() {
            st.world(wp, g.path[i])
        } else {
            goal
        };
        let mut remaining = (target - pos).norm();
        if i < g.path.len() {
            let mut prev = target;
            for w in &g.path[i + 1..] {
                let p = st.world(wp, *w);
                remaining += (p - prev).norm();
                prev = p;
            }
            remaining += (goal - prev).norm();
        }
        let feed = if i >= g.path.len() {
            st.frame_velocity(wp, g.goal.frame)
        } else {
            Vec2::zeros()
        };
        st.agents[a].path_i = i;
        let speed = spec
            .speed_m_s
            .min(spec.gain * remaining)
            .min((2.0 * spec.accel_m_s2 * remaining).sqrt());
        unit_or_zero(target - pos) * speed + feed
    }

    /// Evasion of the agents this one yields to (the robot for the worker), in the spirit of
    /// speed and separation monitoring: inside the reaction distance it does not close in
    /// (the part of its heading toward the other becomes a sidestep around it), it gives way
    /// at least as fast as the other approaches, and a gentle push keeps its distance.
    /// Returns the velocity correction and a factor (≤ 1) on the top speed.
    fn evade_agents(&self, a: usize, st: &SimState, heading: Vec2) -> (Vec2, f64) {
        let wp = self.wp;
        let me = &wp.agents[a];
        if me.reaction_m <= 0.0 {
            return (Vec2::zeros(), 1.0);
        }
        let pos = st.agents[a].pos;
        let mut push = Vec2::zeros();
        let mut slow = 1.0f64;
        for (j, other) in wp.agents.iter().enumerate() {
            if j == a || !yields(me.kind, other.kind) {
                continue;
            }
            let d = pos - st.agents[j].pos;
            let clear = d.norm() - me.radius_m - other.radius_m;
            if clear >= me.reaction_m {
                continue;
            }
            let mut away = unit_or_zero(d);
            if away == Vec2::zeros() {
                away = v2(0.0, 1.0);
            }
            let depth = ((me.reaction_m - clear) / me.reaction_m).clamp(0.0, 1.0);
            let mut side = v2(-away.y, away.x);
            if side.dot(&heading) < 0.0 {
                side = -side;
            }
            let toward = (-heading.dot(&away)).max(0.0);
            let approach = st.agents[j].vel.dot(&away).max(0.0);
            push += away * (toward + 1.2 * approach + 0.3 * me.speed_m_s * depth) + side * toward;
            slow = slow.min(1.0 - 0.7 * depth);
        }
        (push, slow)
    }

    /// Repulsion from obstacles closer than the clearance.
    fn evade_obstacles(&self, a: usize, st: &SimState) -> Vec2 {
        let wp = self.wp;
        let m = wp.settings.clearance_m;
        if m <= 0.0 {
            return Vec2::zeros();
        }
        let me = &wp.agents[a];
        let pos = st.agents[a].pos;
        let mut push = Vec2::zeros();
        self.for_each_obstacle(st, |shape, shift| {
            if !shape.maybe_within(pos, shift, me.radius_m + m) {
                return;
            }
            let (d, q) = shape.signed_distance(pos, shift);
            let clear = d - me.radius_m;
            if clear < m {
                let away = if d > 1e-12 {
                    unit_or_zero(pos - q)
                } else {
                    unit_or_zero(q - pos)
                };
                push += away * (me.speed_m_s * 0.5 * ((m - clear) / m).min(2.0));
            }
        });
        push
    }

    fn for_each_obstacle(&self, st: &SimState, mut f: impl FnMut(&ConvexPolygon, Vec2)) {
        for s in &self.statics {
            f(s, Vec2::zeros());
        }
        for (c, shift) in self.wp.cars.iter().zip(&st.shifts) {
            f(&c.outline, *shift);
        }
    }

    /// Keep the body out of obstacles and other bodies; stay put when that fails.
    fn constrain(&self, a: usize, st: &SimState, mut p: Vec2) -> Vec2 {
        let wp = self.wp;
        let r = wp.agents[a].radius_m;
        let old = st.agents[a].pos;
        let (lo, hi) = wp.area;
        p = v2(p.x.clamp(lo.x, hi.x), p.y.clamp(lo.y, hi.y));
        self.for_each_obstacle(st, |shape, shift| {
            if !shape.maybe_within(p, shift, r) {
                return;
            }
            let (d, q) = shape.signed_distance(p, shift);
            if d < r {
                let out = if d > 1e-12 {
                    unit_or_zero(p - q)
                } else {
                    unit_or_zero(q - p)
                };
                p = q + out * (r + 1e-9);
            }
        });
        let overlaps = |p: Vec2| {
            wp.agents.iter().enumerate().any(|(j, other)| {
                j != a && (p - st.agents[j].pos).norm() < r + other.radius_m - 1e-12
            })
        };
        if !overlaps(p) {
            return p;
        }
        // Slide around the other body: project onto its contact circle.
        for (j, other) in wp.agents.iter().enumerate() {
            if j == a {
                continue;
            }
            let q = st.agents[j].pos;
            let min = r + other.radius_m;
            if (p - q).norm() < min {
                let dir = unit_or_zero(p - q);
                let dir = if dir == Vec2::zeros() {
                    unit_or_zero(old - q)
                } else {
                    dir
                };
                p = q + dir * (min + 1e-9);
            }
        }
        let in_obstacle = {
            let mut hit = false;
            self.for_each_obstacle(st, |shape, shift| {
                hit |=
                    shape.maybe_within(p, shift, r) && shape.signed_distance(p, shift).0 < r - 1e-6;
            });
            hit
        };
        if overlaps(p) || in_obstacle { old } else { p }
    }
}
