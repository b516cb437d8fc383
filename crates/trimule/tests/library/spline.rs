//! B-splines (Eqs. 17-21): interpolation, derivatives, the banded solve.

use approx::assert_relative_eq;
use nalgebra::{DMatrix, DVector, Vector3};
use proptest::prelude::*;
use trimule::spline::{
    BSpline, Interpolation, SplineError, averaged_knots, centripetal_parameters,
};

fn points_strategy(min: usize, max: usize) -> impl Strategy<Value = Vec<Vector3<f64>>> {
    // Steps of at least 0.01 in x keep consecutive points apart.
    prop::collection::vec((0.01..5.0f64, -3.0..3.0f64, -3.0..3.0f64), min..max).prop_map(|steps| {
        let mut p = Vector3::zeros();
        steps
            .into_iter()
            .map(|(dx, y, z)| {
                p += Vector3::new(dx, y, z);
                p
            })
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The interpolant passes through every data point at its parameter (Eq. 21).
    #[test]
    fn interpolant_passes_through_every_point(points in points_strategy(4, 60), degree in 1usize..=5) {
        prop_assume!(points.len() > degree);
        let fit = Interpolation::centripetal(&points, degree).unwrap();
        let curve = fit.fit(&points).unwrap();
        let scale = points.iter().map(|p| p.norm()).fold(1.0, f64::max);
        for (u, p) in fit.params().iter().zip(&points) {
            prop_assert!((curve.evaluate(*u) - p).norm() < 1e-10 * scale);
        }
    }

    /// Basis functions are non-negative and sum to one (partition of unity).
    #[test]
    fn basis_is_a_partition_of_unity(points in points_strategy(8, 30), u in 0.0..=1.0f64) {
        let fit = Interpolation::centripetal(&points, 3).unwrap();
        let curve = fit.fit(&points).unwrap();
        let n = curve.basis_functions(curve.find_span(u), u);
        prop_assert!(n.iter().all(|&b| b >= -1e-15));
        prop_assert!((n.iter().sum::<f64>() - 1.0).abs() < 1e-14);
    }
}

/// The first and second derivative curves agree with central differences of the curve.
#[test]
fn derivatives_agree_with_finite_differences() {
    let points: Vec<_> = (0..25)
        .map(|k| {
            let t = f64::from(k) * 0.3;
            Vector3::new(10.0 * t, 5.0 * t.sin(), (0.5 * t).cos())
        })
        .collect();
    let curve = Interpolation::centripetal(&points, 3).unwrap().fit(&points).unwrap();
    let d1 = curve.derivative().unwrap();
    let d2 = d1.derivative().unwrap();
    let h = 1e-5;
    for k in 1..100 {
        let u = f64::from(k) / 100.0;
        let fd1 = (curve.evaluate(u + h) - curve.evaluate(u - h)) / (2.0 * h);
        assert_relative_eq!(d1.evaluate(u), fd1, max_relative = 1e-6, epsilon = 1e-6);
        let fd2 = (d1.evaluate(u + h) - d1.evaluate(u - h)) / (2.0 * h);
        assert_relative_eq!(d2.evaluate(u), fd2, max_relative = 1e-5, epsilon = 1e-4);
    }
}

/// The banded elimination gives the same control points as a dense LU of the full
/// collocation matrix.
#[test]
fn banded_solve_agrees_with_dense_solve() {
    for count in [4, 5, 9, 17, 40] {
        let points: Vec<_> = (0..count)
            .map(|k| {
                let t = f64::from(k);
                Vector3::new(t + 0.3 * (t * 1.7).sin(), (t * 0.9).cos(), 0.1 * t * t)
            })
            .collect();
        let fit = Interpolation::centripetal(&points, 3).unwrap();
        let curve = fit.fit(&points).unwrap();
        let n = points.len();
        let mut dense = DMatrix::zeros(n, n);
        for (k, &u) in fit.params().iter().enumerate() {
            let span = curve.find_span(u);
            let basis = curve.basis_functions(span, u);
            for r in 0..=3 {
                dense[(k, span - 3 + r)] = basis[r];
            }
        }
        let lu = dense.lu();
        for c in 0..3 {
            let rhs = DVector::from_iterator(n, points.iter().map(|p| p[c]));
            let expected = lu.solve(&rhs).unwrap();
            for i in 0..n {
                assert!((curve.control_points()[i][c] - expected[i]).abs() < 1e-10, "n = {n}");
            }
        }
    }
}

/// Equal chords give uniform parameters and, for p = 3, knots `u_i = (i - 2)/n` (Eq. 19): the
/// paper's Section 4 knots `u_51 = 0.49`, `u_53 = 0.51` for n = 100.
#[test]
fn equal_chords_give_the_papers_knots() {
    let points: Vec<_> = (0..=100)
        .map(|k| {
            let theta = f64::to_radians(-5.0 + 0.1 * f64::from(k));
            Vector3::new(0.0, 1000.0 * theta.sin(), 1000.0 * theta.cos())
        })
        .collect();
    let u = centripetal_parameters(&points).unwrap();
    for (k, value) in u.iter().enumerate() {
        #[allow(clippy::cast_precision_loss)]
        let expected = k as f64 / 100.0;
        assert!((value - expected).abs() < 1e-12);
    }
    let knots = averaged_knots(&u, 3).unwrap();
    assert_eq!(knots.len(), 105);
    assert!((knots[51] - 0.49).abs() < 1e-12 && (knots[53] - 0.51).abs() < 1e-12);
}

/// Eq. 19 knot by knot: on 2 x 10^5 equally spaced parameters `k / n` every averaged knot
/// is `(i - 2) / n` to within an ulp (a running sum drifts to 1.6e-12 by the end).
#[test]
fn averaged_knots_do_not_drift_along_long_paths() {
    let n = 200_000_u32;
    let u: Vec<f64> = (0..=n).map(|k| f64::from(k) / f64::from(n)).collect();
    let knots = averaged_knots(&u, 3).unwrap();
    for (i, &knot) in knots.iter().enumerate().take(n as usize + 1).skip(4) {
        #[allow(clippy::cast_precision_loss)]
        let exact = (i - 2) as f64 / f64::from(n);
        assert!((knot - exact).abs() <= 2.3e-16, "knot {i}: {knot} for {exact}");
    }
}

#[test]
fn bad_data_gets_typed_errors() {
    let p = |x: f64| Vector3::new(x, 0.0, 0.0);
    assert_eq!(
        Interpolation::centripetal(&[p(0.0), p(1.0), p(2.0)], 3).unwrap_err(),
        SplineError::TooFewPoints { count: 3, needed: 4 }
    );
    assert_eq!(
        Interpolation::centripetal(&[p(0.0), p(1.0), p(1.0), p(2.0)], 3).unwrap_err(),
        SplineError::DuplicatePoint { index: 2 }
    );
    assert_eq!(
        Interpolation::centripetal(&[p(0.0), p(1.0), p(f64::NAN), p(2.0)], 3).unwrap_err(),
        SplineError::NonFinite { index: 2 }
    );
    let fit = Interpolation::centripetal(&[p(0.0), p(1.0), p(2.0), p(3.0)], 3).unwrap();
    assert_eq!(fit.fit(&[p(0.0)]).unwrap_err(), SplineError::WrongCount { count: 1, expected: 4 });
    assert!(matches!(
        BSpline::try_new(8, vec![0.0; 18], vec![Vector3::zeros(); 9]),
        Err(SplineError::InvalidKnots { .. })
    ));
    assert!(matches!(
        BSpline::try_new(3, vec![0.0; 8], vec![Vector3::zeros(); 4]),
        Err(SplineError::InvalidKnots { .. })
    ));
    assert!(matches!(
        BSpline::try_new(1, vec![0.0, 0.0, 1.0, 0.5], vec![Vector3::zeros(); 2]),
        Err(SplineError::InvalidKnots { .. })
    ));
}
