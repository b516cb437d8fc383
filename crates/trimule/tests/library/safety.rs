//! What issue 14 asked of the library: nothing unsafe planned with a clean bill, work
//! estimated before it starts, numerics that neither overflow nor underflow, the wrist's
//! branch documented and kept, and messages without NaN or hundreds of digits.

use std::f64::consts::PI;

use crate::kinematics::wrap;
use nalgebra::Vector3;
use proptest::prelude::*;
use trimule::cam::{CamError, ProgramPlan};
use trimule::formats::{ClProgram, ProgramOptions, parse_clsf, read_cl_csv, read_numeric_csv};
use trimule::motion::{ArcLength, ScheduleSettings, schedule_feed};
use trimule::robot::WorkpieceConfig;
use trimule::robot::{Joints, KinematicsError, WorkpieceFrame};
use trimule::{CamJob, CamSettings, PaperCase, Pose, Robot, TriMule};

const ARC: &[u8] = include_bytes!("../fixtures/clsf/paper_arc.cls");

fn program(bytes: &[u8]) -> ClProgram {
    parse_clsf(bytes).unwrap().program(&ProgramOptions::default()).unwrap()
}

/// The paper's placement (Eq. 34) with the part `dz` mm further along z.
fn frame_at(dz: f64) -> WorkpieceFrame {
    let mut frame = PaperCase::default().frame;
    frame.offset.z += dz;
    frame
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, max_global_rejects: 20_000, ..ProptestConfig::default() })]

    /// ik(fk(q)) = q over the documented joint ranges: legs of a wrist centre in the task
    /// workspace, `theta4` in (-pi, pi], `theta5` in [0, pi].
    #[test]
    fn inverse_undoes_forward_over_the_documented_joint_ranges(
        radial in 0.0..1.0f64, phi in 0.0..(2.0 * PI), z in 1050.0..1250.0f64,
        theta4 in -PI..PI, theta5 in 0.0..=PI,
    ) {
        let robot = TriMule::default();
        let ws = robot.workspace();
        let rho = ws.radius * radial.sqrt();
        // Any pose with this tip gives the legs of some wrist centre near it.
        let tip = Vector3::new(rho * phi.cos(), rho * phi.sin() - ws.offset_y, z + 350.0);
        let Ok(ik) = robot.inverse(&Pose::new(tip, Vector3::new(0.1, 0.2, 1.0))) else {
            return Err(TestCaseError::reject("no inverse"));
        };
        prop_assume!(robot.check_stroke(&ik.joints).is_ok());
        let q = ik.joints.with(3, theta4).with(4, theta5);
        let fk = robot.forward_within_stroke(&q, &robot.home()).unwrap();
        let back = robot.inverse(&fk.pose).unwrap().joints;
        for (a, b) in q.linear().iter().zip(back.linear()) {
            prop_assert!((a - b).abs() < 1e-7, "legs {q:?} -> {back:?}");
        }
        prop_assert!(wrap(back[3] - q[3]).abs() < 1e-9, "theta4 {q:?} -> {back:?}");
        prop_assert!(wrap(back[4] - q[4]).abs() < 1e-9, "theta5 {q:?} -> {back:?}");
    }

    /// An axis scaled by any power of ten, 1e-300 to 1e300, is the same direction to an ulp
    /// or two: the scaling cannot overflow or underflow.
    #[test]
    fn axes_of_any_magnitude_normalise_alike(
        x in -1.0..1.0f64, y in -1.0..1.0f64, z in 0.1..1.0f64, exponent in -300i32..=300,
    ) {
        let v = Vector3::new(x, y, z);
        let unit = Pose::try_new(Vector3::zeros(), v).unwrap().axis();
        let scaled = Pose::try_new(Vector3::zeros(), v * 10f64.powi(exponent)).unwrap().axis();
        prop_assert!((unit.into_inner() - scaled.into_inner()).amax() < 4e-16, "{unit:?} {scaled:?}");
    }
}

#[test]
fn the_other_wrist_branch_is_not_given_back() {
    // theta5 = -pi/2 puts the wrist centre on the far side of Q: the documented range stops
    // at 0, and inverse kinematics gives the other legs of the same tool pose.
    let robot = TriMule::default();
    let ik = robot.inverse(&Pose::new(Vector3::new(0.0, -100.0, 1450.0), Vector3::z())).unwrap();
    let q = ik.joints.with(4, -PI / 2.0);
    let fk = robot.forward(&q, &robot.home()).unwrap();
    let back = robot.inverse(&fk.pose).unwrap().joints;
    assert!((back[0] - q[0]).abs() > 1.0, "{q:?} -> {back:?}");
    assert!(back[4] > -0.5 * PI, "{back:?}");
}

#[test]
fn forward_kinematics_checks_the_stroke_first() {
    let robot = TriMule::default();
    let q = Joints([5000.0, 5000.0, 5000.0, 0.0, 0.0]);
    let e = robot.forward_within_stroke(&q, &robot.home()).unwrap_err();
    assert!(matches!(e, KinematicsError::StrokeExceeded { leg: 1, .. }), "{e:?}");
    assert_eq!(e.to_string(), "leg 1 would be 5000 mm, outside its stroke [580, 1310] mm");
}

#[test]
fn huge_and_tiny_axes_are_directions_and_zero_is_not() {
    let tip = Vector3::new(0.0, 10.0, 1350.0);
    let robot = TriMule::default();
    let one = robot.inverse(&Pose::new(tip, Vector3::new(1.0, 1.0, 1.0))).unwrap();
    let big = robot.inverse(&Pose::new(tip, Vector3::new(1e155, 1e155, 1e155))).unwrap();
    assert_eq!(one, big);
    let z = Pose::new(tip, Vector3::new(0.0, 0.0, 1e-300)).axis();
    assert_eq!(z.into_inner(), Vector3::z());
    let sub = Pose::new(tip, Vector3::new(5e-324, 0.0, 0.0)).axis();
    assert_eq!(sub.into_inner(), Vector3::x());
    assert_eq!(Pose::try_new(tip, Vector3::zeros()), Err(KinematicsError::ZeroAxis));
}

#[test]
fn cam_axes_must_be_directions() {
    let e = read_cl_csv(b"x,y,z,i,j,k\n0,0,0,1e308,0,1\n").unwrap_err().to_string();
    assert_eq!(
        e,
        "line 2, column i: the tool axis (1e308,0,1) is 1e308 long: expected a unit direction"
    );
    let clsf = b"TOOL PATH/A,TOOL,X\nGOTO/0,0,0,1e308,1e308,1e308\nEND-OF-PATH\n";
    let e = parse_clsf(clsf).and_then(|f| f.program(&ProgramOptions::default())).unwrap_err();
    assert_eq!(
        e.to_string(),
        "line 2, column 12: GOTO: the axis (1e308,1e308,1e308) is 1.73205e308 long: expected a unit direction"
    );
}

#[test]
fn a_byte_order_mark_is_accepted_by_every_csv_reader() {
    let rows = read_numeric_csv(&b"\xef\xbb\xbfa,b\n1,2\n"[..], ["a", "b"]).unwrap();
    assert_eq!(rows[0].values, [1.0, 2.0]);
    let program = read_cl_csv(b"\xef\xbb\xbfx,y,z,i,j,k\n0,0,0,0,0,1\n1,0,0,0,0,1\n").unwrap();
    assert_eq!(program.points.len(), 2);
    // Found by fuzzing: a mark before a blank line hid the feed column of the header after
    // it, and the rows of seven numbers were refused.
    let text = b"\n\t\tx,y,z,i,j,k,feed\n0,0,0,0,0,1,500\n1,0,0,0,0,1,500\n";
    let plain = read_cl_csv(text).unwrap();
    let marked = read_cl_csv(&[&b"\xef\xbb\xbf"[..], &text[..]].concat()).unwrap();
    assert_eq!(plain.points, marked.points);
}

#[test]
fn rotation_errors_say_what_the_matrix_fails() {
    let config = |rotation| WorkpieceConfig { rotation, offset_mm: [0.0, 0.0, 1350.0] };
    let reflection = config([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]).to_frame();
    let e = reflection.unwrap_err().to_string();
    assert!(e.contains("a reflection (determinant -1)"), "{e}");
    let scaled = config([[2.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 2.0]]).to_frame();
    let e = scaled.unwrap_err().to_string();
    assert!(e.contains("not orthonormal: R^T R differs from the identity by 3"), "{e}");
    let far = WorkpieceConfig {
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        offset_mm: [0.0, f64::INFINITY, 0.0],
    };
    assert_eq!(
        far.to_frame().unwrap_err().to_string(),
        "workpiece.offset_mm = inf: must be finite"
    );
}

#[test]
fn the_schedule_names_a_place_on_the_path_not_a_time_it_does_not_have() {
    // The uncorrected arc passes the singular pose exactly: the schedule cannot be made there.
    let robot = TriMule::default();
    let path = PaperCase::default().tool_path().unwrap();
    let arc = ArcLength::new(path.tip_spline()).unwrap();
    let e = schedule_feed(&robot, &path, &arc, &ScheduleSettings::default()).unwrap_err();
    let text = e.to_string();
    assert!(text.contains("mm along the path") && !text.contains("NaN"), "{text}");
}

#[test]
fn minimum_samples_are_proportional_to_the_length_below_the_papers_arc() {
    let s = CamSettings::default();
    assert_eq!(s.samples_for(100, 174.5), 10_000);
    let (short, twice) = (s.samples_for(2, 10.0), s.samples_for(2, 20.0));
    assert!((1.9..=2.1).contains(&(twice as f64 / short as f64)), "{short} {twice}");
    assert_eq!(s.samples_for(1, 0.0), 16);
    assert_eq!(s.samples_for(200, 10_000.0), 200_000, "20 per mm beyond");
}

#[test]
fn work_is_estimated_and_capped_before_it_starts() {
    let robot = TriMule::default();
    let slow = String::from_utf8_lossy(ARC).replace("FEDRAT/MMPM,1200.0000", "FEDRAT/MMPM,0.06");
    let program = program(slow.as_bytes());
    let settings = CamSettings::default();
    let start = std::time::Instant::now();
    let e = CamJob::new(&robot, &program, &frame_at(0.0), &settings).check().unwrap_err();
    assert!(matches!(e, CamError::TooMuchWork { what: "control samples", .. }), "{e:?}");
    let text = e.to_string();
    assert!(text.contains("lines 7-107") && text.contains("(0.06 mm/min)"), "{text}");
    assert!(start.elapsed().as_secs() < 5, "decided before the work");
    // A cap of 100 samples stops even the paper's arc; the default does not.
    let tight = CamSettings { max_samples: 100, ..settings };
    let program = self::program(ARC);
    let e = CamJob::new(&robot, &program, &frame_at(0.0), &tight).fix().unwrap_err();
    assert!(e.to_string().contains("path samples"), "{e}");
    assert!(CamJob::new(&robot, &program, &frame_at(0.0), &settings).fix().is_ok());
}

/// A joint rapid counts against the cap before it is sampled: at 1 % of the joint limits and
/// a period of 0.1 ms, turning the tool axis on the spot takes 2.1 million samples, which a
/// cap of 20,000 refused only after they were taken (the settings fuzz target's slowest
/// inputs, a second each).
#[test]
fn a_joint_rapid_counts_against_the_cap_before_it_is_sampled() {
    let robot = TriMule::default();
    let program = read_cl_csv(b"x,y,z,i,j,k\n3,0,0,0,0.2,9\n3,0,0,0,0.6,1\n").unwrap();
    let frame = trimule::cam::auto_placement(&robot, &program);
    let mut settings = CamSettings { max_samples: 20_000, ..CamSettings::default() };
    settings.periods.control = 1e-4;
    settings.schedule.limit_fraction = 0.01;
    let start = std::time::Instant::now();
    let e = CamJob::new(&robot, &program, &frame, &settings).plan(false).unwrap_err();
    assert!(matches!(e, CamError::TooMuchWork { what: "control samples", .. }), "{e:?}");
    let text = e.to_string();
    assert!(text.contains("the joint rapid to it takes") && text.contains("lines 3-3"), "{text}");
    assert!(start.elapsed().as_secs_f64() < 0.5, "refused before the rapid was sampled");
    // With room for them the rapid is planned, every sample of it counted.
    let roomy = CamSettings { max_samples: 3_000_000, ..settings };
    let plan = CamJob::new(&robot, &program, &frame, &roomy).plan(false).unwrap();
    assert!(plan.samples.len() > 2_000_000 && plan.samples.len() <= roomy.max_samples);
}

/// A schedule's own check at the control period is refused before it samples more than the
/// cap: at 1 % of the joint limits a 5 mm move turning its tool axis takes 324 s, 3.2 million
/// samples at 0.1 ms, which the check took (1 GB, 5 s) under a cap of 2000 before the count
/// after it refused them (the settings fuzz target's largest inputs).
#[test]
fn a_schedule_is_refused_before_its_check_samples_past_the_cap() {
    let robot = TriMule::default();
    let program = read_cl_csv(b"x,y,z,i,j,k\n2,0,0,0,20,9\n3,0,5,0,0,1\n").unwrap();
    let frame = trimule::cam::auto_placement(&robot, &program);
    let mut settings =
        CamSettings { max_samples: 2000, default_feed: 607.0, ..CamSettings::default() };
    settings.periods = trimule::motion::Periods::for_control(1e-4);
    settings.path_accel = 2.16e4;
    settings.schedule.limit_fraction = 0.01;
    let start = std::time::Instant::now();
    let e = CamJob::new(&robot, &program, &frame, &settings).plan(false).unwrap_err();
    assert!(matches!(e, CamError::TooMuchWork { what: "control samples", .. }), "{e:?}");
    let text = e.to_string();
    // Refused by the check itself, not by the count after it.
    assert!(
        text.contains("the feed schedule within the joint limits takes")
            && text.contains("checked every 0.0001 s"),
        "{text}"
    );
    assert!(start.elapsed().as_secs_f64() < 1.0, "refused before the check sampled it");
}

/// A three-axis zig-zag of `passes` passes of 100 mm, 0.5 mm apart, a GOTO every 2 mm: 51
/// CL points a pass, each pass a stretch of its own (its corners are 90 degrees).
fn zig_zag(passes: usize) -> ClProgram {
    let mut text = String::from("FEDRAT/MMPM,1500\nGOTO/0,0,0,0,0,1\n");
    for p in 0..passes {
        #[allow(clippy::cast_precision_loss)]
        let y = 0.5 * p as f64;
        for k in 0..=50 {
            let x = if p % 2 == 0 { 2 * k } else { 100 - 2 * k };
            text.push_str(&format!("GOTO/{x},{y},0\n"));
        }
    }
    program(text.as_bytes())
}

#[test]
fn no_real_program_of_up_to_1e5_cl_points_is_refused_by_the_default_caps() {
    // 2000 passes, some 10^5 CL points and 200 m of path: at the nominal density of Eq. 28
    // (10^4 samples per 174.5 mm) 1.15e7 path samples, over the cap of 10^7 (issue 27's
    // SolidWorks CAM file was refused so); far from the singular direction the scan leaps
    // over nearly all of them.
    let robot = TriMule::default();
    let program = zig_zag(2000);
    assert!(program.points.len() > 100_000 && program.points.len() < 103_000);
    let settings = CamSettings::default();
    let frame = trimule::cam::auto_placement(&robot, &program);
    let segments = trimule::cam::path_segments(&program, &frame, &settings).unwrap();
    let nominal: f64 = segments
        .iter()
        .map(|s| {
            let length: f64 = s.poses.windows(2).map(|w| (w[1].tip() - w[0].tip()).norm()).sum();
            settings.samples_estimate(s.poses.len().saturating_sub(1), length)
        })
        .sum();
    #[allow(clippy::cast_precision_loss)]
    let cap = settings.max_samples as f64;
    assert!(nominal > cap, "{nominal}");
    let work = trimule::cam::estimate_work(&robot, &program, &segments, &settings, true).unwrap();
    assert!(work.path_samples < 0.02 * cap, "{work:?}");
}

#[test]
fn the_scan_is_counted_where_the_tool_axis_comes_near_the_singular_direction() {
    // The paper's arc crosses the singular axis: its scan takes the samples around the
    // crossing; the same arc tilted 20 degrees away is leapt over. A cap between the two
    // refuses the first before any work, naming it, and lets the second through.
    let robot = TriMule::default();
    let settings = CamSettings::default();
    let crossing = program(ARC);
    let mut tilted = crossing.clone();
    let turn = nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), 20f64.to_radians());
    for point in &mut tilted.points {
        point.axis = turn * point.axis;
    }
    let work = |p: &ClProgram| {
        let segments = trimule::cam::path_segments(p, &frame_at(0.0), &settings).unwrap();
        trimule::cam::estimate_work(&robot, p, &segments, &settings, false).unwrap().path_samples
    };
    let (near, far) = (work(&crossing), work(&tilted));
    assert!(near > 10.0 * far && far < 100.0, "{near} {far}");
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let tight = CamSettings { max_samples: (3.0 * far) as usize, ..settings };
    let e = CamJob::new(&robot, &crossing, &frame_at(0.0), &tight).fix().unwrap_err();
    assert!(matches!(e, CamError::TooMuchWork { what: "path samples", .. }), "{e:?}");
    assert!(
        e.to_string().contains("lines 7-107") && e.to_string().contains("singular scan"),
        "{e}"
    );
    assert!(CamJob::new(&robot, &tilted, &frame_at(0.0), &tight).fix().is_ok());
}

#[test]
fn plan_refuses_points_out_of_reach_before_sampling() {
    let robot = TriMule::default();
    let program = program(ARC);
    let e = CamJob::new(&robot, &program, &frame_at(600.0), &CamSettings::default())
        .plan(false)
        .unwrap_err();
    let CamError::OutOfReach { lines, count, problem } = &e else { panic!("{e:?}") };
    assert!(*count > 10 && lines.len() == 10, "{e}");
    assert!(matches!(problem, KinematicsError::StrokeExceeded { .. }), "{e}");
    assert!(e.to_string().contains(&format!("and {} more", count - 10)), "{e}");
}

/// The paper's arc planned at the paper's placement with the default settings.
fn paper_plan() -> ProgramPlan {
    let program = program(ARC);
    let settings = CamSettings::default();
    CamJob::new(&TriMule::default(), &program, &frame_at(0.0), &settings).plan(false).unwrap()
}

#[test]
fn a_plan_within_reach_is_safe_and_says_so() {
    let robot = TriMule::default();
    let plan = paper_plan();
    assert!(plan.is_safe());
    assert_eq!((plan.samples_out_of_reach, plan.out_of_reach.len()), (0, 0));
    assert!(plan.samples.iter().all(|(_, j)| robot.check_stroke(j).is_ok()));
}

#[test]
fn the_schedule_is_counted_against_the_cap_before_it_is_sampled() {
    // At 0.1 ms the programmed feed asks for about 88,000 control samples, under a cap of
    // 100,000; the schedule within the joint limits is slower (10.5 s) and asks for more.
    let robot = TriMule::default();
    let program = program(ARC);
    let mut settings = CamSettings { max_samples: 100_000, ..CamSettings::default() };
    settings.periods.control = 1e-4;
    let e = CamJob::new(&robot, &program, &frame_at(0.0), &settings).plan(false).unwrap_err();
    let text = e.to_string();
    assert!(matches!(e, CamError::TooMuchWork { what: "control samples", .. }), "{text}");
    // Refused by the check itself, not by the count after it.
    assert!(
        text.contains("the feed schedule within the joint limits takes")
            && text.contains("checked every 0.0001 s"),
        "{text}"
    );
}

#[test]
fn a_rapid_to_a_lone_point_takes_the_nearest_turn_of_the_wrist() {
    // The arc ends with C near +-pi after its singular crossing; the retract point's inverse
    // kinematics gives C in (-pi, pi]: the rapid must not turn C a whole turn to get there.
    let plan = paper_plan();
    let end_of_arc = plan.moves[0].end_t;
    let at_end = plan.samples.iter().find(|(t, _)| *t >= end_of_arc).unwrap().1;
    let last = plan.samples.last().unwrap().1;
    assert!((last[3] - at_end[3]).abs() <= PI, "{at_end:?} -> {last:?}");
    assert!((last[4] - at_end[4]).abs() <= PI, "{at_end:?} -> {last:?}");
    assert!(plan.samples.windows(2).all(|w| (w[1].1[3] - w[0].1[3]).abs() < 0.1));
}
