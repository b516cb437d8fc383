//! The program-level view: operations, moves split at RAPIDs, frames, units, feeds, CIRCLE
//! expansion and unexpanded NURBS.

use crate::fixture;

use nalgebra::Vector3;
use trimule::formats::{
    AxisSource, ClPoint, ClProgram, Feed, Frame, ProgramOptions, RecordKind, parse_clsf,
};

fn program(text: &[u8], options: &ProgramOptions) -> ClProgram {
    parse_clsf(text).unwrap().program(options).unwrap()
}

fn close(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64) -> bool {
    (a - b).norm() <= tol
}

/// The points of the program written by one record.
fn of_record(p: &ClProgram, record: usize) -> &ClPoint {
    p.points.iter().find(|q| q.record == record && !q.generated).unwrap()
}

#[test]
fn five_axis_operations_moves_frames_and_feeds() {
    let p = program(&fixture("five_axis.cls"), &ProgramOptions::default());
    assert_eq!(p.operations.len(), 2);
    let [side, floor] = &p.operations[..] else { panic!() };
    assert_eq!((side.name.as_deref(), side.record, side.line), (Some("SIDE_5AX"), Some(0), 1));
    assert_eq!((side.tool_radius(), side.corner_radius), (Some(5.0), Some(5.0)));
    assert_eq!((floor.name.as_deref(), floor.tool_radius()), (Some("FLOOR_ARC"), Some(6.0)));

    // Every RAPID GOTO starts a move and is itself its first point.
    let starts: Vec<Vec<usize>> = side
        .moves
        .iter()
        .map(|m| p.points_of(&m.points).iter().map(|q| q.record).collect())
        .collect();
    assert_eq!(
        starts,
        [vec![12], vec![14, 16, 17, 18, 19, 21, 23, 24], vec![27], vec![29, 30, 31], vec![33]]
    );
    for m in &side.moves {
        let pts = p.points_of(&m.points);
        assert!(pts[0].rapid && pts[1..].iter().all(|q| !q.rapid));
    }

    // MSYS: X = world Y, Y = world X, Z = world -Z, origin (100, 50, 20).
    let q = of_record(&p, 17);
    assert_eq!(q.line, 18);
    assert!(close(&q.position, &Vector3::new(100.0, 55.0, 30.0), 1e-12));
    assert!(close(&q.axis, &Vector3::new(0.2588190, 0.0, 0.9659258), 1e-12));
    assert_eq!(q.axis_source, AxisSource::Written);
    let q = of_record(&p, 19);
    assert_eq!(q.axis_source, AxisSource::Inherited);
    assert!(close(&q.axis, &Vector3::new(0.5, 0.0, 0.8660254), 1e-12));
    assert_eq!(of_record(&p, 21).axis_source, AxisSource::Written);
    assert_eq!(of_record(&p, 14).axis_source, AxisSource::Inherited);
    assert!(close(&of_record(&p, 12).axis, &Vector3::z(), 1e-12));

    assert_eq!(of_record(&p, 14).feed, None);
    assert_eq!(of_record(&p, 16).feed, Some(Feed::PerMinute(300.0)));
    assert_eq!(of_record(&p, 21).feed, Some(Feed::PerMinute(450.0)));
    // Feeds are modal across operations until the next FEDRAT.
    assert_eq!(of_record(&p, 42).feed, Some(Feed::PerMinute(450.0)));
    assert_eq!(of_record(&p, 44).feed, Some(Feed::PerRevolution(0.15)));
    assert_eq!(p.points.len(), side.points.len() + floor.points.len());
}

#[test]
fn circles_are_expanded_and_nurbs_reported() {
    let p = program(&fixture("five_axis.cls"), &ProgramOptions::default());
    let floor = &p.operations[1];
    assert_eq!(floor.moves.len(), 2);
    let cut = &floor.moves[0];
    let pts = p.points_of(&cut.points);
    let generated: Vec<&ClPoint> =
        pts.iter().filter(|q| q.generated && (q.record == 46 || q.record == 48)).collect();
    assert!(pts.iter().filter(|q| q.generated).all(|q| [46, 48, 52].contains(&q.record)));
    assert!(
        generated.iter().all(|q| (q.position - Vector3::new(0.0, 0.0, 5.0)).norm() - 10.0 < 1e-9)
    );
    // Quarter arcs of radius 10 at 0.01 mm: half-angle acos(1 - 0.001), 18 chords each.
    assert_eq!(generated.len(), 2 * 17);
    // The first arc runs clockwise about +z from +x: through x > 0, y < 0.
    assert!(
        generated
            .iter()
            .filter(|q| q.record == 46)
            .all(|q| q.position.x > 0.0 && q.position.y < 0.0)
    );
    assert!(
        generated.iter().all(|q| q.axis_source == AxisSource::Inherited && q.axis == Vector3::z())
    );

    assert_eq!(cut.curves.len(), 1);
    let c = &cut.curves[0];
    assert_eq!((c.record, c.line), (52, 54));
    assert_eq!(p.points[c.after].record, 50);
    assert_eq!(c.start, Vector3::new(10.0, 0.0, 5.0));
    assert_eq!(c.knots, [0.25, 0.5, 0.75, 1.0]);
    assert_eq!(c.control_points.len(), 6);
    assert_eq!(c.control_points[5], Vector3::new(20.0, 0.0, 5.0));
    assert_eq!(c.weights, None);
    // The curve is sampled into points of the move, right after the point it starts from;
    // its last point is its last control point, and the GOTO of record 60 follows.
    assert_eq!(c.points.start, c.after + 1);
    let on_curve = p.points_of(&c.points);
    assert!(on_curve.len() > 4 && on_curve.iter().all(|q| q.generated && q.record == 52));
    assert_eq!(on_curve.last().unwrap().position, Vector3::new(20.0, 0.0, 5.0));
    assert!(on_curve.iter().all(|q| q.axis == p.points[c.after].axis && q.line == 54));
    assert_eq!(p.points[c.points.end].record, 60);
}

/// Checks the arc points between two written points: on the circle, clockwise about the
/// axis, and no chord farther than `tol` from the arc.
fn check_arc(pts: &[ClPoint], center: Vector3<f64>, axis: Vector3<f64>, r: f64, tol: f64) {
    let radial = |p: &Vector3<f64>| {
        let d = p - center;
        d - axis * d.dot(&axis)
    };
    for w in pts.windows(2) {
        let (a, b) = (radial(&w[0].position), radial(&w[1].position));
        assert!((a.norm() - r).abs() < 1e-9 && (b.norm() - r).abs() < 1e-9);
        // Sagitta of the chord: the arc's farthest point from it.
        let half = a.angle(&b) / 2.0;
        assert!(
            r * (1.0 - half.cos()) <= tol * (1.0 + 1e-9),
            "chord error {}",
            r * (1.0 - half.cos())
        );
        assert!(a.cross(&b).dot(&axis) < 0.0, "clockwise about the axis");
    }
}

#[test]
fn arc_chord_error_is_within_tolerance_and_ends_are_exact() {
    for tol in [0.01, 0.001, 0.5] {
        let options = ProgramOptions::with_chord_tolerance(tol).unwrap();
        let text = fixture("arcs.cls");
        let p = program(&text, &options);
        let pts = &p.points;
        let written: Vec<usize> =
            pts.iter().enumerate().filter(|(_, q)| !q.generated).map(|(n, _)| n).collect();
        assert_eq!(written.len(), 4);
        // End points are the GOTOs themselves, exact.
        assert_eq!(pts[written[1]].position, Vector3::new(0.0, -50.0, 0.0));
        assert_eq!(pts[written[2]].position, Vector3::new(0.0, -50.0, -4.0));
        assert_eq!(pts[written[3]].position, Vector3::new(10.0, -40.0, -4.0));
        check_arc(&pts[written[0]..=written[1]], Vector3::zeros(), Vector3::z(), 50.0, tol);
        check_arc(
            &pts[written[2]..=written[3]],
            Vector3::new(0.0, -40.0, -4.0),
            -Vector3::z(),
            10.0,
            tol,
        );
        // The second arc ends where it starts in plan: a full helical turn, going down evenly.
        let helix = &pts[written[1]..=written[2]];
        check_arc(helix, Vector3::zeros(), Vector3::z(), 50.0, tol);
        let turn: f64 = helix
            .windows(2)
            .map(|w| {
                Vector3::new(w[0].position.x, w[0].position.y, 0.0).angle(&Vector3::new(
                    w[1].position.x,
                    w[1].position.y,
                    0.0,
                ))
            })
            .sum();
        assert!((turn - std::f64::consts::TAU).abs() < 1e-9);
        let dz: Vec<f64> = helix.windows(2).map(|w| w[1].position.z - w[0].position.z).collect();
        assert!(dz.iter().all(|d| (d - dz[0]).abs() < 1e-9 && *d < 0.0));
        if tol == 0.01 {
            // Quarter of radius 50 at 0.01 mm: half-angle acos(1 - 2e-4) = 0.0200 rad, 40 chords.
            assert_eq!(written[1] - written[0] - 1, 39);
        }
    }
}

#[test]
fn inches_become_millimetres() {
    let p = program(&fixture("inches.cls"), &ProgramOptions::default());
    let op = &p.operations[0];
    assert!((op.tool_diameter.unwrap() - 12.7).abs() < 1e-12);
    let q = of_record(&p, 6);
    assert!(close(&q.position, &Vector3::new(50.8, 0.0, 25.4), 1e-12));
    assert!(matches!(q.feed, Some(Feed::PerMinute(f)) if (f - 508.0).abs() < 1e-9));
    assert!(
        matches!(of_record(&p, 8).feed, Some(Feed::PerRevolution(f)) if (f - 0.1016).abs() < 1e-12)
    );
    let end = of_record(&p, 11);
    assert!(matches!(end.feed, Some(Feed::PerMinute(f)) if (f - 254.0).abs() < 1e-9));
    let arc: Vec<&ClPoint> = p.points.iter().filter(|q| q.generated).collect();
    assert!(!arc.is_empty());
    let center = Vector3::new(50.8, 0.0, 25.4);
    assert!(arc.iter().all(|q| ((q.position - center).norm() - 25.4).abs() < 1e-9));
}

#[test]
fn bare_gotos_are_one_unnamed_operation() {
    let p = program(&fixture("bare_gotos.txt"), &ProgramOptions::default());
    assert_eq!(p.operations.len(), 1);
    let op = &p.operations[0];
    assert_eq!((op.name.as_deref(), op.record, op.tool_diameter), (None, None, None));
    assert_eq!(op.moves.len(), 1);
    assert_eq!(op.moves[0].points, 0..24);
    assert!(p.points.iter().all(|q| q.axis_source == AxisSource::Written && !q.rapid));
    let drill = program(&fixture("drill.cls"), &ProgramOptions::default());
    // FROM sets no point, but its axis holds for the 3-number GOTOs after it.
    assert_eq!(drill.points[0].axis_source, AxisSource::Inherited);
    assert_eq!(drill.starts.len(), 1);
    assert_eq!(drill.starts[0].position, Vector3::new(0.0, 0.0, 100.0));
    // CYCLE/DRILL,DEPTH,12,MMPM,80,CLEAR,3 at each hole: a rapid to 3 mm above its top, the
    // feed at 80 mm/min to 12 mm below it along the tool axis, a rapid back; GOHOME is a
    // rapid back to the start, a move of its own.
    let moves: Vec<Vec<(usize, bool, f64)>> = drill.operations[0]
        .moves
        .iter()
        .map(|m| {
            drill.points_of(&m.points).iter().map(|q| (q.record, q.rapid, q.position.z)).collect()
        })
        .collect();
    let hole = |r: usize| [vec![(r, true, 8.0), (r, false, -7.0)], vec![(r, true, 8.0)]];
    let mut expected = vec![vec![(5, true, 5.0)]];
    for r in [8, 9, 10] {
        expected.extend(hole(r));
    }
    expected.push(vec![(13, true, 50.0)]);
    expected.push(vec![(14, true, 100.0)]);
    assert_eq!(moves, expected);
    let feeds: Vec<_> =
        drill.points.iter().filter(|q| q.generated && !q.rapid).map(|q| q.feed).collect();
    assert!(feeds.len() == 3 && feeds.iter().all(|f| *f == Some(Feed::PerMinute(80.0))));
}

#[test]
fn msys_forward_and_inverse_round_trip() {
    let (c, s) = (0.3f64.cos(), 0.3f64.sin());
    let frame = Frame::from_axes(
        Vector3::new(-255.9551, 15.9993, 77.0124),
        Vector3::new(c, -s, 0.0),
        Vector3::new(-s * 0.8, -c * 0.8, 0.6),
    )
    .unwrap();
    for k in 0..50 {
        let t = f64::from(k);
        let p = Vector3::new(t.sin() * 300.0, t.cos() * 120.0 - 40.0, t * 3.0);
        let a = Vector3::new(t.cos(), (2.0 * t).sin(), 1.5).normalize();
        assert!(close(&frame.point_from_parent(&frame.point_to_parent(&p)), &p, 1e-10));
        assert!(close(&frame.axis_from_parent(&frame.axis_to_parent(&a)), &a, 1e-15));
        assert!(close(&frame.axis_to_parent(&frame.axis_from_parent(&a)), &a, 1e-15));
    }
    // Z = X x Y, so (0,0,1) in the frame is the cross product.
    let z = frame.axis_to_parent(&Vector3::z());
    assert!(close(
        &z,
        &Vector3::new(c, -s, 0.0).cross(&Vector3::new(-s * 0.8, -c * 0.8, 0.6)),
        1e-15
    ));

    // Mapping each program point back by its record's MSYS gives the file's own numbers.
    let text = fixture("five_axis.cls");
    let file = parse_clsf(&text).unwrap();
    let p = file.program(&ProgramOptions::default()).unwrap();
    let mut frame = Frame::identity();
    for (index, record) in file.records().iter().enumerate() {
        match &record.kind {
            RecordKind::Msys(m) => frame = m.frame(),
            RecordKind::Goto(g) => {
                let q = of_record(&p, index);
                assert!(close(&frame.point_from_parent(&q.position), &g.position, 1e-12));
                if let Some(a) = g.axis {
                    assert!(close(&frame.axis_from_parent(&q.axis), &a, 1e-15));
                }
            }
            _ => {}
        }
    }
}

#[test]
fn reference_files_give_consistent_programs() {
    let dir = crate::shared_data_dir();
    if !dir.is_dir() {
        println!("skipped: {} is absent", dir.display());
        return;
    }
    let read = |name: &str| std::fs::read(dir.join(name)).unwrap();
    let options = ProgramOptions::default();

    let ust = program(&read("nx-ust_a.cls"), &options);
    assert_eq!(ust.points.len(), 546);
    // The MSYS Z is world -Z, so the written axis (0,0,-1) is world +Z.
    assert!(close(&ust.points[0].axis, &Vector3::z(), 1e-12));
    let moves: usize = ust.operations.iter().map(|o| o.moves.len()).sum();
    assert_eq!(moves, 38);
    let distinct = {
        let mut axes: Vec<[i64; 3]> = ust
            .points
            .iter()
            .map(|q| [0, 1, 2].map(|k| (q.axis[k] * 1e7).round() as i64))
            .collect();
        axes.sort_unstable();
        axes.dedup();
        axes.len()
    };
    // The README says 62; the file has 63 distinct written `i,j,k` triples.
    assert_eq!(distinct, 63);

    let paz = program(&read("nx-3_PAZ_125_N2.cls"), &options);
    assert_eq!(paz.points.iter().filter(|q| !q.generated).count(), 640);
    assert!(paz.points.iter().filter(|q| q.generated).count() > 300);
    assert_eq!(paz.operations[0].tool_radius(), Some(62.5));

    let cutcom = program(&read("nx-cutcom.clsf"), &options);
    assert!(cutcom.points.iter().any(|q| q.generated));

    let nurbs = program(&read("nx-nurbs.clsf"), &options);
    let curves: Vec<_> =
        nurbs.operations.iter().flat_map(|o| &o.moves).flat_map(|m| &m.curves).collect();
    assert_eq!(curves.len(), 70);
    assert_eq!(curves.iter().map(|c| c.control_points.len()).sum::<usize>(), 1413);

    let bare = program(&read("goto-pathdata2.txt"), &options);
    assert_eq!((bare.operations.len(), bare.points.len()), (1, 395));
}

#[test]
fn nx_arcs_turn_clockwise_about_their_axis() {
    let dir = crate::shared_data_dir();
    if !dir.is_dir() {
        println!("skipped: {} is absent", dir.display());
        return;
    }
    // Where a line runs into an arc, the arc's first chord continues the line: the test that
    // fixes the sense of rotation (in the reference files, all 110 arcs entered from a line).
    let (mut arcs, mut tangent) = (0, 0);
    for name in ["nx-3_PAZ_125_N2.cls", "nx-cutcom.clsf"] {
        let p = program(&std::fs::read(dir.join(name)).unwrap(), &ProgramOptions::default());
        for (n, w) in p.points.windows(3).enumerate() {
            if w[0].generated || w[1].generated || !w[2].generated {
                continue;
            }
            if n > 0 && p.points[n - 1].generated {
                continue;
            }
            arcs += 1;
            let line = (w[1].position - w[0].position).normalize();
            let chord = (w[2].position - w[1].position).normalize();
            if line.dot(&chord) > 0.9 {
                tangent += 1;
            }
        }
    }
    assert!(
        arcs >= 100 && tangent * 10 >= arcs * 9,
        "{tangent} of {arcs} arcs continue their line"
    );
}

/// A NURBS control point beyond any machine's reach (what a corrupt number gives) is refused
/// as it is read, naming its line: its curve was sampled to the cap of 4e6 generated points,
/// 350 MB and seconds for a file of a few lines (found by the clsf fuzz target's slow units).
#[test]
fn a_nurbs_control_point_beyond_any_reach_is_refused_as_it_is_read() {
    let text =
        b"FEDRAT/MMPM,600.0000\nGOTO/0.0000,0.0000,0.0000\nNURBS/\nKNOT/0.25,0.5,$\n0.75,1.0\n\
CNTRL/4.0,3.0,0.0\nCNTRL/12.0,6.0,0.5\nCNTRL/2e132,4.0,0.0\nCNTRL/28.0,-2.0,1.0\n\
CNTRL/34.0,-1.0,0.5\nCNTRL/38.0,0.0,0.0\nGOTO/38.0,0.0,0.0\nEND-OF-PATH\n";
    let e = parse_clsf(text).unwrap().program(&ProgramOptions::default()).unwrap_err();
    let message = e.to_string();
    assert!(
        message.contains("line 8") && message.contains("beyond any machine's reach"),
        "{message}"
    );
    // A kilometre is the bound: a curve within it is read.
    let near = String::from_utf8(text.to_vec()).unwrap().replace("2e132", "20.0");
    let p = program(near.as_bytes(), &ProgramOptions::default());
    assert!(p.points.iter().any(|q| q.generated));
}

/// A curve that starts beyond any machine's reach (a corrupt GOTO before it) is refused at
/// its NURBS/ or CIRCLE line: its first control point is the start, and the sampling went to
/// the cap of 4e6 generated points (8 s a file; the clsf fuzz target's slowest inputs).
#[test]
fn a_curve_from_a_point_beyond_any_reach_is_refused_as_it_is_read() {
    let nurbs = "FEDRAT/MMPM,600.0\nGOTO/8.9e27,0.0,0.0\nNURBS/\nKNOT/0.02\n\
CNTRL/28.0,-3.0,1.0\nCNTRL/34.0,-1.0,0.5\nCNTRL/38.0,0.0,0.0\nGOTO/38.0,0.0,0.0\nEND-OF-PATH\n";
    let circle = "FEDRAT/MMPM,600.0\nGOTO/8.9e27,0.0,0.0\n\
CIRCLE/0.0,0.0,0.0,0.0,0.0,1.0,10.0,0.01,0.5,12.0,0.0\nGOTO/0.0,10.0,0.0\nEND-OF-PATH\n";
    for (text, word) in [(nurbs, "NURBS/"), (circle, "CIRCLE")] {
        let e = parse_clsf(text.as_bytes()).unwrap().program(&ProgramOptions::default());
        let message = e.unwrap_err().to_string();
        assert!(
            message.contains("line 3")
                && message.contains(word)
                && message.contains("beyond any machine's reach"),
            "{message}"
        );
    }
}

/// A CIRCLE beyond any machine's reach is refused as it is read, naming its line: its arc
/// would be sampled to the cap of generated points; an arc of 10 mm is read.
#[test]
fn a_circle_beyond_any_reach_is_refused_as_it_is_read() {
    let far = "FEDRAT/MMPM,600.0\nGOTO/1e100,0.0,0.0\n\
CIRCLE/0.0,0.0,0.0,0.0,0.0,1.0,1e100,0.01,0.5,12.0,0.0\nGOTO/0.0,1e100,0.0\nEND-OF-PATH\n";
    let e = parse_clsf(far.as_bytes()).unwrap().program(&ProgramOptions::default()).unwrap_err();
    let message = e.to_string();
    assert!(
        message.contains("line 3") && message.contains("beyond any machine's reach"),
        "{message}"
    );
    let near = far.replace("1e100", "10.0");
    let p = program(near.as_bytes(), &ProgramOptions::default());
    assert!(p.points.iter().any(|q| q.generated));
}
