//! `check`'s exit 0 is a promise: a program `check` passes, `plan` plans with the same
//! settings, every sample within the joint limits and the planned tip, by forward kinematics
//! of the joints, within the chord tolerance of the programmed path. Held on the generated
//! shapes of `shapes.rs` (issue 27): the reduced cases of the issue, and a property test over
//! zig-zag rasters, corners, spirals, helices, arcs, repeated points, tool-axis flips and tiny
//! moves between rapids.

use std::ops::ControlFlow;
use std::sync::atomic::{AtomicUsize, Ordering};

use proptest::prelude::*;
use trimule::cam::{CamJob, PlanSummary, auto_placement, path_segments};
use trimule::formats::{ClProgram, ProgramOptions, ProgramSettings, parse_clsf};
use trimule::path::ProgrammedPath;
use trimule::robot::{Joints, Robot, WorkpieceFrame};
use trimule::{CamSettings, TriMule};

use crate::shapes::{
    Feature, ShapeProgram, roughing_program, shape_program, spiral_ramp_program, stepover_program,
};

/// What a program came to: `check`'s verdict, and `plan`'s when check passed.
#[derive(Debug)]
enum Outcome {
    /// `check` found problems: no promise is made.
    Refused,
    /// `check` passed and `plan` planned it cleanly.
    Planned { samples: usize, largest_deviation_mm: f64 },
}

/// Checks `text`, and plans it when check passes: the promise's failures are errors.
fn promise(text: &str, settings: &CamSettings) -> Result<Outcome, String> {
    let program = parse_clsf(text.as_bytes())
        .and_then(|p| p.program(&ProgramOptions::default()))
        .map_err(|e| format!("unreadable: {e}"))?;
    let robot = TriMule::default();
    let frame = auto_placement(&robot, &program);
    let job = CamJob::new(&robot, &program, &frame, settings);
    let check = job.check().map_err(|e| format!("check failed: {e}"))?;
    if !check.is_clean() {
        return Ok(Outcome::Refused);
    }
    let mut samples: Vec<(f64, Joints)> = Vec::new();
    let blocks = ProgramSettings::default();
    let summary = job
        .plan_streamed(false, Some(&blocks), &mut |window| {
            samples.extend_from_slice(window.new_samples());
            ControlFlow::Continue(())
        })
        .map_err(|e| format!("check passed, plan failed: {e}"))?;
    if !summary.is_clean() {
        return Err(format!("check passed, plan is not clean: {}", verdict(&summary)));
    }
    let largest_deviation_mm = tip_deviation_by_forward_kinematics(
        &robot, &program, &frame, settings, &summary, &samples,
    )?;
    Ok(Outcome::Planned { samples: samples.len(), largest_deviation_mm })
}

/// Why a plan is not clean, in its own words.
fn verdict(summary: &PlanSummary) -> String {
    let mut why = summary.shortfalls();
    if summary.limits.samples_in_violation > 0 {
        why.push(format!(
            "{} samples over a limit: {:?}",
            summary.limits.samples_in_violation,
            summary.limits.violations.first()
        ));
    }
    if summary.samples_out_of_reach > 0 {
        why.push(format!("{} samples out of reach", summary.samples_out_of_reach));
    }
    why.join("; ")
}

/// The largest distance, by forward kinematics of the planned joints at every sample of a
/// cutting stretch and halfway between consecutive samples (the joints interpolated as the
/// controller does), from the programmed path of the stretch's move; an error when it
/// exceeds the move's chord tolerance.
fn tip_deviation_by_forward_kinematics(
    robot: &TriMule,
    program: &ClProgram,
    frame: &WorkpieceFrame,
    settings: &CamSettings,
    summary: &PlanSummary,
    samples: &[(f64, Joints)],
) -> Result<f64, String> {
    let segments = path_segments(program, frame, settings).map_err(|e| e.to_string())?;
    let mut largest = 0.0_f64;
    for m in &summary.moves {
        let pieces: Vec<_> = segments
            .iter()
            .filter(|s| (s.operation, s.move_index) == (m.operation, m.move_index))
            .filter_map(|s| s.programmed().ok().flatten())
            .flat_map(|p| p.pieces().to_vec())
            .collect();
        let path = ProgrammedPath::new(pieces).map_err(|e| e.to_string())?;
        let inside: Vec<&(f64, Joints)> = samples
            .iter()
            .filter(|(t, _)| *t >= m.start_t - 1e-9 && *t <= m.end_t + 1e-9)
            .collect();
        let mut seed = robot.home();
        let mut previous: Option<Joints> = None;
        for (_, joints) in inside {
            let mut at = vec![*joints];
            if let Some(p) = previous {
                at.insert(0, p.lerp(joints, 0.5));
            }
            for j in at {
                let solution = robot.forward(&j, &seed).map_err(|e| e.to_string())?;
                seed = solution.passive;
                let distance = path.nearest(&solution.pose.tip(), 0..path.pieces().len()).distance;
                largest = largest.max(distance);
                if distance > m.tolerance.tip_mm * (1.0 + 1e-9) {
                    return Err(format!(
                        "lines {}-{}: the tip by forward kinematics is {distance} mm from the programmed path, beyond {} mm",
                        m.first_line, m.last_line, m.tolerance.tip_mm
                    ));
                }
            }
            previous = Some(*joints);
        }
    }
    Ok(largest)
}

fn planned(text: &str) -> (usize, f64) {
    match promise(text, &CamSettings::default()) {
        Ok(Outcome::Planned { samples, largest_deviation_mm }) => (samples, largest_deviation_mm),
        Ok(Outcome::Refused) => panic!("check refused the program:\n{text}"),
        Err(e) => panic!("{e}\n{text}"),
    }
}

#[test]
fn a_stepover_of_any_width_between_two_lines_is_planned() {
    // The reduced case failed at 0.1 mm and passed at 0.12 mm.
    for stepover in [0.001, 0.0033, 0.05, 0.1, 0.12, 1.0, 10.0] {
        let (samples, deviation) = planned(&stepover_program(stepover));
        assert!(samples > 50 && deviation <= 0.01, "{stepover}: {samples} {deviation}");
    }
}

#[test]
fn a_spiral_ramp_written_as_a_polyline_is_held_within_the_tolerance() {
    // A fit a hair over half the tolerance condemned this ramp (0.0050 mm against 0.005).
    for segment_deg in [3.0, 15.0, 30.0] {
        planned(&spiral_ramp_program(2.0, 1.0, 3.0, segment_deg));
    }
}

#[test]
fn a_roughing_program_with_micro_segments_between_its_fillets_is_planned() {
    planned(&roughing_program(3));
}

#[test]
fn a_tool_axis_turning_within_microns_is_planned_at_a_millisecond() {
    // The C axis at its speed limit over a plateau between grid points, a hair over it: the
    // local time scaling crawled a sample a round and gave up (the property test's case).
    let program = ShapeProgram {
        features: vec![Feature::AxisFlips { count: 3, spacing: 0.00491, flip_deg: 7.5, every: 1 }],
        gap: 5.0,
        rapids: false,
        feed: 31.6,
        tilt_deg: 0.0,
    };
    let periods = trimule::motion::Periods::for_control(1e-3);
    let settings = CamSettings { periods, ..CamSettings::default() };
    let text = shape_program(&program);
    match promise(&text, &settings) {
        Ok(Outcome::Planned { .. }) => {}
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_corner_over_micrometre_segments_is_held_at_a_sub_micrometre_tolerance() {
    // A chord between 10 ms samples cut a 14 degree turn over a 5 um segment by 3.7e-4 mm
    // at 1 % of the feed, the slowest plan went, against 3e-4 mm: check passed, plan did not
    // (the property test's case at tolerances below a micrometre). At 0.8 % it holds.
    let program = ShapeProgram {
        features: vec![
            Feature::Corners {
                turns_deg: vec![0.0, 14.013_805, 0.0, 0.0],
                lengths: vec![0.020_211, 0.005_190_6, 1.0, 1.0],
                tilt_deg: 29.79,
            },
            Feature::TinyMoves { count: 1, length: 1.0 },
        ],
        gap: 5.0,
        rapids: false,
        feed: 8642.7,
        tilt_deg: 28.39,
    };
    let text = shape_program(&program);
    for tolerance in [3e-4, 1e-4] {
        let settings = CamSettings { chord_tolerance_mm: tolerance, ..CamSettings::default() };
        match promise(&text, &settings) {
            Ok(Outcome::Planned { largest_deviation_mm, .. }) => {
                assert!(largest_deviation_mm <= tolerance, "{largest_deviation_mm}");
            }
            other => panic!("{tolerance}: {other:?}\n{text}"),
        }
    }
}

#[test]
fn the_joint_program_keeps_a_sub_micrometre_tolerance_on_a_tiny_move() {
    // Blocks merged within --program-tolerance took the tip 1.4e-4 mm from the planned
    // samples of a 3 um move after the four rounds of lowering, against 1e-4 mm: the merge
    // now goes on to a block per sample, which the program runs exactly.
    let text = "FEDRAT/MMPM,15496.0710\nRAPID\nGOTO/0,0,2,0,0,1\nGOTO/0,0,0\nGOTO/0.000003,0,0\n\
END-OF-PATH\n";
    let settings = CamSettings { chord_tolerance_mm: 1e-4, ..CamSettings::default() };
    match promise(text, &settings) {
        Ok(Outcome::Planned { largest_deviation_mm, .. }) => {
            assert!(largest_deviation_mm <= 1e-4, "{largest_deviation_mm}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_tool_axis_sweeping_back_over_a_plateau_is_planned_at_a_millisecond() {
    // The local time scaling left the A axis 0.16 % over its acceleration after its 16
    // rounds ("the robot cannot follow the path there"); check had passed. The whole stretch
    // slowed by the square of the excess holds it (the property test's case at 1 um).
    let program = ShapeProgram {
        features: vec![Feature::Sweep { length: 0.5, points: 15, sweep_deg: 37.74 }],
        gap: 5.0,
        rapids: false,
        feed: 31.62,
        tilt_deg: 17.79,
    };
    let text = shape_program(&program);
    let mut settings = CamSettings { chord_tolerance_mm: 0.001, ..CamSettings::default() };
    settings.periods = trimule::motion::Periods::for_control(1e-3);
    match promise(&text, &settings) {
        Ok(Outcome::Planned { .. }) => {}
        other => panic!("{other:?}\n{text}"),
    }
    // Faster, at 0.1 um: followed at its 1 ms samples alone, the plan passed a tip 1.0045e-4
    // mm off halfway between two (by forward kinematics); followed every 0.5 ms it holds.
    let fast = ShapeProgram { feed: 14_889.5, ..program };
    let text = shape_program(&fast);
    settings.chord_tolerance_mm = 1e-4;
    match promise(&text, &settings) {
        Ok(Outcome::Planned { largest_deviation_mm, .. }) => {
            assert!(largest_deviation_mm <= 1e-4, "{largest_deviation_mm}");
        }
        other => panic!("{other:?}\n{text}"),
    }
}

/// One feature of a generated program.
fn feature() -> impl Strategy<Value = Feature> {
    // Lengths from 1 um to 10 mm, evenly in their logarithm.
    let small = || (-3.0..1.0f64).prop_map(|e| 10f64.powf(e));
    let long = || (-3.0..2.0f64).prop_map(|e| 10f64.powf(e));
    let turn = || prop_oneof![Just(0.0), Just(90.0), Just(180.0), 0.0..180.0f64];
    prop_oneof![
        (2..8usize, (-1.0..2.0f64).prop_map(|e| 10f64.powf(e)), small(), any::<bool>()).prop_map(
            |(passes, length, stepover, arcs)| Feature::Raster { passes, length, stepover, arcs }
        ),
        (proptest::collection::vec((turn(), long()), 2..6), 0.0..30.0f64).prop_map(
            |(segments, tilt_deg)| {
                let (turns_deg, lengths) = segments.into_iter().unzip();
                Feature::Corners { turns_deg, lengths, tilt_deg }
            }
        ),
        (0.2..50.0f64, 0.0..5.0f64, 0.3..2.0f64, 0.5..45.0f64, 0.0..0.8f64).prop_map(
            |(radius, pitch, turns, segment_deg, shrink)| Feature::Spiral {
                radius,
                pitch,
                turns,
                segment_deg,
                shrink
            }
        ),
        ((-3.0..3.0f64).prop_map(|e| 10f64.powf(e)), 1.0..360.0f64, 0.0..10.0f64)
            .prop_map(|(radius, sweep_deg, drop)| Feature::Arc { radius, sweep_deg, drop }),
        (2..6usize, small(), prop_oneof![Just(0.0), Just(1e-10), Just(1e-7), Just(1e-4)])
            .prop_map(|(count, spacing, jitter)| Feature::Repeated { count, spacing, jitter }),
        (3..8usize, small(), 1.0..60.0f64, 1..3usize).prop_map(
            |(count, spacing, flip_deg, every)| Feature::AxisFlips {
                count,
                spacing,
                flip_deg,
                every
            }
        ),
        (1..4usize, (-6.0..0.0f64).prop_map(|e| 10f64.powf(e)))
            .prop_map(|(count, length)| Feature::TinyMoves { count, length }),
        (0.5..40.0f64, 2..60usize, 1.0..45.0f64)
            .prop_map(|(length, points, sweep_deg)| Feature::Sweep { length, points, sweep_deg }),
        // Polylines turning by less than a corner, with micro-segments.
        (proptest::collection::vec((0.0..25.0f64, small()), 3..12), 0.0..30.0f64).prop_map(
            |(segments, tilt_deg)| {
                let (turns_deg, lengths) = segments.into_iter().unzip();
                Feature::Corners { turns_deg, lengths, tilt_deg }
            }
        ),
    ]
}

fn shapes() -> impl Strategy<Value = ShapeProgram> {
    (
        proptest::collection::vec(feature(), 1..4),
        5.0..30.0f64,
        any::<bool>(),
        (1.5..4.3f64).prop_map(|e| 10f64.powf(e)),
        prop_oneof![Just(0.0), 0.0..40.0f64],
    )
        .prop_map(|(features, gap, rapids, feed, tilt_deg)| ShapeProgram {
            features,
            gap,
            rapids,
            feed,
            tilt_deg,
        })
}

/// The control period and the chord tolerance, the defaults most often.
fn settings() -> impl Strategy<Value = CamSettings> {
    let period = prop_oneof![6 => Just(0.01), 2 => Just(0.004), 1 => Just(0.001)];
    let tolerance = prop_oneof![6 => Just(0.01), 2 => Just(0.002), 1 => Just(0.03)];
    (period, tolerance).prop_map(|(control, chord_tolerance_mm)| {
        let defaults = CamSettings::default();
        CamSettings {
            // As the commands take them: followed at least twice a control period.
            periods: trimule::motion::Periods::for_control(control),
            chord_tolerance_mm,
            ..defaults
        }
    })
}

fn config() -> ProptestConfig {
    let cases = std::env::var("TRIMULE_SHAPE_CASES").ok().and_then(|c| c.parse().ok());
    ProptestConfig {
        cases: cases.unwrap_or(24),
        failure_persistence: None,
        rng_algorithm: proptest::test_runner::RngAlgorithm::ChaCha,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x0027_5a9e),
        ..ProptestConfig::default()
    }
}

#[test]
fn a_program_check_passes_is_planned_within_the_limits_and_the_tolerance() {
    let (planned, refused) = (AtomicUsize::new(0), AtomicUsize::new(0));
    let mut runner = proptest::test_runner::TestRunner::new(config());
    let result = runner.run(&(shapes(), settings()), |(program, settings)| {
        let text = shape_program(&program);
        match promise(&text, &settings) {
            Ok(Outcome::Planned { .. }) => planned.fetch_add(1, Ordering::Relaxed),
            Ok(Outcome::Refused) => refused.fetch_add(1, Ordering::Relaxed),
            Err(e) => {
                let (period, tolerance) = (settings.periods.control, settings.chord_tolerance_mm);
                let e = format!("{e}\n{program:?}\nperiod {period}, tolerance {tolerance}\n{text}");
                return Err(TestCaseError::fail(e));
            }
        };
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let (planned, refused) = (planned.into_inner(), refused.into_inner());
    eprintln!("{planned} programs planned, {refused} refused by check");
    // The promise is held on programs check passes: most of them must be.
    assert!(planned >= 2 * refused, "{planned} planned, {refused} refused");
}
