//! Tool path, singular domains and their correction (Sec. 3, Eqs. 22-33), and the paper's
//! Section 4 case.

use nalgebra::{Unit, Vector3};
use proptest::prelude::*;
use trimule::paper::PAPER_FIGURES;
use trimule::path::{
    Correction, CorrectionMethod, CorrectionSettings, RotationAxisRule, ToolPath, correct_path,
    find_singular_domains, singular_domains,
};

use crate::crossings;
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

    // At theta = 0, r_Q = (0, 0, 1000): mu = 0.35, and s follows the relative motion (Eq. 33
    // for a moving n), since the located minimum of eps is ~0. The minimal rule turns once, to
    // [eps] (1 + 2 10^-3) / (1 + mu), the chord of that angle.
    assert!((first.mu - 0.35).abs() < 1e-9);
    assert_eq!(first.rule, RotationAxisRule::RelativeMotion);
    assert_eq!(c.rotations.len(), 1);
    let aim = 1.002e-3 / 1.35;
    assert!((first.angle - aim).abs() < 1e-9, "{}", first.angle);
    assert!(c.min_eps_after() > 1.001e-3 && c.min_eps_after() < 1.0021e-3, "{}", c.min_eps_after());
    assert!((c.max_axis_change() - first.angle).abs() < 1e-12);

    // The paper's rule: Eq. 26 exactly, 5.4e-11 rad short of [eps], then the check's pass
    // turns by the shortfall to the same place.
    let eq26 = CorrectionSettings {
        method: CorrectionMethod::VariableSingularAxis,
        ..CorrectionSettings::default()
    };
    let p = correct_path(&robot, &path, &eq26).unwrap();
    assert!((p.rotations[0].angle - 1e-3 / 1.35).abs() < 1e-15);
    assert!(p.pass_min_eps[0] < 1e-3 && p.pass_min_eps[0] > 1e-3 - 1e-10, "{:?}", p.pass_min_eps);
    assert_eq!(p.rotations.len(), 2);
    assert!((p.max_axis_change() - c.max_axis_change()).abs() < 1e-9);

    // Reference [8]'s fixed-axis rule turns the tool by [eps] and overshoots to
    // eps = (1 + mu)[eps]: a 35 % larger surface error for nothing.
    let fixed = CorrectionSettings {
        method: CorrectionMethod::FixedSingularAxis,
        ..CorrectionSettings::default()
    };
    let c0 = correct_path(&robot, &path, &fixed).unwrap();
    assert_eq!(c0.rotations.len(), 1);
    assert!((c0.max_axis_change() - 1e-3).abs() < 1e-12);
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

/// The correction on the generated family of crossings (`crossings.rs`): arcs in random
/// planes (R_c 100 to 2000 mm), lines with a sweeping axis and the singular axis moving at up
/// to 60 degrees to it, out-and-back pairs 0.5 to 5 spans apart, grazes at 0.5 to 0.999 [eps],
/// crossings anywhere (first and last spans included) on 20 to 800 points. Each is checked
/// independently ([`crossings::verdict`]: 50 samples per knot span plus every local minimum
/// refined): `correct_path` clears every domain, `eps >= [eps]` everywhere, the tips are
/// bit for bit the same, and the largest change of the tool axis is at most 1.05 Eq. 26's
/// `eps_w` at a crossing (for a pair whose passes lie on both sides of `n`, plus the far
/// pass's offset, which a rotation of the control points the passes share must add:
/// [`crossings::Verdict::straddle`]), below `eps_w` for a graze with the minimal rule.
///
/// 12 cases by default; `TRIMULE_FAMILY_CASES=10000 cargo test --release -p trimule --test
/// library family` runs the full set, 10^4-point paths included. The seed is fixed.
fn check_case(spec: &crossings::Spec, method: CorrectionMethod) -> Result<(), TestCaseError> {
    let path = ToolPath::interpolate(&spec.poses()).unwrap();
    let settings = CorrectionSettings {
        samples: 10_000usize.max(2 * (spec.points - 1)),
        method,
        keep_samples: false,
        ..CorrectionSettings::default()
    };
    let c = correct_path(&TriMule::default(), &path, &settings)
        .map_err(|e| TestCaseError::fail(format!("{e}")))?;
    prop_assert!(!c.domains.is_empty(), "no domain found");
    prop_assert!(c.unresolved.is_empty(), "left {:?}", c.unresolved);
    let v = crossings::verdict(&path, &c.path);
    prop_assert!(v.tips_unchanged);
    prop_assert!(v.eps_min_after >= crossings::EPS, "{v:?}");
    let ratio = v.axis_change / v.eps_w();
    let straddle = v.straddle(spec);
    if spec.is_crossing() || method != CorrectionMethod::Minimal {
        prop_assert!(ratio <= 1.05 + straddle, "ratio {ratio}: {v:?}");
    } else {
        prop_assert!(ratio < 1.0, "graze turned by {ratio} eps_w: {v:?}");
    }
    // What the correction reports is what the curve shows.
    prop_assert!((c.max_axis_change() - v.axis_change).abs() <= 1e-3 * v.axis_change, "{v:?}");
    Ok(())
}

fn family_config() -> ProptestConfig {
    let cases = std::env::var("TRIMULE_FAMILY_CASES").ok().and_then(|c| c.parse().ok());
    ProptestConfig {
        cases: cases.unwrap_or(12),
        failure_persistence: None,
        rng_algorithm: proptest::test_runner::RngAlgorithm::ChaCha,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x1200_c055),
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(family_config())]

    #[test]
    fn family(x in proptest::array::uniform12(0.0..1.0f64), paper in 0.0..1.0f64) {
        let dense = std::env::var("TRIMULE_FAMILY_CASES").is_ok();
        let spec = crossings::Spec::from_unit(&x, dense);
        let method =
            if paper < 0.25 { CorrectionMethod::VariableSingularAxis } else { CorrectionMethod::Minimal };
        check_case(&spec, method)?;
    }
}

/// A dense path (10^4 CAM points, 0.03 mm apart), which the default run of [`family`] leaves
/// out; the full run has them of every kind. About 25 s in the debug profile:
/// `cargo test --release -p trimule --test library -- --ignored a_dense_path`.
#[test]
#[ignore = "a 10^4-point path checked at 50 samples per span; run with --ignored"]
fn a_dense_path() {
    let mut spec = crossings::Spec::from_unit(
        &[0.5, 0.5, 0.5, 0.9, 0.5, 0.3, 0.3, 0.5, 0.2, 0.9, 0.5, 0.5],
        false,
    );
    assert_eq!(spec.kind, crossings::Kind::Line);
    spec.points = 10_000;
    spec.at_span = 4321.37;
    check_case(&spec, CorrectionMethod::Minimal).unwrap();
}

/// The paper's arc with the crossing moved off the sampling grid by a fraction of a sample:
/// the same rotation at every phase (the first example turned by 2 to 9 eps_w).
#[test]
fn a_crossing_between_samples_is_corrected_the_same_way() {
    let robot = TriMule::default();
    let mut angles = Vec::new();
    for phase in [0.0, 0.13, 0.5, 0.77, 0.999] {
        let mut case = PaperCase::default();
        case.central_angle *= 1.0 + phase * 1e-4 / 0.5;
        let path = case.tool_path().unwrap();
        let c = correct_path(&robot, &path, &CorrectionSettings::default()).unwrap();
        assert!(c.unresolved.is_empty() && c.min_eps_after() > 1.001e-3);
        angles.push(c.max_axis_change());
    }
    for a in &angles {
        assert!((a - angles[0]).abs() < 1e-3 * angles[0], "{angles:?}");
    }
}

/// A graze at 0.995 [eps] is turned by what it needs, not by Eq. 26's eps_w.
#[test]
fn a_graze_is_turned_only_as_far_as_it_needs() {
    let spec = crossings::Spec {
        graze: Some(0.995),
        ..crossings::Spec::from_unit(
            &[0.1, 0.5, 0.5, 0.9, 0.5, 0.3, 0.3, 0.5, 0.2, 0.5, 0.5, 0.5],
            false,
        )
    };
    assert_eq!(spec.kind, crossings::Kind::Arc);
    let path = ToolPath::interpolate(&spec.poses()).unwrap();
    let c = correct_path(&TriMule::default(), &path, &CorrectionSettings::default()).unwrap();
    let v = crossings::verdict(&path, &c.path);
    assert!(v.eps_min_before > 0.99e-3 && v.eps_min_before < 1e-3, "{v:?}");
    // (1.002 - 0.995) [eps] / (1 + mu): under 1 % of Eq. 26's eps_w.
    assert!(v.axis_change < 0.01 * v.eps_w(), "{v:?}");
    assert!(v.eps_min_after >= 1.001e-3);
}

/// Case 1946 of the family's measurement (`examples/crossing_family.rs`, seed 2026): an
/// out-and-back pair 0.8 spans apart in the first spans, whose two passes are one minimum of
/// one domain. Its track curves, and on the side it bends toward, clearing the minimum does
/// not clear its neighbours: pushed there, it took a refinement and 1.067 eps_w. The whole
/// track is predicted, so both rules push it to the side it bends away from.
#[test]
fn a_curved_track_is_pushed_to_the_side_it_bends_away_from() {
    let mut numbers = crossings::Numbers(2026);
    let spec = (0..=1946).map(|_| numbers.spec(false)).last().unwrap();
    assert_eq!((spec.kind, spec.points), (crossings::Kind::Pair, 55));
    let path = ToolPath::interpolate(&spec.poses()).unwrap();
    for method in [CorrectionMethod::Minimal, CorrectionMethod::VariableSingularAxis] {
        let settings = CorrectionSettings { method, keep_samples: false, ..Default::default() };
        let c = correct_path(&TriMule::default(), &path, &settings).unwrap();
        assert_eq!((c.domains.len(), c.unresolved.len()), (1, 0));
        if method == CorrectionMethod::Minimal {
            assert!(c.rotations.iter().all(|r| r.pass == 0), "{:?}", c.rotations);
        }
        let v = crossings::verdict(&path, &c.path);
        assert!(v.eps_min_after >= crossings::EPS, "{v:?}");
        assert!(v.axis_change < 1.02 * v.eps_w(), "{method:?}: {v:?}");
    }
}

/// The detection finds a domain between samples however sparse they are, and only there.
#[test]
fn detection_between_samples_is_guaranteed() {
    let robot = TriMule::default();
    let path = PaperCase::default().tool_path().unwrap();
    for m in [3, 7, 20, 101, 1000] {
        let (domains, min_eps) = find_singular_domains(&robot, &path, m, 1e-3).unwrap();
        assert_eq!(domains.len(), 1, "m = {m}");
        assert!((domains[0].u_d - 0.5).abs() < 1e-8 && min_eps < 1e-9, "m = {m}: {domains:?}");
        // A cone a little narrower than the graze of a corrected path finds nothing.
        let c = correct_path(&robot, &path, &CorrectionSettings::default()).unwrap();
        let (none, _) = find_singular_domains(&robot, &c.path, m, 1.0015e-3).unwrap();
        assert!(none.is_empty(), "m = {m}");
    }
}

/// A domain that needs more than the rotation limit is left as it was and reported; the
/// other domain of the path is still corrected.
#[test]
fn a_domain_that_cannot_be_cleared_is_left_and_the_others_corrected() {
    // Crossings at t = 0 and t = 1 (u = 0.25 and 0.75) with Q moving along n, from
    // |r_Q| = 1100 to 700 mm: mu = 0.32 and 0.5, so they need 0.76 and 0.67 [eps].
    let n0 = Vector3::new(0.1, -0.2, 1.0);
    let drift = -400.0 * n0.normalize();
    let poses =
        sweep(n0, 1100.0, 0.4, drift, (-0.5, 1.5), 81, |t| 0.1 * (std::f64::consts::PI * t).sin());
    let path = ToolPath::interpolate(&poses).unwrap();
    let robot = TriMule::default();
    let c = correct_path(&robot, &path, &CorrectionSettings::default()).unwrap();
    assert_eq!(c.domains.len(), 2);
    // Limit the rotation to 0.72 [eps]: the first crossing is left, the second corrected.
    let limited = CorrectionSettings { max_rotation: 0.72, ..CorrectionSettings::default() };
    let l = correct_path(&robot, &path, &limited).unwrap();
    assert_eq!(l.unresolved.len(), 1, "{:?}", l.unresolved);
    let left = l.unresolved[0];
    assert!((left.u_d - c.domains[0].u_d).abs() < 1e-6, "{left:?}");
    // Its control points are as they were; the other domain is corrected.
    let knots = path.axis_spline().knots();
    let span = trimule::path::covering_knot_span(knots, 3, left.u_f, left.u_g);
    for i in span.control_points.clone() {
        assert_eq!(
            path.axis_spline().control_points()[i],
            l.path.axis_spline().control_points()[i]
        );
    }
    assert!(!l.rotations.is_empty());
    assert!(l.rotations.iter().all(|r| r.angle <= 0.72e-3));
    assert!(l.min_eps_after() < 1e-9 && l.max_axis_change() > 0.6e-3);
}

/// Case 2624 of the family's measurement (seed 2026): a pair whose two passes lie on
/// different control points of one merged run, on opposite sides of `n`. One rotation of the
/// run carried one pass across `n` (1.062 eps_w with either rule); the run is turned in two
/// parts, each pass to its own side: below `eps_w` with the minimal rule, Eq. 26's `eps_w`
/// exactly with the paper's.
#[test]
fn a_pair_on_both_sides_of_the_singular_axis_is_turned_in_parts() {
    let mut numbers = crossings::Numbers(2026);
    let spec = (0..=2624).map(|_| numbers.spec(false)).last().unwrap();
    assert_eq!(spec.kind, crossings::Kind::Pair);
    let path = ToolPath::interpolate(&spec.poses()).unwrap();
    for (method, most) in
        [(CorrectionMethod::Minimal, 0.95), (CorrectionMethod::VariableSingularAxis, 1.0 + 1e-6)]
    {
        let settings = CorrectionSettings { method, keep_samples: false, ..Default::default() };
        let c = correct_path(&TriMule::default(), &path, &settings).unwrap();
        assert!(c.unresolved.is_empty());
        let first: Vec<_> = c.rotations.iter().filter(|r| r.pass == 0).collect();
        // Two parts of one run, side by side, turned about different axes.
        assert_eq!(first.len(), 2, "{method:?}: {first:?}");
        assert_eq!(first[0].span.control_points.end() + 1, *first[1].span.control_points.start());
        assert!(first[0].s.dot(&first[1].s) < 0.9, "{method:?}: {first:?}");
        let v = crossings::verdict(&path, &c.path);
        assert!(v.eps_min_after >= crossings::EPS, "{v:?}");
        assert!(
            v.axis_change <= most * v.eps_w(),
            "{method:?}: {} eps_w",
            v.axis_change / v.eps_w()
        );
    }
}

/// The family's case that a rigid rotation cannot do better on (found by the 10^4-case run,
/// shrunk): the interpolated track of a pair passes `n` six times within three knot spans,
/// on both sides, closer together than the control points, so any rotation of them moves
/// the passes together and the far one (0.2 [eps] from `n`) is carried across: 1.19 eps_w
/// when this was written, within the pair's allowance.
#[test]
fn a_track_that_zigzags_across_the_singular_axis_is_pushed_as_a_whole() {
    let x = [
        0.8799047612702101,
        0.4825549855950861,
        0.6086280511961201,
        0.0,
        0.0,
        0.0,
        0.0,
        0.8404214470721341,
        0.5085790793594006,
        0.17081150834386882,
        0.8150497433747403,
        0.6741197395366259,
    ];
    let spec = crossings::Spec::from_unit(&x, true);
    assert_eq!((spec.kind, spec.points), (crossings::Kind::Pair, 70));
    for method in [CorrectionMethod::Minimal, CorrectionMethod::VariableSingularAxis] {
        check_case(&spec, method).unwrap();
    }
    let path = ToolPath::interpolate(&spec.poses()).unwrap();
    let c = correct_path(&TriMule::default(), &path, &CorrectionSettings::default()).unwrap();
    let v = crossings::verdict(&path, &c.path);
    assert!(v.far_pass_before > 0.15e-3 && v.eps_min_before < 0.02e-3, "{v:?}");
    let ratio = v.axis_change / v.eps_w();
    assert!(ratio <= 1.05 + v.straddle(&spec), "{ratio}: {v:?}");
}
