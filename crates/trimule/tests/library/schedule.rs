//! The joint-limited feed schedule (TOPP-RA): optimality on cases with known answers, and the
//! paper's corrected arc within every joint limit.

use trimule::motion::{
    ArcLength, FeedProfile, GridPoint, Periods, ScheduleLimits, ScheduleSettings, run_motion,
    schedule_feed, time_optimal_schedule,
};
use trimule::path::{CorrectionSettings, ToolPath, correct_path};
use trimule::{PaperCase, Robot, TriMule};

fn grid(
    length: f64,
    step: f64,
    dq: impl Fn(f64) -> [f64; 5],
    ddq: impl Fn(f64) -> [f64; 5],
) -> Vec<GridPoint> {
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let n = (length / step).round() as usize;
    (0..=n)
        .map(|k| {
            #[allow(clippy::cast_precision_loss)]
            let s = length * k as f64 / n as f64;
            GridPoint { s, dq: dq(s), ddq: ddq(s) }
        })
        .collect()
}

/// The paper's arc after the correction of Sec. 3, and its arc length.
fn corrected_paper_arc() -> (TriMule, ToolPath, ArcLength) {
    let robot = TriMule::default();
    let path = correct_path(
        &robot,
        &PaperCase::default().tool_path().unwrap(),
        &CorrectionSettings::default(),
    )
    .unwrap()
    .path;
    let arc = ArcLength::new(path.tip_spline()).unwrap();
    (robot, path, arc)
}

const FREE: ScheduleLimits =
    ScheduleLimits { speed: [1e9; 5], accel: [1e9; 5], feed: 20.0, path_accel: 200.0 };

/// With only the feed and path acceleration limits the optimum is the trapezoid (and the
/// triangle for a short path).
#[test]
fn feed_limits_alone_give_the_trapezoid() {
    for (length, expected) in
        [(100.0, 100.0 / 20.0 + 20.0 / 200.0), (1.0, 2.0 * (1.0f64 / 200.0).sqrt())]
    {
        let g = grid(length, length / 4000.0, |_| [0.3, 0.0, 0.0, 0.0, 0.0], |_| [0.0; 5]);
        let schedule = time_optimal_schedule(&g, &FREE).unwrap();
        assert!(
            (schedule.duration() / expected - 1.0).abs() < 1e-3,
            "{} vs {expected}",
            schedule.duration()
        );
        let feeds = schedule.feeds();
        let top = feeds.iter().copied().fold(0.0, f64::max);
        assert!(top <= 20.0 + 1e-9);
        assert_eq!((feeds[0], feeds[feeds.len() - 1]), (0.0, 0.0));
    }
}

/// A joint whose speed limit binds on a known stretch: `q' = 1` on `[40, 60]` with a 5 mm/s
/// limit makes the feed drop from 20 to 5 mm/s there, braking and speeding up at A.
#[test]
fn one_joint_speed_limit_binding_on_a_stretch() {
    let limits = ScheduleLimits { speed: [5.0, 1e9, 1e9, 1e9, 1e9], ..FREE };
    let g = grid(
        100.0,
        0.005,
        |s| if (40.0..=60.0).contains(&s) { [1.0, 0.0, 0.0, 0.0, 0.0] } else { [0.0; 5] },
        |_| [0.0; 5],
    );
    let schedule = time_optimal_schedule(&g, &limits).unwrap();
    // Accelerate 0 -> 20 (0.1 s, 1 mm), cruise, brake 20 -> 5 (0.075 s, 0.9375 mm), 20 mm
    // at 5 mm/s (4 s), speed up 5 -> 20, cruise, brake to rest.
    let cruise = (40.0 - 1.0 - 0.9375) / 20.0;
    let expected = 2.0 * (0.1 + cruise + 0.075) + 20.0 / 5.0;
    assert!(
        (schedule.duration() / expected - 1.0).abs() < 1e-3,
        "{} vs {expected}",
        schedule.duration()
    );
    assert!((schedule.min_feed_between(40.0, 60.0) - 5.0).abs() < 1e-9);
    assert!((schedule.min_feed_between(10.0, 30.0) - 20.0).abs() < 1e-9);
}

/// A joint acceleration limit acting through the path's curvature in joint space,
/// `|q'' s-dot^2| <= a` with `q' = 0`, caps the feed at `sqrt(a / |q''|)`.
#[test]
fn joint_acceleration_through_curvature_caps_the_feed() {
    let limits = ScheduleLimits { accel: [1e9, 1e9, 1e9, 9.0, 1e9], ..FREE };
    let g = grid(50.0, 0.01, |_| [0.0; 5], |_| [0.0, 0.0, 0.0, 0.25, 0.0]);
    let schedule = time_optimal_schedule(&g, &limits).unwrap();
    let cap = (9.0f64 / 0.25).sqrt();
    let expected = 50.0 / cap + cap / 200.0;
    assert!((schedule.duration() / expected - 1.0).abs() < 1e-3);
}

#[test]
fn bad_grids_and_limits_are_errors() {
    let g = grid(10.0, 1.0, |_| [0.0; 5], |_| [0.0; 5]);
    assert!(time_optimal_schedule(&g[..1], &FREE).is_err());
    let mut unordered = g.clone();
    unordered.swap(2, 3);
    assert!(time_optimal_schedule(&unordered, &FREE).is_err());
    assert!(time_optimal_schedule(&g, &ScheduleLimits { feed: 0.0, ..FREE }).is_err());
    let mut nan = g;
    nan[4].dq[1] = f64::NAN;
    assert!(time_optimal_schedule(&nan, &FREE).is_err());
}

/// The paper's corrected arc: sampled at 10 ms, the scheduled motion keeps every joint within
/// its limits, reaches F away from the singular pass, and the 1 ms simulation stays within
/// the paper's 0.05 mm.
#[test]
fn papers_corrected_arc_within_every_limit() {
    let (robot, path, arc) = corrected_paper_arc();
    let (schedule, grid) =
        schedule_feed(&robot, &path, &arc, &ScheduleSettings::default()).unwrap();
    let run = run_motion(&robot, &path, &arc, &schedule, Periods::default()).unwrap();
    assert_eq!(
        run.limits.samples_in_violation,
        0,
        "{:?}",
        &run.limits.violations[..run.limits.violations.len().min(3)]
    );
    assert!(run.trajectory.jumps.is_empty());
    // The C axis is what binds: it runs at its speed limit (less the 1 % planning margin).
    assert!(run.limits.peaks[3].ratio() > 0.98);
    let l = arc.length();
    assert!((schedule.min_feed_between(5.0, 30.0) - 20.0).abs() < 1e-9);
    assert!((schedule.min_feed_between(l - 30.0, l - 5.0) - 20.0).abs() < 1e-9);
    assert!(
        schedule.min_feed_between(1.0, l - 1.0) < 1.0,
        "it must slow down at the singular pass"
    );
    assert!(run.simulation.max_tip_deviation().tip_mm <= 0.05);
    assert!(grid.len() > 1000);

    // Planned at the full limits, the 10 ms samples exceed them by the discretisation only:
    // at most 1 %.
    let full = ScheduleSettings { limit_fraction: 1.0, ..ScheduleSettings::default() };
    let (fast, _) = schedule_feed(&robot, &path, &arc, &full).unwrap();
    let run_full = run_motion(&robot, &path, &arc, &fast, Periods::default()).unwrap();
    for peak in run_full.limits.peaks {
        assert!(peak.ratio() <= 1.01, "{peak:?}");
    }
    assert!(fast.duration() <= schedule.duration());
    assert!(robot.limits().speed[3] == 1.5);
}

/// A grid too coarse for the singular pass lets the 10 ms samples exceed the limits; the
/// check at the control period refines it there until they do not.
#[test]
fn the_check_at_the_control_period_refines_a_coarse_grid() {
    let (robot, path, arc) = corrected_paper_arc();
    let coarse = ScheduleSettings {
        angle_resolution_rad: 0.05,
        leg_resolution_mm: 2.0,
        max_step_mm: 1.0,
        ..ScheduleSettings::default()
    };
    let unchecked = ScheduleSettings { check_period: None, ..coarse };
    let (schedule, grid) = schedule_feed(&robot, &path, &arc, &unchecked).unwrap();
    let run = run_motion(&robot, &path, &arc, &schedule, Periods::default()).unwrap();
    assert!(run.limits.samples_in_violation > 0, "the coarse grid should miss the peak");
    let (checked, refined) = schedule_feed(&robot, &path, &arc, &coarse).unwrap();
    let run = run_motion(&robot, &path, &arc, &checked, Periods::default()).unwrap();
    assert_eq!(run.limits.samples_in_violation, 0);
    assert!(refined.len() > grid.len());
}

/// A joint that stops and turns back mid-path (a dynamic singularity: `q' = 0` with `q'' != 0`,
/// where its acceleration is `q'' s-dot^2` whatever the path acceleration): the tool passes it
/// at `s-dot^2 = a / |q''|`, and comes to rest nowhere inside the path. Collocation alone let
/// the greedy pass arrive above that and brake to rest within one segment, wherever the zero
/// fell between grid points.
#[test]
fn a_joint_turning_back_is_passed_at_its_acceleration_limit_without_a_stop() {
    let limits =
        ScheduleLimits { speed: [100.0; 5], accel: [1.0; 5], feed: 20.0, path_accel: 200.0 };
    for offset in [0.0, 0.013, 0.031, 0.05, 0.077] {
        // q4 = (s - s0)^2 / 2 about s0 = 10 + offset, on a grid of 0.1 mm.
        let s0 = 10.0 + offset;
        let g = grid(20.0, 0.1, |s| [0.0, 0.0, 0.0, s - s0, 0.0], |_| [0.0, 0.0, 0.0, 1.0, 0.0]);
        let schedule = time_optimal_schedule(&g, &limits).unwrap();
        let feeds = schedule.feeds();
        // Around the turn, away from the start and stop (where the joint's own acceleration
        // holds the ramps back).
        let around: Vec<f64> = g
            .iter()
            .zip(&feeds)
            .filter(|(p, _)| (p.s - s0).abs() <= 3.0)
            .map(|(_, &f)| f)
            .collect();
        let lowest = around.iter().copied().fold(f64::INFINITY, f64::min);
        // q4'' x <= 1 holds everywhere: x <= 1, feed <= 1; at the turn it binds.
        assert!(lowest > 0.9 && lowest <= 1.0 + 1e-9, "offset {offset}: lowest {lowest}");
        assert!(feeds.iter().all(|&f| f <= 1.0 + 1e-9), "offset {offset}");
    }
}

/// A joint turning back where its `q''` changes steeply across the zero of `q'`
/// (`q'' = 1 + 0.9 tanh(20 (s - s0))`, from 0.1 to 1.9, 1 at the zero, six times over within
/// a 0.1 mm segment): the grid point before the zero, where `q''` is small, is not held to
/// what the larger `q''` of the point after it allows (as it was when each point took the
/// larger of the two), and at the zero the tool passes near
/// `s-dot^2 = a / |q''(s0)|` (`x` is linear between grid points; `q''` at the zero is
/// estimated linearly between them, 11 % over at most here; with each point's own `q''`
/// alone, 36 %).
#[test]
fn a_joint_turning_back_under_a_changing_curvature_is_held_by_its_own() {
    let limits =
        ScheduleLimits { speed: [100.0; 5], accel: [1.0; 5], feed: 20.0, path_accel: 200.0 };
    let k = 20.0;
    for offset in [0.0, 0.013, 0.031, 0.05, 0.077] {
        let s0 = 10.0 + offset;
        let dq = |s: f64| [0.0, 0.0, 0.0, (s - s0) + 0.9 / k * (k * (s - s0)).cosh().ln(), 0.0];
        let ddq = |s: f64| [0.0, 0.0, 0.0, 1.0 + 0.9 * (k * (s - s0)).tanh(), 0.0];
        let g = grid(20.0, 0.1, dq, ddq);
        let schedule = time_optimal_schedule(&g, &limits).unwrap();
        let x: Vec<f64> = schedule.feeds().iter().map(|f| f * f).collect();
        // The grid points either side of the zero.
        let after = g.partition_point(|p| p.s <= s0);
        let before = after - 1;
        let w = (s0 - g[before].s) / (g[after].s - g[before].s);
        let at_zero = x[before] + w * (x[after] - x[before]);
        // The larger q'' after the zero would have held the point before it to this.
        let neighbours = 1.0 / ddq(g[after].s)[3];
        assert!(at_zero <= 1.15 / ddq(s0)[3], "offset {offset}: x {at_zero} at the zero");
        assert!(x[before] > 1.2 * neighbours, "offset {offset}: x {} before", x[before]);
        // No stop inside the path.
        assert!(x[1..x.len() - 1].iter().all(|&x| x > 0.01), "offset {offset}");
    }
}
