//! A deterministic generator of hard, real-like five-axis finishing programs (NX CLSF text),
//! shaped after the program of issue 15: long passes over a wavy surface at 250 mm/min, the
//! tool axis leaning with the surface and written only where it changes, corners where the
//! axis turns by 5.6 degrees within 0.05 mm (along x), a RAPID approach and retract around every pass,
//! and a few passes whose axis sweeps through the TriMule's singular direction.
//!
//! Placed as the paper's Eq. 34 puts its part ([`PLACEMENT_ROTATION`], [`PLACEMENT_OFFSET`]:
//! `diag(-1, 1, -1)`, 1350 mm along z0), the point (0, 0, 1350) mm of the part is B4, so an
//! axis from the tip toward it makes C, Q and B4 collinear. The tests plan small programs;
//! `cargo run --release -p trimule --example hard_program -- 20000 450 hard.cls` writes the
//! benchmark's (this file is that example's too).

use std::fmt::Write as _;

/// The part's rotation for the generated programs (Eq. 34), row by row.
pub(crate) const PLACEMENT_ROTATION: [[f64; 3]; 3] =
    [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]];
/// The part's offset for the generated programs, mm.
pub(crate) const PLACEMENT_OFFSET: [f64; 3] = [0.0, 0.0, 1350.0];

/// The shape of a generated program.
#[derive(Debug, Clone, Copy)]
pub(crate) struct HardProgram {
    /// Cutting GOTOs in all (the approach and retract points come on top).
    pub(crate) gotos: usize,
    /// Passes, each its own move between RAPIDs.
    pub(crate) moves: usize,
    /// Passes whose axis sweeps through the singular direction, spread evenly.
    pub(crate) crossings: usize,
    /// Axis corners (5.6 degrees within 0.05 mm) per pass.
    pub(crate) corners_per_move: usize,
}

/// The surface `z(x, y)` the passes follow, mm.
fn surface(x: f64, y: f64) -> f64 {
    12.0 * (x / 55.0).sin() * (y / 85.0).cos() + 4.0 * (x / 17.0).cos() * (y / 40.0).sin()
}

fn normalised(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

/// The program's text: every number fixed by `shape`, nothing random.
pub(crate) fn hard_program(shape: &HardProgram) -> String {
    let moves = shape.moves.max(1);
    let per_move = (shape.gotos / moves).max(4);
    // None: no pass crosses.
    let crossing_every = moves.checked_div(shape.crossings).map(|every| every.max(1));
    let mut out = String::new();
    out.push_str("TOOL PATH/GENERATED_FINISH,TOOL,TORUS10\n");
    out.push_str("TLDATA/MILL,10.0000,1.0000,75.0000,0.0000,0.0000\n");
    out.push_str(
        "MSYS/0.0000,0.0000,0.0000,1.0000000,0.0000000,0.0000000,0.0000000,1.0000000,0.0000000\n",
    );
    let _ = writeln!(
        out,
        "$$ {} passes of {per_move} GOTOs, generated for tests and benchmarks",
        moves
    );
    let pass_length = 240.0;
    for r in 0..moves {
        #[allow(clippy::cast_precision_loss)]
        let y = -110.0 + 220.0 * r as f64 / moves.max(2).saturating_sub(1).max(1) as f64;
        let forward = r % 2 == 0;
        let crossing = crossing_every.is_some_and(|every| r % every == every / 2);
        // The arc length of each point along the pass: evenly spread, with a point 0.05 mm
        // after each corner's, where the axis has turned by 5.6 degrees.
        let mut along: Vec<(f64, i32)> = Vec::with_capacity(per_move);
        let corners = shape.corners_per_move.min(per_move / 4);
        let plain = per_move - corners;
        let corner_at: Vec<usize> = (1..=corners).map(|c| c * plain / (corners + 1)).collect();
        let mut tilt_steps = 0;
        for k in 0..plain {
            #[allow(clippy::cast_precision_loss)]
            let t = pass_length * k as f64 / (plain - 1) as f64;
            along.push((t, tilt_steps));
            if corner_at.contains(&k) {
                // The axis turns one way at a corner, and back at the next.
                tilt_steps = 1 - tilt_steps;
                along.push((t + 0.05, tilt_steps));
            }
        }
        let point = |t: f64, steps: i32| {
            let x = if forward { -120.0 + t } else { 120.0 - t };
            let z = surface(x, y);
            let (dzdx, dzdy) = (
                12.0 / 55.0 * (x / 55.0).cos() * (y / 85.0).cos()
                    - 4.0 / 17.0 * (x / 17.0).sin() * (y / 40.0).sin(),
                -12.0 / 85.0 * (x / 55.0).sin() * (y / 85.0).sin()
                    + 4.0 / 40.0 * (x / 17.0).cos() * (y / 40.0).cos(),
            );
            // The surface normal with a 3-degree lead, turned about the pass direction by
            // -2.8 degrees, and by +2.8 after a corner: 5.6 degrees within 0.05 mm.
            let lead = 3f64.to_radians() * if forward { 1.0 } else { -1.0 };
            let normal = normalised([-dzdx + lead.tan(), -dzdy, 1.0]);
            let side = 5.6f64.to_radians() * f64::from(steps) - 2.8f64.to_radians();
            let (sin, cos) = side.sin_cos();
            let mut axis =
                [normal[0], normal[1] * cos - normal[2] * sin, normal[1] * sin + normal[2] * cos];
            if crossing {
                // Blend toward B4 over the middle fifth of the pass, reaching it halfway.
                let weight = (1.0 - (10.0 * (t / pass_length - 0.5)).powi(2)).max(0.0);
                let to_b4 = normalised([-x, -y, 1350.0 - z]);
                axis = normalised(std::array::from_fn(|c| {
                    (1.0 - weight) * axis[c] + weight * to_b4[c]
                }));
            }
            ([x, y, z], axis)
        };
        // 10 mm back along the tool axis: where the rapids approach and leave a pass.
        let lifted = |tip: [f64; 3], axis: [f64; 3]| -> [f64; 3] {
            std::array::from_fn(|c| tip[c] + 10.0 * axis[c])
        };
        let (first, first_axis) = point(along[0].0, along[0].1);
        out.push_str("RAPID\n");
        let above = lifted(first, first_axis);
        let _ = writeln!(
            out,
            "GOTO/{:.4},{:.4},{:.4},{:.7},{:.7},{:.7}",
            above[0], above[1], above[2], first_axis[0], first_axis[1], first_axis[2]
        );
        out.push_str("FEDRAT/MMPM,250.0000\n");
        let mut written: Option<[f64; 3]> = None;
        let mut last = (first, first_axis);
        for (k, &(t, steps)) in along.iter().enumerate() {
            let (tip, axis) = point(t, steps);
            // The axis is written where it changes (every third point, and at the corners),
            // as NX writes a variable-axis pass; a GOTO without it keeps the last one.
            // The two points of a corner carry their axes, 5.6 degrees apart.
            let corner = (k > 0 && steps != along[k - 1].1)
                || along.get(k + 1).is_some_and(|next| next.1 != steps);
            let changes = written.is_none_or(|w| w != axis)
                && (k % 3 == 0 || k + 1 == along.len() || corner || crossing);
            if changes {
                let _ = writeln!(
                    out,
                    "GOTO/{:.4},{:.4},{:.4},{:.7},{:.7},{:.7}",
                    tip[0], tip[1], tip[2], axis[0], axis[1], axis[2]
                );
                written = Some(axis);
            } else {
                let _ = writeln!(out, "GOTO/{:.4},{:.4},{:.4}", tip[0], tip[1], tip[2]);
            }
            last = (tip, written.unwrap_or(axis));
        }
        let above = lifted(last.0, last.1);
        out.push_str("RAPID\n");
        let _ = writeln!(out, "GOTO/{:.4},{:.4},{:.4}", above[0], above[1], above[2]);
    }
    out.push_str("END-OF-PATH\n");
    out
}
