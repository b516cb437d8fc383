//! Tool path, singular domains and their correction (Sec. 3, Eqs. 22-33), and the paper's
//! Section 4 case.

use nalgebra::{Unit, Vector3};
use proptest::prelude::*;
use trimule::paper::PAPER_FIGURES;
use trimule::path::{
    Correction, CorrectionMethod, CorrectionSettings, RotationAxisRule, ToolPath, correct_path,
    singular_domains,
};
use trimule::robot::precession_nutation;
use trimule::{PaperCase, Pose, Robot, TriMule};

/// A path whose Q moves along `drift` while the tool axis sweeps about `n0` with nutation
/// `nutation(t)` at precession `psi`, for `t` over `range` in `points` CAM points. Where the
/// nutation is zero and the drift too, the tool axis lies exactly on the singular axis.
fn sweep(
    n0: Vector3<f64>,
    rho: f64,
    psi: f64,
    drift: Vector3<f64>,
    range: (f64, f64),
    points: usize,
    nutation: impl Fn(f64) -> f64,
) -> Vec<Pose> {
    let n0 = Unit::new_normalize(n0);
    let d_w = TriMule::default().geometry().d_w;
    (0..points)
        .map(|k| {
            #[allow(clippy::cast_precision_loss)]
            let t = range.0 + (range.1 - range.0) * k as f64 / (points - 1) as f64;
            let r_q = rho * n0.into_inner() + t * drift;
            let w = precession_nutation(&n0, psi, nutation(t));
            Pose::from_unit(r_q + d_w * w.into_inner(), w)
        })
        .collect()
}

fn correct(poses: &[Pose], settings: &CorrectionSettings) -> (ToolPath, Correction) {
    let path = ToolPath::interpolate(poses).unwrap();
    let c = correct_path(&TriMule::default(), &path, settings).unwrap();
    (path, c)
}

/// Everything outside the rotated control points and their support is bit for bit unchanged.
fn assert_untouched_outside(path: &ToolPath, c: &Correction) {
    let before = path.axis_spline().control_points();
    let after = c.path.axis_spline().control_points();
    let modified = c.modified_control_points();
    for i in 0..before.len() {
        if !modified.contains(&i) {
            assert_eq!(before[i], after[i], "control point {i} changed");
        }
    }
    assert_eq!(path.tip_spline(), c.path.tip_spline(), "the tips must never change");
    let knots = path.axis_spline().knots();
    let (lo, hi) = (modified[0], *modified.last().unwrap());
    let (start, end) = (knots[lo], knots[hi + path.axis_spline().degree() + 1]);
    // The support is [start, end), except that the last control point also reaches u = 1.
    let last = before.len() - 1;
    let inside = |u: f64| u >= start && (u < end || (hi == last && u <= end));
    let mut outside = 0;
    for (b, a) in c.samples_before.iter().zip(&c.samples_after) {
        if !inside(b.u) {
            assert_eq!(b.pose, a.pose, "sample at u = {} changed", b.u);
            outside += 1;
        }
    }
    assert!(outside > 0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// A path built to cross its singular axis is detected and corrected: afterwards every
    /// sample is outside the cone, and nothing outside the rotated control points moved.
    #[test]
    fn a_crossing_is_found_and_removed(
        nx in -0.3..0.3f64, ny in -0.4..0.2f64, rho in 1000.0..1300.0f64,
        psi in 0.0..std::f64::consts::TAU, rate in 0.02..0.15f64, curve in -0.05..0.05f64,
        dx in -15.0..15.0f64, dy in -15.0..15.0f64, points in 20usize..60,
    ) {
        let poses = sweep(
            Vector3::new(nx, ny, 1.0), rho, psi, Vector3::new(dx, dy, 0.0), (-1.0, 1.0), points,
            |t| rate * t + curve * t * t,
        );
        let settings = CorrectionSettings { samples: 2000, ..CorrectionSettings::default() };
        let (path, c) = correct(&poses, &settings);
        prop_assert!(!c.domains.is_empty(), "no domain found, min eps {}", c.min_eps_before());
        prop_assert!(c.min_eps_before() <= settings.eps_threshold);
        prop_assert!(c.min_eps_after() > settings.eps_threshold);
        prop_assert!(c.samples_after.iter().all(|s| s.eps > settings.eps_threshold));
        assert_untouched_outside(&path, &c);
    }
}

#[test]
fn two_separate_crossings_give_two_domains() {
    // The nutation A sin(pi t) crosses zero at t = 0 and t = 1 with Q fixed.
    let poses =
        sweep(Vector3::new(0.1, -0.2, 1.0), 1100.0, 0.4, Vector3::zeros(), (-0.5, 1.5), 81, |t| {
            0.1 * (std::f64::consts::PI * t).sin()
        });
    let (path, c) = correct(&poses, &CorrectionSettings::default());
    assert_eq!(c.domains.len(), 2, "{:?}", c.domains);
    assert!((c.domains[0].u_d - 0.25).abs() < 0.02 && (c.domains[1].u_d - 0.75).abs() < 0.02);
    let first_pass: Vec<_> = c.rotations.iter().filter(|r| r.pass == 0).collect();
    assert_eq!(first_pass.len(), 2);
    assert!(first_pass[0].span.control_points.end() < first_pass[1].span.control_points.start());
    assert!(c.min_eps_after() > 1e-3);
    assert_untouched_outside(&path, &c);
}

#[test]
fn a_path_far_from_its_singular_axis_is_left_alone() {
    let poses = sweep(
        Vector3::new(0.0, -0.1, 1.0),
        1150.0,
        1.0,
        Vector3::new(5.0, 0.0, 0.0),
        (-1.0, 1.0),
        30,
        |t| 0.2 + 0.05 * t,
    );
    let (path, c) = correct(&poses, &CorrectionSettings::default());
    assert!(c.domains.is_empty() && c.rotations.is_empty());
    assert_eq!(c.path, path);
    assert_eq!(c.samples_before, c.samples_after);
}

#[test]
fn a_domain_at_the_start_of_the_path_rotates_the_first_control_points() {
    let poses =
        sweep(Vector3::new(0.0, -0.2, 1.0), 1100.0, 2.0, Vector3::zeros(), (0.0, 1.0), 30, |t| {
            0.08 * t
        });
    let (path, c) = correct(&poses, &CorrectionSettings::default());
    assert_eq!(c.domains.len(), 1);
    assert_eq!(c.domains[0].f, 0);
    let span = &c.rotations[0].span;
    assert_eq!((span.a, *span.control_points.start()), (3, 0));
    assert!(c.min_eps_after() > 1e-3);
    assert_untouched_outside(&path, &c);
}

#[test]
fn a_domain_at_the_end_of_the_path_stops_at_the_last_control_point() {
    let poses =
        sweep(Vector3::new(0.1, -0.1, 1.0), 1200.0, 0.7, Vector3::zeros(), (-1.0, 0.0), 30, |t| {
            0.08 * t
        });
    let (path, c) = correct(&poses, &CorrectionSettings::default());
    let span = &c.rotations[0].span;
    assert_eq!(span.b, 30, "b = n + 1 past the last knot");
    assert_eq!(*span.control_points.end(), 29);
    assert!(c.min_eps_after() > 1e-3);
    assert_untouched_outside(&path, &c);
}

#[test]
fn domains_with_overlapping_control_points_are_merged() {
    // The axis passes through n at t = -0.01 and comes back through it at t = +0.01, two
    // and a half knot spans later, leaving the cone in between.
    let poses = sweep(
        Vector3::new(0.0, -0.15, 1.0),
        1100.0,
        1.2,
        Vector3::zeros(),
        (-0.08, 0.08),
        21,
        |t| 20.0 * (t * t - 1e-4),
    );
    let path = ToolPath::interpolate(&poses).unwrap();
    let robot = TriMule::default();
    let samples = path.sample(&robot, 10_000).unwrap();
    assert_eq!(singular_domains(&samples, 1e-3).len(), 2);
    let c = correct_path(&robot, &path, &CorrectionSettings::default()).unwrap();
    assert_eq!(c.domains.len(), 2);
    assert_eq!(c.rotations.iter().filter(|r| r.pass == 0).count(), 1, "one merged rotation");
    let merged = &c.rotations[0].domain;
    assert_eq!((merged.f, merged.g), (c.domains[0].f, c.domains[1].g));
    assert!(c.min_eps_after() > 1e-3);
    assert_untouched_outside(&path, &c);
}

/// The paper's Section 4 case: the knot span and control points of Eq. 35, mu = d_w / |r_Q|
/// at the singular point, and the benefit of mu over the fixed-axis method of reference [8].
#[test]
fn papers_section4_case() {
    let robot = TriMule::default();
    let case = PaperCase::default();
    let path = case.tool_path().unwrap();
    let c = correct_path(&robot, &path, &CorrectionSettings::default()).unwrap();
    assert_eq!(c.domains.len(), 1);
    let d = c.domains[0];
    let first = &c.rotations[0];
    assert_eq!((first.span.a, first.span.b), (PAPER_FIGURES.a, PAPER_FIGURES.b));
    assert!((first.span.u_a - PAPER_FIGURES.u_a).abs() < 1e-12);
    assert!((first.span.u_b - PAPER_FIGURES.u_b).abs() < 1e-12);
    assert_eq!(c.modified_control_points(), (48..=53).collect::<Vec<_>>());

    // eps = |theta + (d_w + R_c) theta / |r_Q|| to first order: w turns by theta, n by
    // 1.35 theta the other way, so eps = 2.35 |theta| and the domain is
    // |theta| <= [eps]/2.35 = 0.0244 deg: f = 4976, g = 5024. The paper prints both
    // 0.042 deg (which is eps_w = [eps]/(1 + mu) in degrees) and u_f* = 0.4978 (0.022 deg);
    // neither follows from Table 1 and Eq. 34 (docs/conventions.md).
    let theta_bound = (1e-3 / 2.35f64).to_degrees();
    let theta_f = case.theta_of_tip(&c.samples_before[d.f].pose.tip()).to_degrees();
    let theta_g = case.theta_of_tip(&c.samples_before[d.g].pose.tip()).to_degrees();
    assert!((theta_f + theta_bound).abs() < 0.001 && (theta_g - theta_bound).abs() < 0.001);
    assert_eq!((d.f, d.g, d.d), (4976, 5024, 5000));
    assert!(d.eps_min < 1e-12);

    // At theta = 0, r_Q = (0, 0, 1000): mu = 0.35 and Eq. 33 gives s, since eps is ~0.
    assert!((first.mu - 0.35).abs() < 1e-9);
    assert_eq!(first.rule, RotationAxisRule::ToolAxisMotion);
    assert!((first.angle - 1e-3 / 1.35).abs() < 1e-15);
    assert!(c.min_eps_after() > 1e-3 && c.min_eps_after() < 1.01e-3);
    assert!((c.rotation_used() - 1e-3 / 1.35).abs() < 2e-6);

    // Reference [8]'s fixed-axis rule turns the tool by [eps] and overshoots to
    // eps = (1 + mu)[eps]: a 35 % larger surface error for nothing.
    let fixed = CorrectionSettings {
        method: CorrectionMethod::FixedSingularAxis,
        ..CorrectionSettings::default()
    };
    let c0 = correct_path(&robot, &path, &fixed).unwrap();
    assert_eq!(c0.rotations.len(), 1);
    assert!((c0.rotation_used() - 1e-3).abs() < 1e-15);
    assert!((c0.min_eps_after() - 1.35e-3).abs() < 1e-5, "{}", c0.min_eps_after());
}

/// The singular axis moves opposite to the tool axis, `mu` times as far (Eq. 25): with
/// `s = n x w / |n x w|`, `n x n_new = -mu eps_w cos(eps) s` to first order in `eps_w`.
#[test]
fn singular_axis_turns_back_by_mu_times_the_tool_axis() {
    let robot = TriMule::default();
    for (tip, axis) in [
        (Vector3::new(0.0, 1.0, 1350.0), Vector3::new(0.0, 0.0, 1.0)),
        (Vector3::new(100.0, -300.0, 1500.0), Vector3::new(0.1, -0.2, 1.0)),
    ] {
        let pose = Pose::new(tip, axis);
        let n = robot.singular_axis(&pose).unwrap();
        let w = pose.axis();
        let s = Unit::new_normalize(n.cross(&w));
        let eps = trimule::robot::cone_angle(&w, &n);
        let eps_w = 1e-7;
        let rotated = Pose::from_unit(tip, nalgebra::Rotation3::from_axis_angle(&s, eps_w) * w);
        let n_new = robot.singular_axis(&rotated).unwrap();
        let expected = -robot.mu(&pose) * eps_w * eps.cos() * s.into_inner();
        assert!((n.cross(&n_new) - expected).norm() < 1e-5 * expected.norm(), "{eps}");
        // ... so the angle between the axes grows by (1 + mu) eps_w (Eq. 26).
        let eps_new = trimule::robot::cone_angle(&rotated.axis(), &n_new);
        let growth = (eps_new - eps) / eps_w;
        assert!((growth - (1.0 + robot.mu(&pose) * eps.cos())).abs() < 1e-5, "{growth}");
    }
}

/// Without kept samples the correction scans in constant memory and reaches the same result.
#[test]
fn correction_without_samples_is_the_same_correction() {
    let robot = TriMule::default();
    let path = PaperCase::default().tool_path().unwrap();
    let kept = correct_path(&robot, &path, &CorrectionSettings::default()).unwrap();
    let lean = correct_path(
        &robot,
        &path,
        &CorrectionSettings { keep_samples: false, ..CorrectionSettings::default() },
    )
    .unwrap();
    assert!(lean.samples_before.is_empty() && lean.samples_after.is_empty());
    assert_eq!(lean.path, kept.path);
    assert_eq!(lean.rotations, kept.rotations);
    assert_eq!(lean.domains, kept.domains);
    assert_eq!(lean.min_eps_before(), kept.min_eps_before());
    assert_eq!(lean.min_eps_after(), kept.min_eps_after());
    let from_samples = kept.samples_after.iter().map(|s| s.eps).fold(f64::INFINITY, f64::min);
    assert_eq!(kept.min_eps_after(), from_samples);
}
