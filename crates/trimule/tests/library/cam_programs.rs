//! Real CAM programs read as their CAM system meant them: feeds per point in NX, Creo and
//! SolidWorks CAM styles (the project's own fixtures), the planned motion within the feed in
//! force everywhere (recomputed from the joints by forward kinematics), NURBS curves against
//! the spline layer's independent evaluation and on the NX reference file, placement clear of
//! the singular axis, and the shared reference files through check, fix and a re-check.

use nalgebra::{Rotation3, Vector3};
use trimule::cam::{
    PLACEMENT_MARGIN_RAD, ProgramPlan, auto_placement, auto_placement_detail, path_segments,
};
use trimule::formats::{
    ClProgram, Feed, Nurbs, ProgramOptions, parse_clsf, placement_comment, read_cl_csv,
};
use trimule::robot::{Joints, Robot, WorkpieceFrame, cone_angle};
use trimule::spline::BSpline;
use trimule::{CamJob, CamSettings, TriMule};

use crate::{fixture, shared_data_dir};

fn program(bytes: &[u8]) -> ClProgram {
    parse_clsf(bytes).unwrap().program(&ProgramOptions::default()).unwrap()
}

/// The feed (mm/min) of the point of each GOTO line, in file order.
fn feeds_by_line(p: &ClProgram) -> Vec<(u64, Option<f64>)> {
    p.points
        .iter()
        .filter(|q| !q.generated)
        .map(|q| {
            let f = match q.feed {
                Some(Feed::PerMinute(f)) => Some(f),
                _ => None,
            };
            (q.line, f)
        })
        .collect()
}

/// Checks, by forward kinematics of the planned joints, that the tool tip never moves faster
/// than the feed in force where it is: over each control period the chord the tip covers,
/// divided by the period, against the highest programmed feed over the arc length the
/// period spans (its ends found by summing chords, within 0.05 mm). Returns how many
/// periods were checked.
fn assert_within_programmed_feed(robot: &TriMule, plan: &ProgramPlan, period: f64) -> usize {
    let mut checked = 0;
    for m in &plan.moves {
        let samples: Vec<&(f64, Joints)> = plan
            .samples
            .iter()
            .filter(|(t, _)| *t >= m.start_t - 1e-9 && *t <= m.end_t + 1e-9)
            .collect();
        let mut seed = robot.home();
        let mut tips = Vec::with_capacity(samples.len());
        for (_, j) in &samples {
            let solution = robot.forward(j, &seed).unwrap();
            seed = solution.passive;
            tips.push(solution.pose.tip());
        }
        let mut s = 0.0;
        for w in tips.windows(2) {
            let chord = (w[1] - w[0]).norm();
            let allowed = [s - 0.05, s, s + chord, s + chord + 0.05]
                .iter()
                .map(|&x| m.feeds.at(x.max(0.0)))
                .chain((0..=10).map(|k| m.feeds.at(s + chord * f64::from(k) / 10.0)))
                .fold(0.0, f64::max);
            assert!(
                chord / period <= allowed * (1.0 + 1e-6) + 1e-9,
                "lines {}-{} at {s:.3} mm: {:.4} mm/s over the programmed {allowed:.4}",
                m.first_line,
                m.last_line,
                chord / period
            );
            s += chord;
            checked += 1;
        }
    }
    checked
}

#[test]
fn nx_feed_changes_inside_a_move_apply_from_the_next_goto() {
    let p = program(&fixture("feeds_nx.cls"));
    assert_eq!(
        feeds_by_line(&p),
        [
            (6, None),
            (8, None),
            (10, Some(125.0)),
            (12, Some(6000.0)),
            (13, Some(6000.0)),
            (14, Some(6000.0)),
            (16, Some(3000.0)),
            (17, Some(3000.0)),
            (19, Some(3000.0))
        ]
    );
    let robot = TriMule::default();
    let frame = auto_placement(&robot, &p);
    let segments = path_segments(&p, &frame, &CamSettings::default()).unwrap();
    // The cutting move starts at the RAPID's end point (line 8): its first span is the
    // plunge at the FEDRAT that stands before its second point, not the default.
    // The move is split at its corners (lines 10, 14 and 16); the feeds per point survive the
    // split: the stretches' spans, in order, are the move's.
    let cut = segments.iter().find(|s| s.first_line == 8).unwrap();
    let stretches: Vec<_> = segments
        .iter()
        .filter(|s| (s.operation, s.move_index) == (cut.operation, cut.move_index))
        .collect();
    assert_eq!(stretches.len(), 4);
    let spans: Vec<f64> = stretches.iter().flat_map(|s| s.feeds(&p, 20.0).spans).collect();
    assert_eq!(spans, [125.0 / 60.0, 100.0, 100.0, 100.0, 50.0, 50.0]);
    assert!(stretches.iter().all(|s| s.feeds(&p, 20.0).defaulted_lines.is_empty()));

    let settings = CamSettings::default();
    let plan = CamJob::new(&robot, &p, &frame, &settings).plan(false).unwrap();
    let planned: Vec<_> = plan
        .moves
        .iter()
        .filter(|m| (m.operation, m.move_index) == (cut.operation, cut.move_index))
        .collect();
    let highest: Vec<f64> = planned.iter().map(|m| m.feeds.highest()).collect();
    assert_eq!(highest, [125.0 / 60.0, 100.0, 50.0, 50.0]);
    assert!(planned.iter().all(|m| m.feeds.lowest() == m.feeds.highest()));
    assert!(planned.iter().all(|m| m.default_feed_lines.is_empty()));
    // The plunge (3 mm at 125 mm/min) alone takes 1.44 s.
    assert!(planned[0].end_t - planned[0].start_t > 3.0 / (125.0 / 60.0));
    assert!(assert_within_programmed_feed(&robot, &plan, settings.periods.control) > 100);
}

#[test]
fn creo_spacing_and_value_first_fedrat_are_read() {
    let p = program(&fixture("feeds_creo.ncl"));
    assert_eq!(
        feeds_by_line(&p),
        [(7, None), (9, Some(400.0)), (11, Some(900.0)), (12, Some(900.0)), (14, Some(900.0))]
    );
    let robot = TriMule::default();
    let frame = auto_placement(&robot, &p);
    let segments = path_segments(&p, &frame, &CamSettings::default()).unwrap();
    // The plunge and the cut, split at the corner of line 9, keep their feeds.
    let move0: Vec<f64> = segments
        .iter()
        .filter(|s| (s.operation, s.move_index) == (0, 0))
        .flat_map(|s| s.feeds(&p, 20.0).spans)
        .collect();
    assert_eq!(move0, [400.0 / 60.0, 15.0, 15.0]);
    let settings = CamSettings::default();
    let plan = CamJob::new(&robot, &p, &frame, &settings).plan(false).unwrap();
    assert_eq!(plan.moves[0].feeds.lowest(), 400.0 / 60.0);
    assert!(assert_within_programmed_feed(&robot, &plan, settings.periods.control) > 50);
}

#[test]
fn solidworks_circle_with_six_numbers_takes_its_radius_from_the_start() {
    let p = program(&fixture("circle6_solidworks.cls"));
    let arc: Vec<_> = p.points.iter().filter(|q| q.generated).collect();
    // A quarter circle of radius 25 at 0.01 mm: half-angle acos(1 - 0.01 / 25) per chord.
    let chords = (std::f64::consts::FRAC_PI_2 / (2.0 * (1.0 - 0.01 / 25.0f64).acos())).ceil();
    assert_eq!(arc.len() as f64, chords - 1.0);
    for q in &arc {
        assert!((q.position.xy().norm() - 25.0).abs() < 1e-9);
        // Clockwise about +z from (25, 0) to (0, -25): the fourth quadrant.
        assert!(q.position.x > 0.0 && q.position.y < 0.0);
        assert_eq!(q.feed, Some(Feed::PerMinute(900.0)));
    }
    let robot = TriMule::default();
    let frame = auto_placement(&robot, &p);
    let feeds = path_segments(&p, &frame, &CamSettings::default()).unwrap()[0].feeds(&p, 20.0);
    assert_eq!(feeds.spans[0], 5.0, "the plunge at 300 mm/min");
    assert!(feeds.spans[1..].iter().all(|&f| f == 15.0));
}

#[test]
fn the_default_feed_is_used_only_where_the_file_gives_none() {
    let p = read_cl_csv(b"x,y,z,i,j,k\n0,0,0,0,0.2,1\n5,0,0,0,0.2,1\n10,1,0,0,0.2,1\n").unwrap();
    let robot = TriMule::default();
    let frame = auto_placement(&robot, &p);
    let settings = CamSettings { default_feed: 7.0, ..CamSettings::default() };
    let plan = CamJob::new(&robot, &p, &frame, &settings).plan(false).unwrap();
    assert_eq!(plan.moves[0].default_feed_lines, [3, 4]);
    assert_eq!(plan.moves[0].feeds.highest(), 7.0);
    assert_within_programmed_feed(&robot, &plan, settings.periods.control);
}

#[test]
fn nurbs_curves_match_an_independent_b_spline_and_join_their_neighbours() {
    let p = program(&fixture("nurbs.cls"));
    let curves = &p.operations[0].moves[0].curves;
    assert_eq!(curves.len(), 2);
    let start = Vector3::new(0.0, 0.0, 0.0);
    // The reading: the tool position is the first control point, knot 0 and the last listed
    // knot have multiplicity 4.
    let mut control = vec![start];
    control.extend(&curves[0].control_points);
    let knots = vec![0.0, 0.0, 0.0, 0.0, 0.2, 0.5, 0.8, 1.0, 1.0, 1.0, 1.0];
    let reference = BSpline::try_new(3, knots, control).unwrap();
    let nurbs = curves[0].nurbs().unwrap();
    for k in 0..=200 {
        let t = f64::from(k) / 200.0;
        assert!((nurbs.point_at(t) - reference.evaluate(t)).norm() < 1e-12, "t = {t}");
    }
    // Sampled within the chord tolerance: each chord's midpoint parameter lies near the chord.
    let on_curve = p.points_of(&curves[0].points);
    assert_eq!(curves[0].points.start, curves[0].after + 1);
    assert_eq!(on_curve.last().unwrap().position, Vector3::new(38.0, 0.0, 0.0));
    for q in on_curve {
        assert!(q.generated && q.line == 7 && q.feed == Some(Feed::PerMinute(600.0)));
    }
    let samples: Vec<Vector3<f64>> =
        std::iter::once(start).chain(on_curve.iter().map(|q| q.position)).collect();
    let dense: Vec<Vector3<f64>> =
        (0..=4000).map(|k| nurbs.point_at(f64::from(k) / 4000.0)).collect();
    for c in &dense {
        let d = samples
            .windows(2)
            .map(|w| {
                let (a, b) = (w[0], w[1]);
                let t = ((c - a).dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0);
                (a + (b - a) * t - c).norm()
            })
            .fold(f64::INFINITY, f64::min);
        assert!(d <= 0.01 + 1e-9, "{d}");
    }
    // The second curve is a Bezier from where the first ended: Bernstein's form.
    let bezier = curves[1].nurbs().unwrap();
    let b = [
        Vector3::new(38.0, 0.0, 0.0),
        Vector3::new(42.0, 1.0, 0.0),
        Vector3::new(46.0, 3.0, 0.0),
        Vector3::new(50.0, 3.0, 0.0),
    ];
    for k in 0..=10 {
        let t = f64::from(k) / 10.0;
        let s = 1.0 - t;
        let bern =
            b[0] * s.powi(3) + b[1] * 3.0 * s * s * t + b[2] * 3.0 * s * t * t + b[3] * t.powi(3);
        assert!((bezier.point_at(t) - bern).norm() < 1e-12);
    }
    // A rational curve with equal weights is the same curve.
    let w = vec![2.5; 6];
    let rational =
        Nurbs::from_records(start, &curves[0].knots, &curves[0].control_points, Some(&w)).unwrap();
    assert!((rational.point_at(0.37) - nurbs.point_at(0.37)).norm() < 1e-12);
}

#[test]
fn nx_reference_curves_are_all_sampled_and_join_smoothly() {
    let bytes = std::fs::read(shared_data_dir().join("nx-nurbs.clsf")).unwrap();
    let p = program(&bytes);
    let curves: Vec<_> =
        p.operations.iter().flat_map(|o| &o.moves).flat_map(|m| &m.curves).collect();
    let records = parse_clsf(&bytes)
        .unwrap()
        .records()
        .iter()
        .filter(|r| matches!(r.kind, trimule::formats::RecordKind::Nurbs))
        .count();
    assert_eq!(curves.len(), records);
    assert_eq!(records, 70);
    let mut joins = 0;
    for c in &curves {
        // Every curve reads (listed knots + 2 CNTRL/ points) and is sampled.
        assert_eq!(c.control_points.len(), c.knots.len() + 2, "line {}", c.line);
        assert!(c.points.len() >= 4, "line {}", c.line);
        let nurbs = c.nurbs().unwrap();
        assert_eq!(nurbs.point_at(0.0), c.start);
        // Where a curve follows a curve, the tool turns by at most a few degrees there.
        let before = &p.points[c.after];
        if before.generated && before.record != c.record && c.after >= 1 {
            let incoming = before.position - p.points[c.after - 1].position;
            let outgoing = nurbs.point_at(1e-4) - c.start;
            if incoming.norm() > 1e-6 {
                assert!(incoming.angle(&outgoing).to_degrees() < 10.0, "line {}", c.line);
                joins += 1;
            }
        }
    }
    assert!(joins >= 20, "{joins}");
    // The curves are most of the program's motion.
    assert!(
        p.points.iter().filter(|q| q.generated).count()
            > 50 * p.points.iter().filter(|q| !q.generated).count()
    );
}

#[test]
fn automatic_placement_keeps_a_margin_from_the_singular_axis() {
    let robot = TriMule::default();
    // A family of fixed-axis and gently tilted parts of various sizes: each placed so that
    // every point keeps the margin, recomputed here from the robot's singular axis.
    for (k, (size, tilt)) in
        [(50.0, 0.0), (200.0, 0.0), (400.0, 0.05), (120.0, -0.1), (300.0, 0.15)]
            .into_iter()
            .enumerate()
    {
        let mut csv = String::from("x,y,z,i,j,k\n");
        for n in 0..40 {
            let a = f64::from(n) / 39.0;
            csv.push_str(&format!(
                "{},{},{},0,{tilt},1\n",
                size * (a - 0.5),
                size * (0.3 - a * a),
                k as f64 * 3.0
            ));
        }
        let p = read_cl_csv(csv.as_bytes()).unwrap();
        let placed = auto_placement_detail(&robot, &p);
        assert!(placed.margin_met, "case {k}: {placed:?}");
        let worst = p
            .points
            .iter()
            .map(|q| {
                let pose = placed.frame.to_robot(q.position, q.axis).unwrap();
                cone_angle(&pose.axis(), &robot.singular_axis(&pose).unwrap())
            })
            .fold(f64::INFINITY, f64::min);
        assert!(worst >= PLACEMENT_MARGIN_RAD, "case {k}: {worst}");
        assert!((placed.min_cone_angle_rad.unwrap() - worst).abs() < 1e-12);
        assert!(placed.tilt_rad <= 15f64.to_radians() + 1e-12);
        // Turned or tilted, the bounding box's centre stays on the robot's target.
        let (lo, hi) = p.points.iter().fold(
            (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY)),
            |(lo, hi), q| (lo.inf(&q.position), hi.sup(&q.position)),
        );
        let centre = placed.frame.to_robot(0.5 * (lo + hi), Vector3::z()).unwrap();
        assert!((centre.tip() - robot.placement_target()).norm() < 1e-9);
    }
}

#[test]
fn two_setups_are_reported() {
    let p = program(&fixture("two_setups.cls"));
    let placed = auto_placement_detail(&TriMule::default(), &p);
    assert_eq!(placed.setups.len(), 2);
    assert_eq!((placed.setups[0].first_line, placed.setups[0].points), (4, 4));
    assert_eq!((placed.setups[1].first_line, placed.setups[1].points), (10, 3));
    // A continuous sweep of the axis through 60 degrees is one setup.
    let mut csv = String::from("x,y,z,i,j,k\n");
    for n in 0..61 {
        let a = f64::from(n).to_radians();
        csv.push_str(&format!("{n},0,0,{},0,{}\n", a.sin(), a.cos()));
    }
    assert!(
        auto_placement_detail(&TriMule::default(), &read_cl_csv(csv.as_bytes()).unwrap())
            .setups
            .is_empty()
    );
}

#[test]
fn the_placement_comment_round_trips_exactly() {
    for k in 0..20 {
        let a = f64::from(k);
        let frame = WorkpieceFrame {
            rotation: Rotation3::from_euler_angles(0.1 * a, -0.07 * a, 0.3 + a),
            offset: Vector3::new(a / 3.0, -1e-7 * a, 1400.0 + a / 7.0),
        };
        let text = format!("{}\r\nGOTO/0,0,0\r\n", placement_comment(&frame));
        let stored = parse_clsf(text.as_bytes()).unwrap().placement().unwrap().unwrap();
        let m = frame.rotation.matrix();
        for r in 0..3 {
            for c in 0..3 {
                assert_eq!(stored.rotation[r][c], m[(r, c)] + 0.0);
            }
        }
        assert_eq!(stored.offset, [frame.offset.x, frame.offset.y, frame.offset.z]);
        assert_eq!(stored.line, 1);
    }
    let bad = parse_clsf(b"$$ trimule placement rotation=1,0,0 offset=0,0,0\n").unwrap();
    assert!(bad.placement().unwrap().unwrap_err().to_string().starts_with("line 1:"));
}

/// Every shared reference file: check, fix, and the fixed file checked again with the
/// placement fix used (which `fix` records in the file) has no singular domain.
#[test]
fn shared_files_check_fix_and_recheck_clean() {
    let robot = TriMule::default();
    let settings = CamSettings::default();
    let mut names: Vec<_> = std::fs::read_dir(shared_data_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e != "md"))
        .collect();
    names.sort();
    assert_eq!(names.len(), 7);
    for path in names {
        let bytes = std::fs::read(&path).unwrap();
        let file = parse_clsf(&bytes).unwrap();
        let p = file.program(&ProgramOptions::default()).unwrap();
        let frame = auto_placement(&robot, &p);
        let job = CamJob::new(&robot, &p, &frame, &settings);
        job.check().unwrap();
        let fix = job.fix().unwrap();
        let mut out = placement_comment(&frame).into_bytes();
        out.push(b'\n');
        file.write(&fix.changes, &mut out).unwrap();
        let fixed = parse_clsf(&out).unwrap();
        let stored = fixed.placement().unwrap().unwrap();
        let again = WorkpieceFrame {
            rotation: Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_fn(|r, c| {
                stored.rotation[r][c]
            })),
            offset: Vector3::from(stored.offset),
        };
        assert_eq!(again, frame);
        let q = fixed.program(&ProgramOptions::default()).unwrap();
        let domains = CamJob::new(&robot, &q, &again, &settings).singular_domains().unwrap();
        assert!(domains.is_empty(), "{domains:?} in {}", path.display());
    }
}

#[test]
fn a_shared_five_axis_file_is_planned_within_its_programmed_feed() {
    let bytes = std::fs::read(shared_data_dir().join("goto-tool_path_data3.txt")).unwrap();
    let p = program(&bytes);
    let robot = TriMule::default();
    let frame = auto_placement(&robot, &p);
    let settings = CamSettings::default();
    let plan = CamJob::new(&robot, &p, &frame, &settings).plan(false).unwrap();
    assert!(assert_within_programmed_feed(&robot, &plan, settings.periods.control) > 100);
}
