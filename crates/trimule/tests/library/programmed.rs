//! The planned motion follows the programmed path (the CL data's lines and arcs): corners,
//! reversals, a sharp turn of the tool axis, a circle as `CIRCLE` records and as dense GOTOs.
//! Each test recomputes the tip path independently: forward kinematics of every control
//! sample and of the joints halfway between samples, mapped to the part frame, against the
//! program's own geometry (its GOTO points, or the circle), with a brute-force distance.

use nalgebra::{Unit, Vector3, Vector4};
use trimule::cam::{ProgramPlan, auto_placement};
use trimule::formats::{ClProgram, ProgramOptions, parse_clsf};
use trimule::path::{FitTolerance, Piece, ProgrammedPath, ToolPath, fit_programmed};
use trimule::robot::{Joints, Robot, WorkpieceFrame, cone_angle};
use trimule::{CamJob, CamSettings, Pose, TriMule};

fn fixture(name: &str) -> Vec<u8> {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/programmed")
        .join(name);
    std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The planned tool along one move: tips in the part frame and CAM axes (tip to spindle).
struct Trace {
    tips: Vec<Vector3<f64>>,
    axes: Vec<Vector3<f64>>,
}

struct Planned {
    program: ClProgram,
    plan: ProgramPlan,
    traces: Vec<Trace>,
    settings: CamSettings,
}

fn plan(name: &str) -> Planned {
    let program = parse_clsf(&fixture(name)).unwrap().program(&ProgramOptions::default()).unwrap();
    let robot = TriMule::default();
    let frame = auto_placement(&robot, &program);
    let settings = CamSettings::default();
    let plan = CamJob::new(&robot, &program, &frame, &settings).plan(false).unwrap();
    let traces =
        plan.moves.iter().map(|m| trace(&robot, &frame, &plan, m.start_t, m.end_t)).collect();
    Planned { program, plan, traces, settings }
}

/// Forward kinematics of the samples of `[start, end]` and of the joints halfway between each
/// two, seeded from the previous one (the first from the home pose).
fn trace(
    robot: &TriMule,
    frame: &WorkpieceFrame,
    plan: &ProgramPlan,
    start: f64,
    end: f64,
) -> Trace {
    let joints: Vec<Joints> = plan
        .samples
        .iter()
        .filter(|(t, _)| *t >= start - 1e-9 && *t <= end + 1e-9)
        .map(|(_, j)| *j)
        .collect();
    let mut at = Vec::with_capacity(2 * joints.len());
    for pair in joints.windows(2) {
        let (a, b) = (pair[0].to_array(), pair[1].to_array());
        at.push(pair[0]);
        at.push(Joints::from_array(std::array::from_fn(|k| 0.5 * (a[k] + b[k]))));
    }
    at.extend(joints.last());
    let mut seed = robot.home();
    let (mut tips, mut axes) = (Vec::new(), Vec::new());
    for j in &at {
        let fk = robot.forward(j, &seed).unwrap();
        seed = fk.passive;
        tips.push(frame.rotation * fk.pose.tip() + frame.offset);
        axes.push(frame.cam_axis(&fk.pose.axis().into_inner()));
    }
    Trace { tips, axes }
}

/// The GOTO points of the program, in order (no points generated on arcs).
fn gotos(program: &ClProgram) -> Vec<(Vector3<f64>, Vector3<f64>)> {
    program.points.iter().filter(|p| !p.generated).map(|p| (p.position, p.axis)).collect()
}

/// Distance from `p` to the polyline, and the slerped CAM axis at the nearest point.
fn to_polyline(p: &Vector3<f64>, points: &[(Vector3<f64>, Vector3<f64>)]) -> (f64, Vector3<f64>) {
    let mut best = (f64::INFINITY, Vector3::z());
    for w in points.windows(2) {
        let ((a, axis_a), (b, axis_b)) = (w[0], w[1]);
        let d = b - a;
        if d.norm() == 0.0 {
            continue;
        }
        let t = ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
        let distance = (a + d * t - p).norm();
        if distance < best.0 {
            let (ua, ub) = (Unit::new_normalize(axis_a), Unit::new_normalize(axis_b));
            best = (distance, ua.slerp(&ub, t).into_inner());
        }
    }
    best
}

fn polyline_length(points: &[(Vector3<f64>, Vector3<f64>)]) -> f64 {
    points.windows(2).map(|w| (w[1].0 - w[0].0).norm()).sum()
}

/// Every traced tip within the tolerance of the polyline, the axes within the axis tolerance of
/// the slerped programmed axes; the planned length the polyline's; the joints within limits.
fn assert_follows_polyline(name: &str) -> Planned {
    let planned = plan(name);
    let points = gotos(&planned.program);
    let (tolerance, axis_tolerance) =
        (planned.settings.chord_tolerance_mm, planned.settings.axis_tolerance_rad);
    let mut worst = (0.0f64, 0.0f64);
    for trace in &planned.traces {
        for (tip, axis) in trace.tips.iter().zip(&trace.axes) {
            let (distance, programmed) = to_polyline(tip, &points);
            let angle = cone_angle(&Unit::new_normalize(*axis), &Unit::new_normalize(programmed));
            worst = (worst.0.max(distance), worst.1.max(angle));
        }
    }
    assert!(worst.0 <= tolerance, "{name}: the tip leaves the programmed path by {} mm", worst.0);
    assert!(worst.1 <= axis_tolerance, "{name}: the axis strays by {} rad", worst.1);
    let length: f64 = planned.plan.moves.iter().map(|m| m.length_mm).sum();
    let programmed = polyline_length(&points);
    assert!(
        (length - programmed).abs() <= 1e-6 * programmed,
        "{name}: length {length} against {programmed}"
    );
    assert_eq!(planned.plan.limits.samples_in_violation, 0, "{name}");
    assert!(planned.plan.within_tolerance(), "{name}");
    planned
}

#[test]
fn a_square_is_cut_along_its_sides() {
    let planned = assert_follows_polyline("square.cls");
    assert_eq!(planned.plan.moves.len(), 4, "one stretch per side");
    assert!(planned.plan.moves.iter().all(|m| (m.length_mm - 50.0).abs() < 1e-9));
    assert!(planned.plan.moves.iter().all(|m| m.fit_deviation.tip_mm < 1e-9), "straight lines");
}

#[test]
fn a_raster_turns_its_90_degree_corners_on_the_lines() {
    let planned = assert_follows_polyline("raster.cls");
    assert_eq!(planned.plan.moves.len(), 9);
}

#[test]
fn a_179_degree_reversal_is_not_cut_across() {
    let planned = assert_follows_polyline("reversal.cls");
    assert_eq!(planned.plan.moves.len(), 3);
}

#[test]
fn an_axis_turning_30_degrees_between_two_points_turns_by_slerp() {
    let planned = assert_follows_polyline("axis_turn.cls");
    // The two points between which the axis turns make a stretch of their own.
    let lines: Vec<(u64, u64)> =
        planned.plan.moves.iter().map(|m| (m.first_line, m.last_line)).collect();
    assert_eq!(lines, vec![(5, 8), (8, 9), (9, 12)]);
}

#[test]
fn a_circle_of_circle_records_is_followed_on_the_arc() {
    let planned = plan("circle_arcs.cls");
    let radius = 20.0;
    let worst = planned
        .traces
        .iter()
        .flat_map(|t| &t.tips)
        .map(|p| ((p.x.hypot(p.y) - radius).powi(2) + p.z.powi(2)).sqrt())
        .fold(0.0, f64::max);
    assert!(worst <= planned.settings.chord_tolerance_mm, "{worst} mm off the circle");
    let length: f64 = planned.plan.moves.iter().map(|m| m.length_mm).sum();
    let circumference = std::f64::consts::TAU * radius;
    assert!((length - circumference).abs() <= 1e-6 * circumference, "{length}");
    assert_eq!(planned.plan.limits.samples_in_violation, 0);
    assert!(planned.plan.within_tolerance());
}

#[test]
fn a_circle_of_dense_gotos_is_followed_on_its_chords() {
    let planned = assert_follows_polyline("circle_gotos.cls");
    assert_eq!(planned.plan.moves.len(), 1, "one-degree turns are no corners");
}

#[test]
fn check_reports_the_programmed_length_and_the_fit_deviation() {
    let bytes = fixture("square.cls");
    let program = parse_clsf(&bytes).unwrap().program(&ProgramOptions::default()).unwrap();
    let robot = TriMule::default();
    let frame = auto_placement(&robot, &program);
    let settings = CamSettings::default();
    let check = CamJob::new(&robot, &program, &frame, &settings).check().unwrap();
    let m = &check.operations[0].moves[0];
    assert!((m.length_mm - 200.0).abs() < 1e-9, "{}", m.length_mm);
    assert!(m.fit_within_tolerance && m.fit_deviation.tip_mm < 1e-9);
    assert_eq!(m.notes.iter().filter(|n| n.contains("a corner of 90.0 degrees")).count(), 3);
}

#[test]
fn intol_and_outtol_set_the_tolerance() {
    let text =
        b"TOOL PATH/T,TOOL,EM\nINTOL/0.0200\nOUTTOL/0.0050\nGOTO/0,0,0\nGOTO/5,0,0\nEND-OF-PATH\n";
    let program = parse_clsf(text).unwrap().program(&ProgramOptions::default()).unwrap();
    assert_eq!(program.operations[0].tolerance, Some(0.005));
    let frame = auto_placement(&TriMule::default(), &program);
    let segments = trimule::cam::path_segments(&program, &frame, &CamSettings::default()).unwrap();
    assert_eq!(segments[0].tolerance.tip_mm, 0.005);
    let bad = parse_clsf(b"INTOL/x\nGOTO/0,0,0\n").unwrap().program(&ProgramOptions::default());
    assert!(bad.unwrap_err().to_string().contains("INTOL"));
}

/// A corner inside one stretch (below the corner angle) is refined until the fit holds.
#[test]
fn the_fit_inserts_points_until_it_holds_the_tolerance() {
    for turn_deg in [2.0f64, 5.0, 10.0, 19.0] {
        let turn = turn_deg.to_radians();
        let p = |x: f64, y: f64| Pose::new(Vector3::new(x, y, 1400.0), Vector3::z());
        let poses = [
            p(0.0, 0.0),
            p(10.0, 0.0),
            p(20.0, 0.0),
            p(20.0 + 10.0 * turn.cos(), 10.0 * turn.sin()),
        ];
        let programmed = ProgrammedPath::polyline(&poses).unwrap();
        let tolerance = FitTolerance { tip_mm: 0.005, axis_rad: 5e-4 };
        let fit = fit_programmed(&programmed, &tolerance).unwrap();
        assert!(fit.within_tolerance, "{turn_deg} deg: {:?}", fit.deviation);
        // An independent check: dense samples of the spline against the two lines.
        let (u0, u1) = fit.path.tip_spline().domain();
        let worst = (0..=20_000)
            .map(|k| {
                let tip = fit.path.tip_at(u0 + (u1 - u0) * f64::from(k) / 20_000.0);
                poses
                    .windows(2)
                    .map(|w| {
                        let (a, b) = (w[0].tip(), w[1].tip());
                        let t = ((tip - a).dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0);
                        (a + (b - a) * t - tip).norm()
                    })
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max);
        assert!(worst <= 0.005 + 1e-9, "{turn_deg} deg: {worst}");
        // The plain interpolant through the four points strays further.
        let plain = ToolPath::interpolate(&poses).unwrap().fit_deviation().unwrap();
        assert!(plain.tip_mm > worst, "{turn_deg} deg");
    }
}

#[test]
fn arc_pieces_measure_length_and_distance_exactly() {
    let (r, c) = (20.0, Vector3::new(1.0, 2.0, 3.0));
    let at =
        |a: f64, h: f64| Pose::new(c + Vector3::new(r * a.cos(), r * a.sin(), h), Vector3::z());
    let normal = Unit::new_normalize(Vector3::z());
    let half = Piece::arc(at(0.0, 0.0), at(std::f64::consts::PI, 0.0), c, normal).unwrap();
    assert!((half.length() - std::f64::consts::PI * r).abs() < 1e-9);
    let (t, d) = half.nearest(&(c + Vector3::new(0.0, 25.0, 0.0)));
    assert!((t - 0.5).abs() < 1e-12 && (d - 5.0).abs() < 1e-12);
    // Beyond its sweep the nearest point is an end.
    let (t, _) = half.nearest(&(c + Vector3::new(5.0, -1.0, 0.0)));
    assert_eq!(t, 0.0);
    // A helix: one turn rising 10 mm, length sqrt((2 pi r)^2 + 10^2).
    let helix = Piece::arc(at(0.0, 0.0), at(0.0, 10.0), c, normal).unwrap();
    let expected = (std::f64::consts::TAU * r).hypot(10.0);
    assert!((helix.length() - expected).abs() < 1e-9 * expected);
    let mid = helix.pose_at(0.5).tip();
    assert!((mid - (c + Vector3::new(-r, 0.0, 5.0))).norm() < 1e-9);
    let (t, d) = helix.nearest(&(mid + Vector3::new(-1.0, 0.0, 0.0)));
    assert!((t - 0.5).abs() < 1e-6 && (d - 1.0).abs() < 1e-6, "{t} {d}");
}

/// The programmed path of a move of `NURBS/` curves is the curves, not the chords they were
/// sampled into: the planned tip by forward kinematics against the curves evaluated densely
/// (20 000 points each, with the formats layer's own evaluation), the planned length against
/// that dense polyline's.
#[test]
fn nurbs_curves_are_followed_on_the_curves() {
    let path =
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/clsf/nurbs.cls");
    let bytes = std::fs::read(&path).unwrap();
    let program = parse_clsf(&bytes).unwrap().program(&ProgramOptions::default()).unwrap();
    let robot = TriMule::default();
    let frame = auto_placement(&robot, &program);
    let settings = CamSettings::default();
    let plan = CamJob::new(&robot, &program, &frame, &settings).plan(false).unwrap();
    let mv = &program.operations[0].moves[0];
    assert_eq!(mv.curves.len(), 2);
    let axis = Vector3::z();
    let mut dense = vec![(Vector3::new(0.0, 0.0, 20.0), axis)];
    dense.push((Vector3::zeros(), axis));
    for curve in &mv.curves {
        let nurbs = curve.nurbs().unwrap();
        let (a, b) = nurbs.domain();
        let n = 20_000;
        dense.extend(
            (1..=n).map(|k| (nurbs.point_at(a + (b - a) * f64::from(k) / f64::from(n)), axis)),
        );
    }
    dense.push((Vector3::new(60.0, 3.0, 0.0), axis));
    let mut worst = 0.0f64;
    for m in &plan.moves {
        let trace = trace(&robot, &frame, &plan, m.start_t, m.end_t);
        for tip in &trace.tips {
            worst = worst.max(to_polyline(tip, &dense).0);
        }
    }
    assert!(worst <= settings.chord_tolerance_mm, "the tip leaves the curves by {worst} mm");
    let length: f64 = plan.moves.iter().map(|m| m.length_mm).sum();
    let programmed = polyline_length(&dense);
    assert!((length - programmed).abs() <= 1e-6 * programmed, "{length} against {programmed}");
    // The chords the curves were sampled into are shorter: the length is the curves'.
    let chords: f64 = program.points[mv.points.clone()]
        .windows(2)
        .map(|w| (w[1].position - w[0].position).norm())
        .sum();
    assert!(chords < programmed - 1e-4, "{chords} against {programmed}");
    assert_eq!(plan.limits.samples_in_violation, 0);
    assert!(plan.within_tolerance());
}

/// The nearest point of a path of curve pieces, found with the control-box bound passing over
/// pieces, is the one a dense scan of every piece finds: a wavy space curve cut into 24
/// rational cubic pieces (weights between 0.5 and 2), queried from points near and far.
#[test]
fn the_nearest_point_of_curve_pieces_is_the_scanned_one() {
    let tip = |s: f64| Vector3::new(40.0 * s, 8.0 * (3.0 * s).sin(), 5.0 * (5.0 * s).cos());
    let pieces: Vec<Piece> = (0..24)
        .map(|k| {
            let (s0, s1) = (f64::from(k) / 24.0 * 6.0, f64::from(k + 1) / 24.0 * 6.0);
            let weights = [1.0, 0.5 + (f64::from(k) * 0.37).fract() * 1.5, 2.0, 1.0];
            let control: [Vector4<f64>; 4] = std::array::from_fn(|i| {
                let p = tip(s0 + (s1 - s0) * i as f64 / 3.0);
                (p * weights[i]).push(weights[i])
            });
            let pose = |p: Vector3<f64>| Pose::new(p, Vector3::z());
            Piece::curve(pose(tip(s0)), pose(tip(s1)), control).unwrap()
        })
        .collect();
    let path = ProgrammedPath::new(pieces.clone()).unwrap();
    let mut worst: f64 = 0.0;
    for q in 0..200u32 {
        let s = f64::from(q) * 0.031;
        let p = tip(s)
            + Vector3::new((s * 7.0).sin(), (s * 11.0).cos(), 0.5) * (f64::from(q % 5) * 3.0);
        let lo = (q % 20) as usize;
        let hi = (lo + 5).min(24);
        let near = path.nearest(&p, lo..hi);
        // Every piece of the range, each sampled at 2000 points.
        let scanned = pieces[lo..hi]
            .iter()
            .flat_map(|piece| {
                (0..=2000).map(move |i| (piece.tip_at(f64::from(i) / 2000.0) - p).norm())
            })
            .fold(f64::INFINITY, f64::min);
        assert!(near.distance <= scanned + 1e-12, "query {q}: {near:?} against {scanned}");
        assert!((lo..hi).contains(&near.piece));
        assert!(((pieces[near.piece].tip_at(near.t) - p).norm() - near.distance).abs() < 1e-12);
        worst = worst.max(scanned - near.distance);
    }
    // The dense scan is at most a sample's spacing worse, never better.
    assert!(worst < 1e-3, "{worst}");
}
