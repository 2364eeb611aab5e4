//! A self-contained HTML page that animates the whole cycle: the layout as inline SVG, the
//! car moving with the line, carried containers, agents with their reaction distance and
//! trails, what each agent is doing, with play/pause, a time slider and a speed choice.

use super::svg::layout;
use super::{SCALE, View, colour, doing_label, end_time, esc};
use crate::hrta::geom::ConvexPolygon;
use crate::hrta::report::Report;
use crate::hrta::workplace::Workplace;
use serde_json::json;
use std::fmt::Write as _;

/// The animated cycle as one HTML document (no external files or scripts).
pub fn html(wp: &Workplace, report: &Report) -> String {
    let v = View::new(wp);
    let mut static_svg = String::new();
    layout(&mut static_svg, wp, &v, end_time(report));
    let data = data(wp, report, &v);
    let dynamic = dynamic_elements(wp, report, &v);
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>body{{font-family:sans-serif;margin:12px}} #status div{{margin:2px 0}} svg{{border:1px solid #ccc;max-width:100%;height:auto}} .ctl{{margin:8px 0}}</style>
</head><body>
<h3>{title}</h3>
<div class="ctl"><button id="play">▶ play</button>
<input id="slider" type="range" min="0" max="{n}" value="0" style="width:60%">
<span id="clock">0.00 s</span>
<select id="speed"><option value="1">1×</option><option value="2">2×</option><option value="5" selected>5×</option><option value="10">10×</option></select></div>
<div id="status"></div>
<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif" font-size="12">
<rect width="100%" height="100%" fill="white"/>
{static_svg}{dynamic}</svg>
<p>Total {total:.2} s, fitness {fit:.3}. Dashed lines: start and end of the cycle; dashed car: where it is at the end.</p>
<script>
const D = {data};
const slider = document.getElementById('slider'), clock = document.getElementById('clock');
const status = document.getElementById('status'), play = document.getElementById('play');
let frame = 0, running = false, last = null, acc = 0;
function show(i) {{
  frame = i; slider.value = i;
  const t = D.t[i]; clock.textContent = t.toFixed(2) + ' s';
  D.cars.forEach((c, k) => document.getElementById('car' + k)
    .setAttribute('transform', `translate(${{c.vx * t}},${{c.vy * t}})`));
  D.containers.forEach((c, k) => document.getElementById('cont' + k)
    .setAttribute('transform', `translate(${{c.x[i]}},${{c.y[i]}})`));
  let html = '';
  D.agents.forEach((a, k) => {{
    document.getElementById('agent' + k).setAttribute('transform', `translate(${{a.x[i]}},${{a.y[i]}})`);
    const pts = [];
    for (let j = 0; j <= i; j++) pts.push(a.x[j].toFixed(1) + ',' + a.y[j].toFixed(1));
    document.getElementById('trail' + k).setAttribute('points', pts.join(' '));
    html += `<div style="color:${{a.colour}}"><b>${{a.id}}</b> (${{a.kind}}): ${{D.labels[a.doing[i]]}}</div>`;
  }});
  status.innerHTML = html;
}}
function tick(ts) {{
  if (!running) return;
  if (last !== null) acc += (ts - last) / 1000 * Number(document.getElementById('speed').value);
  last = ts;
  let i = frame;
  while (i + 1 < D.t.length && D.t[i + 1] - D.t[frame] <= acc) i++;
  if (i !== frame) {{ acc -= D.t[i] - D.t[frame]; show(i); }}
  if (frame + 1 >= D.t.length) {{ running = false; play.textContent = '▶ play'; return; }}
  requestAnimationFrame(tick);
}}
play.onclick = () => {{
  running = !running; play.textContent = running ? '❚❚ pause' : '▶ play';
  if (running) {{ if (frame + 1 >= D.t.length) show(0); last = null; acc = 0; requestAnimationFrame(tick); }}
}};
slider.oninput = () => show(Number(slider.value));
show(0);
</script>
</body></html>
"#,
        title = esc(&report.workplace),
        n = report.trace.samples.len().saturating_sub(1),
        w = v.width(),
        h = v.height(),
        total = report.outcome.total_time_s,
        fit = report.fitness.value,
        data = data,
    );
    s
}

/// The elements the animation moves: cars, carried containers, agents with trails.
fn dynamic_elements(wp: &Workplace, report: &Report, v: &View) -> String {
    let mut dynamic = String::new();
    for (k, car) in wp.cars.iter().enumerate() {
        let p = car.outline.translated(car.origin);
        let _ = writeln!(
            dynamic,
            r##"<polygon id="car{k}" points="{}" fill="#22222255" stroke="#000" stroke-width="2"/>"##,
            v.points(p.points())
        );
    }
    for (i, &c) in report.trace.movable.iter().enumerate() {
        let half = wp.containers[c].half.unwrap_or_default();
        let r = ConvexPolygon::rect(
            Default::default(),
            half.sup(&nalgebra::Vector2::new(0.05, 0.05)),
        );
        let _ = writeln!(
            dynamic,
            r##"<g id="cont{i}"><polygon points="{}" fill="#e0c070" stroke="#806020" transform="translate(0,0)"/></g>"##,
            r.points()
                .iter()
                .map(|p| format!("{:.1},{:.1}", p.x * SCALE, -p.y * SCALE))
                .collect::<Vec<_>>()
                .join(" ")
        );
    }
    for (a, agent) in wp.agents.iter().enumerate() {
        let col = colour(agent.kind, a);
        let _ = writeln!(
            dynamic,
            r#"<polyline id="trail{a}" points="" fill="none" stroke="{col}" stroke-width="2" stroke-opacity="0.6"/><g id="agent{a}"><circle r="{:.1}" fill="{col}" fill-opacity="0.75"/><circle r="{:.1}" fill="none" stroke="{col}" stroke-dasharray="4 3"/><text y="-{:.1}" text-anchor="middle" fill="{col}">{}</text></g>"#,
            agent.radius_m * SCALE,
            (agent.radius_m + agent.reaction_m) * SCALE,
            agent.radius_m * SCALE + 4.0,
            esc(&agent.id)
        );
    }
    dynamic
}

/// The animation data as a JSON literal (picture coordinates).
fn data(wp: &Workplace, report: &Report, v: &View) -> String {
    let samples = &report.trace.samples;
    let mut labels: Vec<String> = Vec::new();
    let mut label_of = |s: String| match labels.iter().position(|l| *l == s) {
        Some(i) => i,
        None => {
            labels.push(s);
            labels.len() - 1
        }
    };
    let agents: Vec<serde_json::Value> = wp
        .agents
        .iter()
        .enumerate()
        .map(|(a, agent)| {
            let doing: Vec<usize> = samples
                .iter()
                .map(|s| label_of(doing_label(wp, s.doing[a])))
                .collect();
            json!({
                "id": agent.id,
                "kind": agent.kind.name(),
                "colour": colour(agent.kind, a),
                "x": samples.iter().map(|s| round1(v.x(s.agents[a].x))).collect::<Vec<_>>(),
                "y": samples.iter().map(|s| round1(v.y(s.agents[a].y))).collect::<Vec<_>>(),
                "doing": doing,
            })
        })
        .collect();
    let containers: Vec<serde_json::Value> = (0..report.trace.movable.len())
        .map(|i| {
            json!({
                "x": samples.iter().map(|s| round1(v.x(s.containers[i].x))).collect::<Vec<_>>(),
                "y": samples.iter().map(|s| round1(v.y(s.containers[i].y))).collect::<Vec<_>>(),
            })
        })
        .collect();
    let vel = wp.line_velocity();
    let cars: Vec<serde_json::Value> = wp
        .cars
        .iter()
        .map(|_| json!({"vx": vel.x * SCALE, "vy": -vel.y * SCALE}))
        .collect();
    json!({
        "t": samples.iter().map(|s| (s.t * 100.0).round() / 100.0).collect::<Vec<_>>(),
        "agents": agents,
        "containers": containers,
        "cars": cars,
        "labels": labels,
    })
    .to_string()
}

fn round1(x: f64) -> f64 {
    (x * 10.0).round() / 10.0
}
