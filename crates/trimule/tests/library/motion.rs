//! Motion (Sec. 4): arc length, the trapezoidal feed profile, joint trajectories, limits,
//! the machining-error simulation, and the joint program.

use std::f64::consts::PI;

use nalgebra::{Unit, Vector3};
use proptest::prelude::*;
use trimule::formats::{JointProgram, ProgramSettings};
use trimule::motion::{
    ArcLength, FeedProfile, LimitKind, Periods, Trapezoid, check_joint_limits,
    constant_feed_motion, joint_trajectory, sample_times, simulate_machining,
};
use trimule::path::{CorrectionSettings, ToolPath, correct_path};
use trimule::robot::{Joint, Joints, precession_nutation};
use trimule::{PaperCase, Pose, Robot, TriMule};

#[test]
fn trapezoid_covers_the_path_at_the_feed_within_the_acceleration() {
    for (length, feed, accel, triangular) in
        [(174.532_925, 20.0, 200.0, false), (1.5, 20.0, 200.0, true)]
    {
        let p = Trapezoid::try_new(length, feed, accel).unwrap();
        let end = p.state_at(p.duration());
        assert!((end.s - length).abs() < 1e-9, "{end:?}");
        assert_eq!(end.feed, 0.0);
        let peak = if triangular { (accel * length).sqrt() } else { feed };
        assert!((p.peak_feed() - peak).abs() < 1e-12);
        // Sampled finely: s never goes back, feed never exceeds the peak, and the
        // acceleration between samples is bounded by A.
        let dt = 1e-4;
        let times = sample_times(&p, dt).unwrap();
        let states: Vec<_> = times.iter().map(|&t| p.state_at(t)).collect();
        let top = states.iter().map(|s| s.feed).fold(0.0, f64::max);
        assert!((top - peak).abs() < accel * dt + 1e-9);
        for w in states.windows(3) {
            assert!(w[1].s >= w[0].s);
            let a = (w[2].s - 2.0 * w[1].s + w[0].s) / (dt * dt);
            assert!(a.abs() <= accel * (1.0 + 1e-6), "{a}");
        }
        let cruise_feed = if triangular { 0.0 } else { feed };
        let expected = if triangular { 2.0 * peak / accel } else { length / feed + feed / accel };
        assert!((p.duration() - expected).abs() < 1e-12, "{cruise_feed}");
    }
}

#[test]
fn arc_length_of_circles_is_exact_to_1e_9() {
    // The paper's arc: 1000 mm at 10 degrees.
    let path = PaperCase::default().tool_path().unwrap();
    let arc = ArcLength::new(path.tip_spline()).unwrap();
    let exact = 1000.0 * 10f64.to_radians();
    assert!((arc.length() / exact - 1.0).abs() < 1e-9, "{}", arc.length());
    // A full circle of radius 50 mm through 3601 points.
    let points: Vec<Vector3<f64>> = (0..=3600)
        .map(|k| {
            let a = (f64::from(k) / 10.0).to_radians();
            Vector3::new(50.0 * a.cos(), 50.0 * a.sin(), 0.0)
        })
        .collect();
    let fit = trimule::spline::Interpolation::centripetal(&points, 3).unwrap();
    let curve = fit.fit(&points).unwrap();
    let circle = ArcLength::new(&curve).unwrap();
    let exact = 2.0 * PI * 50.0;
    assert!((circle.length() / exact - 1.0).abs() < 1e-9, "{} vs {exact}", circle.length());
    // s(u) and u(s) invert each other, to the 1e-8 mm of the table of u(s).
    for k in 0..=500 {
        let s = circle.length() * f64::from(k) / 500.0;
        assert!((circle.s_at(circle.u_at(s)) - s).abs() < 1e-8);
    }
}

/// The C axis turning through +-pi while the tool precesses about its singular axis is
/// continuous motion: unwrapped, it shows no jump.
#[test]
fn theta4_through_pi_is_not_a_jump() {
    let robot = TriMule::default();
    let n = Unit::new_normalize(Vector3::new(0.05, -0.15, 1.0));
    let r_q = 1150.0 * n.into_inner();
    let poses: Vec<Pose> = (0..=120)
        .map(|k| {
            let w = precession_nutation(&n, f64::from(k) * 2.0 * PI / 120.0, 0.3);
            Pose::from_unit(
                r_q + 350.0 * w.into_inner() + Vector3::new(0.0, f64::from(k) * 0.5, 0.0),
                w,
            )
        })
        .collect();
    let path = ToolPath::interpolate(&poses).unwrap();
    let arc = ArcLength::new(path.tip_spline()).unwrap();
    let profile = Trapezoid::try_new(arc.length(), 20.0, 200.0).unwrap();
    let trajectory = joint_trajectory(&robot, &path, &arc, &profile, 0.01).unwrap();
    assert!(trajectory.jumps.is_empty(), "{:?}", trajectory.jumps);
    let theta4: Vec<f64> = trajectory.joints().iter().map(|j| j[3]).collect();
    let span = theta4.iter().fold(f64::MIN, |a, &b| a.max(b))
        - theta4.iter().fold(f64::MAX, |a, &b| a.min(b));
    assert!(span > 1.5 * PI, "theta4 sweeps {span} rad");
    assert!(trajectory.largest_steps()[3] < 0.1);
}

/// The paper's Figs. 8 and 9: before the correction theta4 turns by pi and leg 1 by about a
/// hundred millimetres between two samples; after it no joint jumps and the simulated
/// deviation falls by more than an order of magnitude, but the joints still exceed their
/// limits at the constant feed.
#[test]
fn papers_figures_8_and_9() {
    let robot = TriMule::default();
    let path = PaperCase::default().tool_path().unwrap();
    let corrected = correct_path(&robot, &path, &CorrectionSettings::default()).unwrap().path;
    let run = |p: &ToolPath| {
        let run = constant_feed_motion(&robot, p, 20.0, 200.0, Periods::default()).unwrap();
        (run.trajectory, run.limits, run.simulation)
    };
    let (before, limits_before, sim_before) = run(&path);
    let (after, limits_after, sim_after) = run(&corrected);

    let step = before.largest_steps();
    assert!((step[3] - PI).abs() < 0.05, "theta4 {}", step[3]);
    assert!((80.0..150.0).contains(&step[0]), "q1 {}", step[0]);
    // Mirror symmetry in x: legs 2 and 3 stay equal and barely move.
    assert!(step[1] < 0.1 && (step[1] - step[2]).abs() < 1e-9);
    let jumped: Vec<Joint> = before.jumps.iter().map(|j| j.joint).collect();
    assert!(jumped.contains(&Joint::ALL[0]) && jumped.contains(&Joint::ALL[3]));
    assert!(before.jumps.iter().all(|j| j.index == before.jumps[0].index), "one crossing");

    assert!(after.jumps.is_empty(), "{:?}", after.jumps);
    assert!(after.largest_steps()[3] < 1.0);
    let (dev_before, dev_after) =
        (sim_before.max_tip_deviation().tip_mm, sim_after.max_tip_deviation().tip_mm);
    assert!(dev_before > 50.0 && dev_after * 10.0 < dev_before, "{dev_before} -> {dev_after}");

    assert!(limits_before.samples_in_violation > 0);
    assert!(
        limits_after.samples_in_violation > 0,
        "constant feed is still too fast near the singular axis"
    );
    assert!(limits_after.peaks[3].ratio() > 10.0);
}

/// Away from the singular axis the joints move smoothly, and the simulation's deviation is
/// only the chord error of linear joint interpolation between 10 ms samples.
#[test]
fn simulation_of_a_smooth_motion_stays_on_the_path() {
    let robot = TriMule::default();
    let poses: Vec<Pose> = (0..=40)
        .map(|k| {
            let t = f64::from(k);
            Pose::new(Vector3::new(2.0 * t, -150.0 + t, 1500.0), Vector3::new(0.2, 0.1, 1.0))
        })
        .collect();
    let path = ToolPath::interpolate(&poses).unwrap();
    let arc = ArcLength::new(path.tip_spline()).unwrap();
    let profile = Trapezoid::try_new(arc.length(), 20.0, 200.0).unwrap();
    let trajectory = joint_trajectory(&robot, &path, &arc, &profile, 0.01).unwrap();
    let sim = simulate_machining(&robot, &path, &arc, &trajectory, 0.001).unwrap();
    assert!(sim.max_tip_deviation().tip_mm < 1e-4, "{:?}", sim.max_tip_deviation());
    assert!(sim.max_axis_deviation() < 1e-6);
    // At the samples themselves FK reproduces the commanded tip.
    for (k, d) in sim.deviations.iter().step_by(10).enumerate() {
        assert!((d.tip - trajectory.samples[k].pose.tip()).norm() < 1e-8);
    }
    assert!(check_joint_limits(&trajectory.joints(), 0.01, robot.limits()).violations.is_empty());
}

#[test]
fn limit_check_reports_speed_and_acceleration_with_time_and_joint() {
    let limits = trimule::robot::trimule::LimitsConfig::default().to_joint_limits();
    // theta5 ramps at 2 rad/s for 3 periods, then stops.
    let joints: Vec<Joints> =
        [0.0, 0.02, 0.04, 0.06, 0.06].iter().map(|&a| Joints::default().with(4, a)).collect();
    let report = check_joint_limits(&joints, 0.01, &limits);
    let speed: Vec<_> = report.violations.iter().filter(|v| v.kind == LimitKind::Speed).collect();
    assert_eq!(speed.len(), 3);
    assert!(
        speed
            .iter()
            .all(|v| v.joint == Joint::ALL[4] && (v.value - 2.0).abs() < 1e-12 && v.limit == 1.3)
    );
    assert_eq!(speed[0].index, 1);
    assert!((speed[0].t - 0.01).abs() < 1e-15);
    let accel: Vec<_> = report.violations.iter().filter(|v| v.kind == LimitKind::Accel).collect();
    // Starting from rest at k = 0 and stopping at k = 3: 200 rad/s^2.
    assert_eq!(accel.iter().map(|v| v.index).collect::<Vec<_>>(), vec![0, 3]);
    assert!((report.peaks[4].accel - 200.0).abs() < 1e-9);
    assert_eq!(report.samples_in_violation, 4);
}

#[test]
fn joint_program_snapshot_and_read_back() {
    let joints = [
        Joints([846.324_699_6, 687.065_508_4, 687.065_508_4, PI, -0.115_384_1]),
        Joints([846.1, 687.0, 687.2, 3.0, -0.115]),
        Joints([846.1, 687.0, 687.2, 3.0, -0.115]),
    ];
    let samples = [(0.0, joints[0]), (0.01, joints[1]), (0.03, joints[2])];
    let header = ["trimule test (a header line)".to_owned(), "period 10 ms".to_owned()];
    let (robot, settings) = (trimule::TriMule::default(), ProgramSettings::default());
    let writer = JointProgram::new(robot.machine(), &settings);
    let program = writer.write(&samples, &header);
    insta::assert_snapshot!(program);
    let back = writer.parse(&program).unwrap();
    assert_eq!(back.len(), 1, "the standstill is a dwell, not a move");
    assert!((back[0].0 - 0.01).abs() < 1e-9);
    for (x, y) in joints[1].to_array().iter().zip(back[0].1.to_array()) {
        assert!((x - y).abs() < 1e-4, "{x} vs {y}");
    }
    let err = writer.parse("G01 U1 V2 W3 C4 F6000\n").unwrap_err();
    assert_eq!(err.to_string(), "line 1, column A: word missing from the block");
    let err = writer.parse("G01 U1 V2 W3 C4 A5\n").unwrap_err();
    assert_eq!(err.to_string(), "line 1, column F: an inverse-time block needs F above 0");
}

/// A wandering joint motion: smooth stretches, standstills and steps, on a 10 ms grid.
fn wandering_motion() -> impl Strategy<Value = Vec<(f64, Joints)>> {
    proptest::collection::vec((-2.0f64..2.0, 0u8..4), 2..120).prop_map(|steps| {
        let mut q = [800.0, 700.0, 700.0, 0.5, 0.1];
        let mut v = [0.0; 5];
        let mut out = vec![(0.0, Joints::from_array(q))];
        for (k, (kick, kind)) in steps.into_iter().enumerate() {
            match kind {
                0 => {} // standstill: nothing moves
                1 => v = [kick, -kick, 0.5 * kick, 0.01 * kick, -0.004 * kick],
                _ => {
                    for (x, dv) in v.iter_mut().zip([0.1, 0.05, -0.1, 0.001, 0.0005]) {
                        *x += kick * dv;
                    }
                }
            }
            if kind != 0 {
                for (x, dx) in q.iter_mut().zip(v) {
                    *x += dx;
                }
            }
            out.push(((k + 1) as f64 * 0.01, Joints::from_array(q)));
        }
        out
    })
}

proptest! {
    #[test]
    fn merged_program_keeps_every_sample_and_the_time(
        samples in wandering_motion(),
        tolerance in prop_oneof![Just(0.0), 0.0005f64..0.05],
    ) {
        let settings = ProgramSettings { merge_tolerance: tolerance, ..ProgramSettings::default() };
        let robot = trimule::TriMule::default();
        let writer = JointProgram::new(robot.machine(), &settings);
        let program = writer.write(&samples, &[]);
        let back = writer.parse(&program).unwrap();
        let total = samples.last().unwrap().0;
        // Every block ends on a sample, at that sample's time.
        let degrees = |j: &Joints| {
            let q = j.to_array();
            [q[0], q[1], q[2], q[3].to_degrees(), q[4].to_degrees()]
        };
        let mut knots = vec![(0.0, degrees(&samples[0].1))];
        let mut t_prog = 0.0;
        let mut moves = back.iter();
        for line in program.lines().filter(|l| l.contains(" G01 ") || l.contains(" G04 ")) {
            if let Some((_, p)) = line.split_once("G04 P") {
                t_prog += p.parse::<f64>().unwrap();
                let last = knots.last().unwrap().1;
                knots.push((t_prog, last));
            } else {
                let q = degrees(&moves.next().unwrap().1);
                t_prog += 60.0 / line.rsplit_once('F').unwrap().1.parse::<f64>().unwrap();
                knots.push((t_prog, q));
            }
        }
        // The blocks' times, dwells included, add up to the trajectory's.
        prop_assert!((t_prog - total).abs() < 1e-6, "{t_prog} vs {total}");
        // Every sample lies within the tolerance (plus the program's rounding) of the
        // time-linear interpolation between the knots around it.
        let slack = tolerance + 1e-4;
        for (t, j) in &samples {
            let q = degrees(j);
            let i = knots.iter().rposition(|k| k.0 <= t + 1e-6).unwrap();
            let (a, b) = (knots[i], knots[(i + 1).min(knots.len() - 1)]);
            let f = if b.0 > a.0 { ((t - a.0) / (b.0 - a.0)).clamp(0.0, 1.0) } else { 0.0 };
            for (d, x) in q.iter().enumerate() {
                let line = a.1[d] + f * (b.1[d] - a.1[d]);
                prop_assert!((line - x).abs() <= slack, "t {t} joint {d}: {line} vs {x}");
            }
        }
        if tolerance == 0.0 {
            // One block per sample.
            prop_assert_eq!(knots.len(), samples.len());
        }
    }
}

#[test]
fn robot_limits_are_the_papers() {
    let l = TriMule::default();
    assert_eq!(l.limits().speed, [250.0, 250.0, 250.0, 1.5, 1.3]);
    assert_eq!(l.limits().accel, [2000.0, 2000.0, 2000.0, 9.5, 7.8]);
}
