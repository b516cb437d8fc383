//! The jobs on whole CAM programs: check, fix and plan, on the project's own CLSF fixture
//! of the paper's arc (which crosses the singular axis when placed by Eq. 34).

use trimule::formats::{ClProgram, ProgramOptions, parse_clsf};
use trimule::robot::{Joint, WorkpieceFrame};
use trimule::{CamJob, CamSettings, PaperCase, TriMule};

const ARC: &[u8] = include_bytes!("../fixtures/clsf/paper_arc.cls");

fn program(bytes: &[u8]) -> ClProgram {
    parse_clsf(bytes).unwrap().program(&ProgramOptions::default()).unwrap()
}

fn paper_frame() -> WorkpieceFrame {
    PaperCase::default().frame
}

#[test]
fn check_finds_the_singular_domain_by_its_lines() {
    let robot = TriMule::default();
    let check = CamJob::new(&robot, &program(ARC), &paper_frame(), &CamSettings::default())
        .check()
        .unwrap();
    assert!(!check.is_clean());
    let moves = &check.operations[0].moves;
    assert_eq!(moves.len(), 2, "the arc and the retract");
    let arc = &moves[0];
    assert_eq!((arc.first_line, arc.last_line, arc.points), (7, 107, 101));
    assert!((arc.feed_mm_s - 20.0).abs() < 1e-12, "FEDRAT/MMPM,1200 is 20 mm/s");
    assert_eq!(arc.domains.len(), 1);
    let d = arc.domains[0];
    // theta = 0 is the 51st point, line 57; the domain lies between the points around it.
    assert!(d.first_line <= 57 && d.last_line >= 57 && d.last_line - d.first_line <= 2, "{d:?}");
    assert!(d.eps_min < 1e-9);
    // At the constant feed the legs and the C axis jump at the crossing.
    let jumped: Vec<Joint> = arc.jumps.iter().map(|j| j.joint).collect();
    assert!(jumped.contains(&Joint::ALL[3]) && jumped.contains(&Joint::ALL[0]), "{jumped:?}");
    assert!(arc.jumps.iter().all(|j| (56..=58).contains(&j.line)));
    assert_eq!(check.operations[0].tool_radius, Some(10.0));
}

#[test]
fn fix_changes_only_the_axes_in_the_domain_and_check_then_finds_none() {
    let robot = TriMule::default();
    let settings = CamSettings::default();
    let file = parse_clsf(ARC).unwrap();
    let original = file.program(&ProgramOptions::default()).unwrap();
    let fix = CamJob::new(&robot, &original, &paper_frame(), &settings).fix().unwrap();
    assert_eq!(fix.moves.len(), 1);
    let m = &fix.moves[0];
    assert_eq!(m.domains, 1);
    // Control points 48..=53 are rotated; their support is [u_48, u_57) = [0.46, 0.55). The
    // file's 4 decimals leave point 46 at u = 0.45999988, just outside, and point 55 at
    // 0.54999991, just inside: CAM points 47..=55, lines 54-62.
    assert_eq!(m.changed_lines, (54..=62).collect::<Vec<u64>>());
    assert!((m.max_axis_change - 1.002e-3 / 1.35).abs() < 1e-5, "{}", m.max_axis_change);
    let e = m.surface_error_mm.unwrap();
    assert!((e - 10.0 * m.axis_change_on_path.sin()).abs() < 1e-15);
    assert!((m.axis_change_on_path - 1.002e-3 / 1.35).abs() < 1e-8, "{}", m.axis_change_on_path);
    assert!(m.left.is_empty() && m.outside_span.is_empty());

    let mut out = Vec::new();
    file.write(&fix.changes, &mut out).unwrap();
    let (before, after) = (std::str::from_utf8(ARC).unwrap(), std::str::from_utf8(&out).unwrap());
    let mut changed = Vec::new();
    for (k, (a, b)) in before.lines().zip(after.lines()).enumerate() {
        if a != b {
            changed.push(k as u64 + 1);
            // Positions never change: the first three numbers are the same text.
            let xyz = |l: &str| l.split(',').take(3).collect::<Vec<_>>().join(",");
            assert_eq!(xyz(a), xyz(b));
        }
    }
    // Far from the crossing the change is below the file's 7 decimals and the text stays.
    assert!(
        !changed.is_empty() && changed.iter().all(|l| m.changed_lines.contains(l)),
        "{changed:?}"
    );
    assert_eq!(before.lines().count(), after.lines().count());

    let check = CamJob::new(&robot, &program(&out), &paper_frame(), &settings).check().unwrap();
    let arc = &check.operations[0].moves[0];
    assert!(arc.domains.is_empty(), "{:?}", arc.domains);
    assert!(arc.jumps.is_empty(), "{:?}", arc.jumps);
}

#[test]
fn plan_keeps_every_joint_within_its_limits() {
    let robot = TriMule::default();
    let plan = CamJob::new(&robot, &program(ARC), &paper_frame(), &CamSettings::default())
        .plan(true)
        .unwrap();
    assert_eq!(plan.limits.samples_in_violation, 0, "{:?}", plan.limits.violations.first());
    assert_eq!(plan.moves.len(), 1, "the lone retract point is a rapid, not a move");
    assert_eq!(plan.rapids, 1);
    let arc = &plan.moves[0];
    assert_eq!(arc.domains_corrected, 1);
    assert!(arc.min_feed_mm_s < 1.0, "the schedule slows down at the singular pass");
    // Measured against the programmed chords between the GOTOs, within the chord tolerance.
    assert!(arc.max_deviation_mm <= arc.tolerance.tip_mm, "{}", arc.max_deviation_mm);
    assert!(plan.within_tolerance());
    // Samples run at the control period without gaps.
    for w in plan.samples.windows(2) {
        assert!((w[1].0 - w[0].0 - 0.01).abs() < 1e-9, "{} -> {}", w[0].0, w[1].0);
    }
}

#[test]
fn check_judges_the_fit_against_the_tolerance_plan_holds() {
    // A zig-zag of 0.5 mm chords 0.01 mm apart: at micrometre tolerances the fit reaches its
    // cap of points per piece 1.66e-6 mm from the programmed path. `plan`'s verdict holds the
    // planned tip to the whole tolerance; check condemned the fit at half of it (issue 27).
    let mut csv = String::from("x,y,z,i,j,k\n");
    for n in 0..40 {
        csv.push_str(&format!("{},{},0,0.1,0,1\n", 0.5 * f64::from(n), 0.01 * f64::from(n % 2)));
    }
    let program = trimule::formats::read_cl_csv(csv.as_bytes()).unwrap();
    let robot = TriMule::default();
    let frame = trimule::cam::auto_placement(&robot, &program);
    for (tolerance_mm, beyond) in [(1.8e-6, None), (1e-6, Some("beyond 1e-6 mm and"))] {
        let within = beyond.is_none();
        let settings = CamSettings { chord_tolerance_mm: tolerance_mm, ..CamSettings::default() };
        let check = CamJob::new(&robot, &program, &frame, &settings).check().unwrap();
        let m = &check.operations[0].moves[0];
        let fit = m.fit_deviation.tip_mm;
        assert!(fit > 0.5 * tolerance_mm, "{tolerance_mm}: the fit {fit} is within its share");
        assert_eq!(m.fit_within_tolerance, within, "{tolerance_mm}: {fit}");
        assert_eq!(check.is_clean(), within, "{:?}", m.notes);
        // The note's figure reads against the number it is judged by.
        let noted = m.notes.iter().find(|n| n.contains("the fitted path leaves"));
        assert_eq!(noted.is_some(), !within, "{:?}", m.notes);
        assert!(beyond.is_none_or(|b| noted.is_some_and(|n| n.contains(b))), "{noted:?}");
    }
}
