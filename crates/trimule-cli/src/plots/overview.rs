//! The whole program drawn without JavaScript: the path in the 3-D view's first projection,
//! coloured by `eps` (the figure the page keeps when scripts do not run, and prints), and
//! each joint's shares of its range and limits over the plan's cycle.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;

use plotters::style::RGBColor;
use trimule::cam::{MarkKind, ProgramView, Timeline};

use super::chart::{Figure, PALETTE, Panel, Series};
use crate::commands::words::line_span;

/// The 3-D view's first turn about z0 and tilt, rad (`view.js` starts from the same).
const YAW: f64 = -0.7;
const PITCH: f64 = 0.45;
/// `eps` at or beyond this is drawn blue, rad (as in `view.js`).
const EPS_SCALE: f64 = 0.35;
const WIDTH: f64 = 1120.0;
const HEIGHT: f64 = 560.0;

/// Blue (far from trouble) to red (at it), as `view.js` draws.
const STOPS: [[f64; 3]; 5] = [
    [0.0, 114.0, 178.0],
    [0.0, 158.0, 115.0],
    [230.0, 159.0, 0.0],
    [213.0, 94.0, 0.0],
    [200.0, 0.0, 0.0],
];

/// The steps the path's colour ramp is quantised to, so that segments share a path element.
const STEPS: u8 = 32;

/// `t` in [0, 1] as a step of the ramp, 0 to [`STEPS`].
fn step(t: f64) -> u8 {
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let k = (t.clamp(0.0, 1.0) * f64::from(STEPS)).round() as u8;
    k
}

/// The ramp's colour at `t` in [0, 1].
fn ramp(t: f64) -> String {
    let t = t.clamp(0.0, 1.0) * 4.0;
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let k = (t.floor() as usize).min(3);
    let f = t - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let c: Vec<String> = (0..3).map(|i| format!("{:.0}", a[i] + f * (b[i] - a[i]))).collect();
    format!("rgb({})", c.join(","))
}

/// The path as an SVG: rapids dashed, `eps` in colour, points out of reach red, the marks
/// with their lines.
pub(crate) fn path_svg(view: &ProgramView) -> String {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in &view.path {
        for i in 0..3 {
            lo[i] = lo[i].min(p.p[i]);
            hi[i] = hi[i].max(p.p[i]);
        }
    }
    if !lo[0].is_finite() {
        (lo, hi) = ([0.0; 3], [1.0; 3]);
    }
    let centre: Vec<f64> = (0..3).map(|i| 0.5 * (lo[i] + hi[i])).collect();
    let radius = (0..3).map(|i| (hi[i] - lo[i]).powi(2)).sum::<f64>().sqrt().max(2.0) * 0.5;
    let scale = 0.45 * HEIGHT / radius;
    let (cy, sy, cp, sp) = (YAW.cos(), YAW.sin(), PITCH.cos(), PITCH.sin());
    // The library's up on top, as `view.js` draws.
    let z_down = view.up[2] <= 0.0;
    let project = |p: &[f64; 3]| {
        let z = if z_down { p[2] - centre[2] } else { centre[2] - p[2] };
        let (x, y) = (p[0] - centre[0], p[1] - centre[1]);
        let (a, b) = (cy * x + sy * y, -sy * x + cy * y);
        (WIDTH / 2.0 + scale * a, HEIGHT / 2.0 + scale * (z * cp - b * sp))
    };
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {WIDTH} {HEIGHT}\" width=\"{WIDTH}\" height=\"{HEIGHT}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n"
    );
    // One path element per colour and dash, its runs of segments as subpaths: a path whose
    // colour changes at every point would otherwise be thousands of elements. The most
    // singular colours are drawn last, over the others.
    let mut strokes: BTreeMap<(u8, bool), String> = BTreeMap::new();
    let mut last: Option<(u8, bool)> = None;
    for pair in view.path.windows(2) {
        let (a, b) = (project(&pair[0].p), project(&pair[1].p));
        let step = pair[1].eps.map_or(STEPS, |e| step(1.0 - e / EPS_SCALE));
        let key = (step, pair[1].rapid);
        let d = strokes.entry(key).or_default();
        if last != Some(key) {
            let _ = write!(d, "M{:.1} {:.1}", a.0, a.1);
        }
        let _ = write!(d, "L{:.1} {:.1}", b.0, b.1);
        last = Some(key);
    }
    for ((step, dashed), d) in &strokes {
        let dash = if *dashed { " stroke-dasharray=\"5 4\"" } else { "" };
        let _ = writeln!(
            svg,
            "<path fill=\"none\" stroke=\"{}\" stroke-width=\"1.6\" stroke-linejoin=\"round\"{dash} d=\"{d}\"/>",
            ramp(f64::from(*step) / f64::from(STEPS))
        );
    }
    for p in view.path.iter().filter(|p| !p.reachable) {
        let (x, y) = project(&p.p);
        let _ = writeln!(svg, "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"3.5\" fill=\"#d00\"/>");
    }
    // A slowed stretch is a dot: a program can have thousands, whose labels would cover the
    // path (the table of moves that need attention names them, the worst first).
    // One path of small squares, one a pixel.
    let mut dots = BTreeSet::new();
    for m in view.marks.iter().filter(|m| m.kind == MarkKind::Slowed) {
        let Some(at) = m.at else { continue };
        let (x, y) = project(&at);
        #[allow(clippy::cast_possible_truncation)]
        dots.insert((x.round() as i32, y.round() as i32));
    }
    if !dots.is_empty() {
        let d: String = dots.iter().map(|(x, y)| format!("M{} {}h4v4h-4z", x - 2, y - 2)).collect();
        let _ = writeln!(svg, "<path fill=\"#e69f00\" d=\"{d}\"/>");
    }
    for m in view.marks.iter().filter(|m| m.kind != MarkKind::Slowed) {
        let Some(at) = m.at.filter(|_| m.kind != MarkKind::OutOfReach) else { continue };
        let (x, y) = project(&at);
        let lines = line_span(m.first_line, m.last_line);
        let _ = writeln!(
            svg,
            "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"6\" fill=\"none\" stroke=\"#000\"/><text x=\"{:.1}\" y=\"{:.1}\">{}, {lines}</text>",
            x + 8.0,
            y - 8.0,
            mark_words(m.kind)
        );
    }
    svg.push_str("</svg>");
    svg
}

/// A mark's kind in words.
fn mark_words(kind: MarkKind) -> &'static str {
    match kind {
        MarkKind::SingularDomain => "singular domain",
        MarkKind::Corrected => "corrected",
        MarkKind::DomainLeft => "domain left",
        MarkKind::Slowed => "slowed",
        MarkKind::OutOfReach => "out of reach",
    }
}

/// The stretches of `kind` as bars at `y` over their times: each at least a 400th of the
/// cycle wide, so that a short one still shows, and those that meet or nearly meet (closer
/// than that) as one, so that a program slowed in thousands of moves draws a few bars, not
/// thousands of markers.
fn marked_stretches(
    view: &ProgramView,
    kind: MarkKind,
    y: f64,
    duration: f64,
) -> Vec<Vec<(f64, f64)>> {
    let least = duration / 400.0;
    let mut spans: Vec<(f64, f64)> = view
        .marks
        .iter()
        .filter(|m| m.kind == kind)
        .filter_map(|m| m.t)
        .map(|(a, b)| {
            let widen = 0.5 * (least - (b - a)).max(0.0);
            (a - widen, b + widen)
        })
        .collect();
    spans.sort_by(|p, q| p.0.total_cmp(&q.0));
    let mut merged: Vec<(f64, f64)> = Vec::new();
    for (a, b) in spans {
        match merged.last_mut() {
            Some(last) if a <= last.1 + least => last.1 = last.1.max(b),
            _ => merged.push((a, b)),
        }
    }
    merged.into_iter().map(|(a, b)| vec![(a, y), (b, y)]).collect()
}

/// Each joint's position, speed and acceleration as shares of its range and limits over the
/// cycle, each bucket's smallest and largest value drawn, the corrected and slowed stretches
/// marked above.
pub(crate) fn timeline_svg(view: &ProgramView, timeline: &Timeline) -> miette::Result<String> {
    let quantities = [
        ("position", "share of the range (−1, 1 at its ends)"),
        ("speed", "share of the speed limit"),
        ("acceleration", "share of the acceleration limit"),
    ];
    let marked = |kind: MarkKind, y: f64| marked_stretches(view, kind, y, timeline.duration_s);
    let panels = quantities
        .iter()
        .enumerate()
        .map(|(q, (name, unit))| {
            let mut series = Vec::new();
            for (j, joint) in view.joints.iter().enumerate() {
                let c = 3 * j + q;
                let colour = PALETTE[j];
                for side in [false, true] {
                    let points = timeline
                        .buckets
                        .iter()
                        .map(|b| (b.t0, if side { b.hi[c] } else { b.lo[c] }))
                        .collect();
                    series.push(Series::line(joint.label, colour, points));
                }
            }
            let top = if q == 0 { 1.1 } else { 1.15 };
            for (label, colour, kind, y) in [
                ("corrected stretch", RGBColor(123, 44, 191), MarkKind::Corrected, top),
                ("slowed stretch", RGBColor(230, 159, 0), MarkKind::Slowed, top - 0.05),
            ] {
                let pieces = marked(kind, y);
                if !pieces.is_empty() {
                    series.push(Series::pieces(label, colour, pieces));
                }
            }
            Panel::new(format!("{name} of each joint"), "time t, s", *unit, series)
        })
        .collect();
    Figure {
        title: "The whole program over time: each joint's smallest and largest share of its range and limits per time step".into(),
        panels,
        columns: 1,
        panel_size: (1120, 300),
    }
    .render()
}
