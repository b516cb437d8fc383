//! How far the planned tool tip strays from the programmed path, recomputed from the outside:
//! each file is planned (`CamJob::plan`, the automatic placement, default settings), then the
//! joints of every cutting stretch are interpolated linearly at 1 ms between the control
//! samples, forward kinematics gives the tip, and its distance to the program's own geometry
//! (in the part frame: the straight lines between the stretch's CL points, its `CIRCLE` arcs,
//! its `NURBS` curves evaluated by the formats layer) is taken. Prints one line per file: the largest distance, where, and the plan's own figures.
//!
//! `cargo run --release -p trimule --example programmed_deviation -- FILE...`

use nalgebra::Vector3;
use trimule::cam::{PathSegment, auto_placement, path_segments};
use trimule::formats::{CircleArc, ClProgram, Nurbs, ProgramOptions, parse_clsf, read_cl_csv};
use trimule::robot::{Joints, Robot};
use trimule::{CamJob, CamSettings, TriMule};

/// One piece of programmed geometry in the part frame.
enum Geometry {
    Line(Vector3<f64>, Vector3<f64>),
    /// Centre, unit axis (the tool turns clockwise about it), start, end.
    Arc(Vector3<f64>, Vector3<f64>, Vector3<f64>, Vector3<f64>),
    /// The curve between two parameters, as 32 chords (a stretch between two points sampled
    /// at 0.01 mm: its chords' sag is about 1e-5 mm).
    Curve(Vec<Vector3<f64>>),
}

impl Geometry {
    fn distance(&self, p: &Vector3<f64>) -> f64 {
        match self {
            Self::Line(a, b) => {
                let d = b - a;
                let t = ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
                (a + d * t - p).norm()
            }
            Self::Arc(c, axis, a, b) => {
                // Angles clockwise about the axis from the start; radius and height linear in
                // the angle, as the arc's points are generated.
                let radial = |q: &Vector3<f64>| {
                    let v = q - c;
                    (v - axis * v.dot(axis), v.dot(axis))
                };
                let ((ra, ha), (rb, hb), (rp, hp)) = (radial(a), radial(b), radial(p));
                let e_u = ra.normalize();
                let e_v = -axis.cross(&e_u); // clockwise
                let angle = |v: &Vector3<f64>| {
                    v.dot(&e_v).atan2(v.dot(&e_u)).rem_euclid(std::f64::consts::TAU)
                };
                let mut sweep = angle(&rb);
                if sweep * rb.norm() < 1e-9 {
                    sweep = std::f64::consts::TAU;
                }
                let point = |t: f64| {
                    let r = ra.norm() + (rb.norm() - ra.norm()) * t;
                    let (s, co) = (sweep * t).sin_cos();
                    c + axis * (ha + (hb - ha) * t) + (e_u * co + e_v * s) * r
                };
                let phi = angle(&rp);
                let _ = hp;
                let t = if phi <= sweep {
                    phi / sweep
                } else if phi - sweep < std::f64::consts::TAU - phi {
                    1.0
                } else {
                    0.0
                };
                // A few bisection-free refinements around t for a helix or rounding.
                let mut best = (point(t) - p).norm();
                for k in -20..=20 {
                    let tt = (t + f64::from(k) * 1e-4).clamp(0.0, 1.0);
                    best = best.min((point(tt) - p).norm());
                }
                best.min((a - p).norm()).min((b - p).norm())
            }
            Self::Curve(points) => points
                .windows(2)
                .map(|w| Self::Line(w[0], w[1]).distance(p))
                .fold(f64::INFINITY, f64::min),
        }
    }
}

/// The stretch's geometry from the program: a `CIRCLE` arc between two of its points, a
/// `NURBS` curve between the parameters of two of its points, else a line.
fn geometry(program: &ClProgram, segment: &PathSegment) -> Vec<Geometry> {
    let mv = &program.operations[segment.operation].moves[segment.move_index];
    let arcs: Vec<&CircleArc> = mv.arcs.iter().collect();
    let curves: Vec<(usize, Vec<f64>, Nurbs)> =
        mv.curves.iter().map(|c| (c.after, c.params.clone(), c.nurbs().unwrap())).collect();
    segment
        .points
        .windows(2)
        .map(|w| {
            let (a, b) = (program.points[w[0]].position, program.points[w[1]].position);
            let curve = curves.iter().find(|(after, params, _)| {
                *after <= w[0] && w[1] == w[0] + 1 && w[1] < after + params.len()
            });
            if let Some(arc) = arcs.iter().find(|arc| arc.from <= w[0] && w[1] <= arc.to) {
                Geometry::Arc(arc.center, arc.axis, a, b)
            } else if let Some((after, params, nurbs)) = curve {
                let (t0, t1) = (params[w[0] - after], params[w[1] - after]);
                // The parameters are the points': the mapping is checked, not trusted.
                assert!(
                    (nurbs.point_at(t0) - a).norm() < 1e-6
                        && (nurbs.point_at(t1) - b).norm() < 1e-6
                );
                Geometry::Curve(
                    (0..=32)
                        .map(|k| nurbs.point_at(t0 + (t1 - t0) * f64::from(k) / 32.0))
                        .collect(),
                )
            } else {
                Geometry::Line(a, b)
            }
        })
        .collect()
}

fn main() {
    let robot = TriMule::default();
    let settings = CamSettings::default();
    for name in std::env::args().skip(1) {
        let bytes = std::fs::read(&name).unwrap_or_else(|e| panic!("{name}: {e}"));
        let program = if name.ends_with(".csv") {
            read_cl_csv(&bytes).unwrap()
        } else {
            parse_clsf(&bytes).unwrap().program(&ProgramOptions::default()).unwrap()
        };
        let frame = auto_placement(&robot, &program);
        let start = std::time::Instant::now();
        let plan = CamJob::new(&robot, &program, &frame, &settings).plan(false).unwrap();
        let planning = start.elapsed().as_secs_f64();
        let stretches: Vec<PathSegment> = path_segments(&program, &frame, &settings)
            .unwrap()
            .into_iter()
            .filter(|s| s.points.len() > 1)
            .collect();
        assert_eq!(stretches.len(), plan.moves.len());
        let (mut worst, mut at_line, mut instants) = (0.0f64, 0, 0usize);
        for (m, segment) in plan.moves.iter().zip(&stretches) {
            let pieces = geometry(&program, segment);
            let joints: Vec<Joints> = plan
                .samples
                .iter()
                .filter(|(t, _)| *t >= m.start_t - 1e-9 && *t <= m.end_t + 1e-9)
                .map(|(_, j)| *j)
                .collect();
            let mut seed = robot.home();
            let mut last_piece = 0usize;
            let steps = 10; // 1 ms in a 10 ms period
            for (k, pair) in joints.windows(2).enumerate() {
                let (a, b) = (pair[0].to_array(), pair[1].to_array());
                for step in 0..=steps {
                    if step == steps && k + 2 < joints.len() {
                        continue; // the next pair starts there
                    }
                    let alpha = f64::from(step) / f64::from(steps);
                    let q =
                        Joints::from_array(std::array::from_fn(|j| a[j] + alpha * (b[j] - a[j])));
                    let fk = robot.forward(&q, &seed).unwrap();
                    seed = fk.passive;
                    let tip = frame.rotation * fk.pose.tip() + frame.offset;
                    instants += 1;
                    // The pieces near the last nearest one; all of them when that is not close.
                    let near = |range: std::ops::Range<usize>| {
                        range
                            .map(|i| (pieces[i].distance(&tip), i))
                            .fold((f64::INFINITY, 0), |x, y| if y.0 < x.0 { y } else { x })
                    };
                    let lo = last_piece.saturating_sub(8);
                    let mut best = near(lo..(last_piece + 9).min(pieces.len()));
                    if best.0 > 0.5 * m.tolerance.tip_mm {
                        best = near(0..pieces.len());
                    }
                    last_piece = best.1;
                    if best.0 > worst {
                        worst = best.0;
                        at_line = program.points[segment.points[best.1]].line;
                    }
                }
            }
        }
        let own = plan.moves.iter().map(|m| m.max_deviation_mm).fold(0.0, f64::max);
        let fit = plan.moves.iter().map(|m| m.fit_deviation.tip_mm).fold(0.0, f64::max);
        let slowest = plan.moves.iter().map(|m| m.feed_scale).fold(1.0, f64::min);
        println!(
            "{name}: {} stretches, {instants} instants at 1 ms: largest distance {worst:.5} mm (near line {at_line}); plan's own {own:.5} mm, fit {fit:.5} mm, slowest feed scale {slowest:.3}, within tolerance: {}, planned in {planning:.1} s",
            plan.moves.len(),
            plan.within_tolerance()
        );
    }
}
