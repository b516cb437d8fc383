//! Inverse and forward kinematics of the TriMule against each other, against finite
//! differences, and against the paper's numbers (Sec. 2, Fig. 4, Fig. 10).

use std::f64::consts::PI;

use approx::assert_relative_eq;
use nalgebra::{SMatrix, Unit, Vector3};
use proptest::prelude::*;
use trimule::robot::PoseSlices;
use trimule::robot::trimule::{ForwardSettings, TriMuleConfig};
use trimule::robot::{Joints, KinematicsError, cone_angle, precession_nutation};
use trimule::{Pose, Robot, TriMule};

/// A pose whose singular axis is `n` with `|r_Q| = rho`, the tool at precession `psi` and
/// nutation `eps` about it (Eq. 16): Q stays put, so `n` does not move as `w` does.
fn pose_about_axis(n: &Unit<Vector3<f64>>, rho: f64, psi: f64, eps: f64) -> Pose {
    let w = precession_nutation(n, psi, eps);
    let r_q = rho * n.into_inner();
    Pose::from_unit(r_q + TriMule::default().geometry().d_w * w.into_inner(), w)
}

/// An angle in [-pi, pi).
pub(crate) fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 4000, max_global_rejects: 20_000, ..ProptestConfig::default() })]

    /// FK(IK(pose)) = pose to 1e-9 mm and 1e-12 rad over the task workspace, for tool axes
    /// from 0.1 degree (about twice the default cone [eps]) to 40 degrees off the singular
    /// axis. Closer to it see `forward_inverts_inverse_near_the_singular_axis`.
    #[test]
    fn forward_inverts_inverse(
        radial in 0.0..1.0f64, phi in 0.0..(2.0 * PI), z in 1000.0..1300.0f64,
        psi in 0.0..(2.0 * PI), eps_deg in 0.1..40.0f64,
    ) {
        let robot = TriMule::default();
        // Q spread uniformly over the workspace cylinder; P, d_v away, is kept if inside too.
        let ws = robot.workspace();
        let rho = ws.radius * radial.sqrt();
        let r_q = Vector3::new(rho * phi.cos(), rho * phi.sin() - ws.offset_y, z);
        let pose = pose_about_axis(&Unit::new_normalize(r_q), r_q.norm(), psi, eps_deg.to_radians());
        prop_assume!(robot.workspace().contains(&robot.wrist_centre(&pose).unwrap()));
        let ik = robot.inverse(&pose).unwrap();
        let fk = robot.forward(&ik.joints, &robot.home()).unwrap();
        prop_assert!((fk.pose.tip() - pose.tip()).norm() < 1e-9, "tip off by {:e}", (fk.pose.tip() - pose.tip()).norm());
        let angle = cone_angle(&fk.pose.axis(), &pose.axis());
        prop_assert!(angle < 1e-12, "axis off by {angle:e} rad");
        prop_assert!((fk.passive.q4 - ik.passive.q4).abs() < 1e-9);
        prop_assert!(fk.iterations <= 8, "{} iterations", fk.iterations);
        prop_assert!((ik.eps - eps_deg.to_radians()).abs() < 1e-12);
    }

    /// Near the singular axis the inverse is ill-conditioned: `v = n_perp / |n x w|` turns by
    /// rounding / sin(eps), so the round trip holds to a bound that grows like 1/eps
    /// (measured over 10^5 poses with eps from 1e-5 to 3e-3 rad: 2.5e-13/eps mm at the tip and
    /// 7e-16/eps rad in the axis).
    #[test]
    fn forward_inverts_inverse_near_the_singular_axis(
        radial in 0.0..0.8f64, phi in 0.0..(2.0 * PI), z in 1100.0..1200.0f64,
        psi in 0.0..(2.0 * PI), log_eps in -5.0..-2.5f64,
    ) {
        let robot = TriMule::default();
        let ws = robot.workspace();
        let rho = ws.radius * radial.sqrt();
        let r_q = Vector3::new(rho * phi.cos(), rho * phi.sin() - ws.offset_y, z);
        let eps = 10f64.powf(log_eps);
        let pose = pose_about_axis(&Unit::new_normalize(r_q), r_q.norm(), psi, eps);
        let ik = robot.inverse(&pose).unwrap();
        let fk = robot.forward(&ik.joints, &robot.home()).unwrap();
        prop_assert!((fk.pose.tip() - pose.tip()).norm() < 1e-9 + 1e-12 / eps.sin());
        prop_assert!(cone_angle(&fk.pose.axis(), &pose.axis()) < 1e-12 + 3e-15 / eps.sin());
    }

    /// A pose in the y0-z0 plane is mirror-symmetric in x0: legs 2 and 3 are equal.
    #[test]
    fn y0_z0_plane_gives_equal_legs_2_and_3(
        y in -700.0..300.0f64, z in 1300.0..1650.0f64, tilt in -0.6..0.6f64,
    ) {
        prop_assume!(tilt.abs() > 1e-3);
        let pose = Pose::new(Vector3::new(0.0, y, z), Vector3::new(0.0, tilt.sin(), tilt.cos()));
        let ik = TriMule::default().inverse(&pose);
        prop_assume!(ik.is_ok());
        let ik = ik.unwrap();
        prop_assert!((ik.joints[1] - ik.joints[2]).abs() < 1e-9 * ik.joints[1]);
        prop_assert!(ik.passive.theta2.abs() < 1e-12);
    }
}

/// The five-by-five Jacobians of IK and FK, each by central differences, are inverses: IK
/// and FK agree to first order, not only at the points tested by the round trip.
#[test]
fn inverse_jacobian_inverts_forward_jacobian() {
    let robot = TriMule::default();
    let n = Unit::new_normalize(Vector3::new(0.1, -0.3, 1.0));
    let pose = pose_about_axis(&n, 1150.0, 0.7, 0.2);
    let ik = robot.inverse(&pose).unwrap();
    let q0 = ik.joints.to_array();

    // Pose coordinates: tip (3) and the axis's two tangent components in a frame at w.
    let w0 = pose.axis().into_inner();
    let t1 = w0.cross(&Vector3::x()).normalize();
    let t2 = w0.cross(&t1);
    let coords = |p: &Pose| {
        let w = p.axis().into_inner();
        [p.tip().x, p.tip().y, p.tip().z, w.dot(&t1), w.dot(&t2)]
    };
    let pose_at = |c: [f64; 5]| {
        let w = w0 + c[3] * t1 + c[4] * t2;
        Pose::new(Vector3::new(c[0], c[1], c[2]), w)
    };
    let c0 = coords(&pose);
    let h = 1e-5;

    let mut j_fk = SMatrix::<f64, 5, 5>::zeros();
    for k in 0..5 {
        let mut plus = q0;
        let mut minus = q0;
        plus[k] += h;
        minus[k] -= h;
        let fp = robot.forward(&Joints::from_array(plus), &ik.passive).unwrap().pose;
        let fm = robot.forward(&Joints::from_array(minus), &ik.passive).unwrap().pose;
        let (cp, cm) = (coords(&fp), coords(&fm));
        for r in 0..5 {
            j_fk[(r, k)] = (cp[r] - cm[r]) / (2.0 * h);
        }
    }
    let mut j_ik = SMatrix::<f64, 5, 5>::zeros();
    for k in 0..5 {
        let mut plus = c0;
        let mut minus = c0;
        plus[k] += h;
        minus[k] -= h;
        let qp = robot.inverse(&pose_at(plus)).unwrap().joints.to_array();
        let qm = robot.inverse(&pose_at(minus)).unwrap().joints.to_array();
        for r in 0..5 {
            j_ik[(r, k)] = (qp[r] - qm[r]) / (2.0 * h);
        }
    }
    let product = j_ik * j_fk;
    assert_relative_eq!(product, SMatrix::<f64, 5, 5>::identity(), epsilon = 1e-5);
}

/// Fig. 10: `mu = d_w / sqrt(|r_P|^2 - d_v^2)` at the two extreme wrist centres.
#[test]
fn fig10_mu_extremes() {
    let robot = TriMule::default();
    let mu_max = robot.mu_at_wrist_centre(&Vector3::new(0.0, 0.0, 1000.0));
    let mu_min = robot.mu_at_wrist_centre(&Vector3::new(0.0, -790.0, 1400.0));
    assert!((mu_max - 0.3525).abs() < 5e-5, "{mu_max}");
    assert!((mu_min - 0.2183).abs() < 5e-5, "{mu_min}");
}

/// Near a singularity `mu = d_w / |r_Q|` and the wrist-centre form of Fig. 10 agree: at
/// `eps = 0`, `r_P` is `r_Q` plus `d_v` at right angles.
#[test]
fn mu_matches_wrist_centre_form_near_singularity() {
    let robot = TriMule::default();
    for (n, rho) in [(Vector3::new(0.0, 0.0, 1.0), 992.77), (Vector3::new(0.0, -0.5, 0.87), 1500.0)]
    {
        let pose = pose_about_axis(&Unit::new_normalize(n), rho, 0.3, 1e-7);
        let r_p = robot.wrist_centre(&pose).unwrap();
        let mu = robot.mu(&pose);
        assert_relative_eq!(mu, robot.geometry().d_w / rho, max_relative = 1e-12);
        assert_relative_eq!(mu, robot.mu_at_wrist_centre(&r_p), max_relative = 1e-6);
    }
}

/// Fig. 4's setting: as the tool axis crosses the singular axis n = (0.15, -0.15, 0.98),
/// theta4 turns through pi and the legs jump; away from it every joint moves smoothly.
#[test]
fn fig4_crossing_the_singular_axis_flips_theta4_and_jumps_the_legs() {
    let robot = TriMule::default();
    let n = Unit::new_normalize(Vector3::new(0.15, -0.15, 0.98));
    for psi_deg in [0.0, 45.0, 90.0, 135.0, 180.0] {
        let psi = f64::to_radians(psi_deg);
        let before = robot.inverse(&pose_about_axis(&n, 1000.0, psi, -1e-6)).unwrap();
        let after = robot.inverse(&pose_about_axis(&n, 1000.0, psi, 1e-6)).unwrap();
        // u = n x w / |n x w| reverses exactly; theta4 is measured in the limb frame, which
        // turns a little as P jumps by 2 d_v, so the C axis turns by pi less a few hundredths.
        let d_theta4 = wrap(after.joints[3] - before.joints[3]);
        assert!((d_theta4.abs() - PI).abs() < 0.05, "psi {psi_deg}: d theta4 = {d_theta4}");
        let leg_jump = (0..3)
            .map(|i| (after.joints.linear()[i] - before.joints.linear()[i]).abs())
            .fold(0.0, f64::max);
        assert!(leg_jump > 20.0, "psi {psi_deg}: legs jump only {leg_jump} mm");

        // The same 2e-6 rad step far from the singular axis barely moves anything.
        let a = robot.inverse(&pose_about_axis(&n, 1000.0, psi, 0.05 - 1e-6)).unwrap();
        let b = robot.inverse(&pose_about_axis(&n, 1000.0, psi, 0.05 + 1e-6)).unwrap();
        for (qa, qb) in a.joints.to_array().iter().zip(b.joints.to_array()) {
            assert!((qa - qb).abs() < 1e-3, "psi {psi_deg}: {qa} -> {qb}");
        }
    }
}

/// The tool axis exactly on the singular axis has no unique solution.
#[test]
fn exactly_singular_pose_is_an_error() {
    let robot = TriMule::default();
    let pose = Pose::new(Vector3::new(0.0, 0.0, 1350.0), Vector3::z());
    assert!(matches!(robot.inverse(&pose), Err(KinematicsError::Singular { .. })));
    let n = robot.singular_axis(&pose).unwrap();
    assert_eq!(cone_angle(&pose.axis(), &n), 0.0);
}

#[test]
fn bad_inputs_are_typed_errors() {
    assert_eq!(
        Pose::try_new(Vector3::new(f64::NAN, 0.0, 0.0), Vector3::z()),
        Err(KinematicsError::NonFinite { what: "the tool tip" })
    );
    assert_eq!(
        Pose::try_new(Vector3::zeros(), Vector3::new(0.0, f64::INFINITY, 1.0)),
        Err(KinematicsError::NonFinite { what: "the tool axis" })
    );
    assert_eq!(Pose::try_new(Vector3::zeros(), Vector3::zeros()), Err(KinematicsError::ZeroAxis));
    let robot = TriMule::default();
    // The tip so close to B4 that the wrist centre is nearer than e.
    let near = Pose::new(Vector3::new(0.0, 50.0, 400.0), Vector3::z());
    assert!(matches!(robot.inverse(&near), Err(KinematicsError::Unreachable { .. })));
    let joints = Joints::default().with(0, f64::NAN);
    assert!(matches!(
        robot.forward(&joints, &robot.home()),
        Err(KinematicsError::NonFinite { .. })
    ));
}

#[test]
fn forward_reports_iterations_and_residual_when_it_does_not_converge() {
    let config = TriMuleConfig {
        forward_kinematics: ForwardSettings { tolerance: 1e-10, max_iterations: 1 },
        ..TriMuleConfig::default()
    };
    let robot = TriMule::from_config(&config);
    let pose =
        pose_about_axis(&Unit::new_normalize(Vector3::new(0.3, -0.6, 1.0)), 1300.0, 1.0, 0.3);
    let ik = robot.inverse(&pose).unwrap();
    match robot.forward(&ik.joints, &robot.home()) {
        Err(KinematicsError::NotConverged { iterations, residual_mm }) => {
            assert_eq!(iterations, 1);
            assert!(residual_mm > 1e-10 && residual_mm.is_finite());
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
    // Seeded with the answer it takes no step at all.
    let exact = robot.forward(&ik.joints, &ik.passive).unwrap();
    assert_eq!(exact.iterations, 0);
    assert!(exact.residual_mm <= 1e-10);
}

#[test]
fn stroke_is_checked_leg_by_leg() {
    let robot = TriMule::default();
    let s = *robot.stroke();
    let ok = Joints::default()
        .with(0, s.leg_min)
        .with(1, s.leg_max)
        .with(2, 0.5 * (s.leg_min + s.leg_max));
    assert!(robot.check_stroke(&ok).is_ok());
    let long = ok.with(2, s.leg_max + 1.0);
    assert!(matches!(
        robot.check_stroke(&long),
        Err(KinematicsError::StrokeExceeded { leg: 3, .. })
    ));
}

/// The default stroke covers the task workspace with the tool within 40 degrees of its
/// singular axis, with 50 mm to spare (the claim made in `Stroke`'s documentation).
#[test]
fn default_stroke_covers_the_workspace() {
    let robot = TriMule::default();
    let ws = *robot.workspace();
    let s = *robot.stroke();
    let (mut lo, mut hi, mut count) = (f64::MAX, f64::MIN, 0);
    for ix in -12..=12 {
        for iy in -16..=16 {
            for iz in 0..=8 {
                let r_q = Vector3::new(
                    f64::from(ix) * 50.0,
                    f64::from(iy) * 50.0,
                    950.0 + f64::from(iz) * 50.0,
                );
                for ie in 1..=8 {
                    for ip in 0..8 {
                        let psi = f64::from(ip) * PI / 4.0;
                        let eps = f64::from(ie) * 5f64.to_radians();
                        let pose = pose_about_axis(&Unit::new_normalize(r_q), r_q.norm(), psi, eps);
                        let Ok(ik) = robot.inverse(&pose) else { continue };
                        if !ws.contains(&robot.wrist_centre(&pose).unwrap()) {
                            continue;
                        }
                        count += 1;
                        for q in ik.joints.linear() {
                            lo = lo.min(q);
                            hi = hi.max(q);
                        }
                    }
                }
            }
        }
    }
    assert!(count > 10_000, "{count}");
    assert!(lo - s.leg_min >= 45.0 && s.leg_max - hi >= 45.0, "legs {lo}..{hi}, stroke {s:?}");
}

/// The batch inverse gives the scalar inverse's answers, pose by pose, to a few ulp.
#[test]
fn batch_inverse_matches_the_scalar_inverse() {
    let robot = TriMule::default();
    let mut poses = Vec::new();
    for k in 0..2000 {
        let t = f64::from(k) / 2000.0;
        let r_q = Vector3::new(
            400.0 * (7.0 * t).sin(),
            -190.0 + 400.0 * (5.0 * t).cos(),
            1050.0 + 200.0 * t,
        );
        let pose = pose_about_axis(
            &Unit::new_normalize(r_q),
            r_q.norm(),
            13.0 * t,
            (0.01 + 29.0 * t).to_radians(),
        );
        poses.push(pose);
    }
    let column = |f: &dyn Fn(&Pose) -> f64| poses.iter().map(f).collect::<Vec<f64>>();
    let (x, y, z) = (column(&|p| p.tip().x), column(&|p| p.tip().y), column(&|p| p.tip().z));
    // Axes of other lengths are normalised, as Pose::try_new does.
    let (wx, wy, wz) = (
        column(&|p| 3.0 * p.axis().x),
        column(&|p| 3.0 * p.axis().y),
        column(&|p| 3.0 * p.axis().z),
    );
    let batch = robot.inverse_batch(PoseSlices::from_columns([&x, &y, &z, &wx, &wy, &wz])).unwrap();
    for (k, pose) in poses.iter().enumerate() {
        let s = robot.inverse(pose).unwrap();
        let expected = [
            s.joints[0],
            s.joints[1],
            s.joints[2],
            s.passive.q4,
            s.passive.theta1,
            s.passive.theta2,
            s.joints[3],
            s.joints[4],
            s.eps,
            s.mu,
        ];
        let got = [
            batch.q1[k],
            batch.q2[k],
            batch.q3[k],
            batch.q4[k],
            batch.theta1[k],
            batch.theta2[k],
            batch.theta4[k],
            batch.theta5[k],
            batch.eps[k],
            batch.mu[k],
        ];
        // Rounding in v = n_perp / |n x w| is amplified by 1 / sin(eps) near the singular axis.
        let tolerance = 1e-13 + 1e-15 / s.eps.sin();
        for (e, g) in expected.iter().zip(got) {
            assert!((e - g).abs() <= tolerance * e.abs().max(1.0), "pose {k}: {e} vs {g}");
        }
    }
    // The first failing pose is named with the scalar inverse's reason.
    let mut wz_bad = wz.clone();
    wz_bad[7] = f64::NAN;
    let err =
        robot.inverse_batch(PoseSlices::from_columns([&x, &y, &z, &wx, &wy, &wz_bad])).unwrap_err();
    assert_eq!(err.index, 7);
    assert_eq!(err.source, KinematicsError::NonFinite { what: "the tool axis" });
    let singular =
        PoseSlices { x: &[0.0], y: &[0.0], z: &[1350.0], wx: &[0.0], wy: &[0.0], wz: &[1.0] };
    assert!(matches!(
        robot.inverse_batch(singular).unwrap_err().source,
        KinematicsError::Singular { .. }
    ));
}

/// Poses in rows give `inverse_table`'s bits on their columns, on every kind of machine, with
/// axes of extreme lengths and a last block shorter than the lanes; and the first failing
/// row is named, whether it has no inverse or legs beyond the stroke.
#[test]
fn rows_give_the_bits_of_the_columns() {
    use trimule::Machine;
    use trimule::robot::table::DEFAULT_TABLE_AC_TOML;
    use trimule::robot::{PoseRows, inverse_rows, inverse_table};
    let n = 10_007;
    // Tips about `centre`, axes about `wz`'s direction, a few of extreme lengths.
    let rows_about = |centre: [f64; 3], wz: f64| {
        let mut rows = Vec::with_capacity(6 * n);
        for k in 0..n {
            let t = f64::from(u32::try_from(k).unwrap()) / 10_007.0;
            let scale = match k % 1000 {
                3 => 1e200,
                4 => 1e-300,
                _ => 1.0 + t,
            };
            rows.extend([
                centre[0] + 100.0 * (5.0 * t).sin(),
                centre[1] + 100.0 * (3.0 * t).cos(),
                centre[2] + 80.0 * t,
                scale * 0.2 * (7.0 * t).sin(),
                scale * 0.2 * (11.0 * t).cos(),
                scale * wz,
            ]);
        }
        rows
    };
    let columns_of = |rows: &[f64]| -> Vec<Vec<f64>> {
        (0..6).map(|c| rows.iter().skip(c).step_by(6).copied().collect()).collect()
    };
    let solve_rows = |machine: &Machine, rows: &[f64]| {
        let poses = PoseRows::new(rows).unwrap();
        let mut out = vec![vec![f64::NAN; poses.len()]; machine.inverse_columns().len()];
        let mut slices: Vec<&mut [f64]> = out.iter_mut().map(Vec::as_mut_slice).collect();
        inverse_rows(machine, poses, &mut slices).map(|()| out)
    };
    let solve_columns = |machine: &Machine, columns: &[Vec<f64>]| {
        let mut table = Vec::new();
        let poses = PoseSlices::from_columns(std::array::from_fn(|c| columns[c].as_slice()));
        inverse_table(machine, poses, &mut table).map(|()| table)
    };
    let machines = [
        (Machine::default(), rows_about([0.0, -100.0, 1320.0], 1.0)),
        (
            Machine::from_toml_str(DEFAULT_TABLE_AC_TOML).unwrap(),
            rows_about([10.0, 5.0, 20.0], -1.0),
        ),
    ];
    for (machine, rows) in &machines {
        let table = solve_columns(machine, &columns_of(rows)).unwrap();
        let out = solve_rows(machine, rows).unwrap();
        assert_eq!(out.len(), table.len());
        for (a, b) in out.iter().zip(&table) {
            assert!(a.iter().zip(b).all(|(p, q)| p.to_bits() == q.to_bits()));
        }
    }
    let rows = &machines[0].1;
    let machine = Machine::default();
    // Row 9000 is singular (the tool along r_Q), row 5000 beyond the legs' stroke.
    let mut bad = rows.clone();
    bad[6 * 9000..6 * 9001].copy_from_slice(&[0.0, 0.0, 1350.0, 0.0, 0.0, 1.0]);
    let singular = solve_rows(&machine, &bad).unwrap_err();
    assert_eq!(singular.index, 9000);
    assert!(matches!(singular.source, KinematicsError::Singular { .. }));
    bad[6 * 5000 + 2] = 5000.0;
    let err = solve_rows(&machine, &bad).unwrap_err();
    assert_eq!(err.index, 5000);
    assert!(matches!(err.source, KinematicsError::StrokeExceeded { .. }), "{err}");
    assert_eq!(solve_columns(&machine, &columns_of(&bad)).unwrap_err(), err);
    // Output columns of the wrong shape are refused.
    let mut short = [0.0; 3];
    let poses = PoseRows::new(rows).unwrap();
    assert!(inverse_rows(&machine, poses, &mut [&mut short[..]]).is_err());
}
