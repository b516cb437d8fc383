//! `atan2` as straight-line arithmetic, so that inverse kinematics over a batch of poses
//! vectorises: libm's `atan2` is a call per value, branchy inside, and was most of the cost
//! of inverse kinematics.
//!
//! The ratio `t = min(|x|, |y|) / max(|x|, |y|)` in `[0, 1]` is reduced below
//! `tan(pi/12) = 2 - sqrt 3` by `atan t = pi/6 + atan((sqrt 3 t - 1)/(t + sqrt 3))`, where
//! the Taylor series `t - t^3/3 + t^5/5 - ...` to `t^31` leaves a truncation error below
//! `0.268^33/33 < 1e-20`. Quadrant and sign follow from the inputs. Against libm over 10^6
//! random and edge-case inputs (test `agrees_with_libm`): at most 2 ulp of `pi` absolute for
//! results above 1e-3 rad, at most 2 ulp relative for smaller ones, and the same sign.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_6, PI};

const SQRT_3: f64 = 1.732_050_807_568_877_2;
const TAN_PI_12: f64 = 0.267_949_192_431_122_7;

/// The Taylor coefficients `(-1)^k/(2k+1)` of `atan t / t` in `z = t^2`, `k = 0..16`, dealt
/// into four interleaved polynomials in `z^4` (`SERIES[j][i]` is the coefficient of
/// `z^(4i + j)`), so that four short Horner chains run side by side instead of one long one.
const SERIES: [[f64; 4]; 4] = {
    let mut c = [[0.0; 4]; 4];
    let mut k = 0;
    while k < 16 {
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        c[k % 4][k / 4] = sign / (2 * k + 1) as f64;
        k += 1;
    }
    c
};

/// The angle of `(x, y)` in `(-pi, pi]`, like `f64::atan2` for finite inputs (signed zeros
/// included), written so that a loop over arrays of inputs vectorises.
///
/// ```
/// # use trimule::math::fast_atan2;
/// assert!((fast_atan2(1.0, -1.0) - 3.0 * std::f64::consts::FRAC_PI_4).abs() < 1e-15);
/// ```
#[inline]
#[must_use]
pub fn fast_atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let (hi, lo) = (ax.max(ay), ax.min(ay));
    // t = lo/hi and its reduction (sqrt 3 t - 1)/(t + sqrt 3), each with one division.
    let reduce = lo > TAN_PI_12 * hi;
    let (num, den) = if reduce { (SQRT_3 * lo - hi, lo + SQRT_3 * hi) } else { (lo, hi) };
    // (0, 0) gives 0, as libm does.
    let r = if den > 0.0 { num / den } else { 0.0 };
    let z = r * r;
    let (z2, z4) = (z * z, z * z * z * z);
    // Not mul_add: without FMA in the baseline x86-64 target it is a slow libm call.
    let chain = |c: &[f64; 4]| ((c[3] * z4 + c[2]) * z4 + c[1]) * z4 + c[0];
    let p = (chain(&SERIES[0]) + z * chain(&SERIES[1]))
        + z2 * (chain(&SERIES[2]) + z * chain(&SERIES[3]));
    let mut angle = r * p + if reduce { FRAC_PI_6 } else { 0.0 };
    if ay > ax {
        angle = FRAC_PI_2 - angle;
    }
    if x.is_sign_negative() {
        angle = PI - angle;
    }
    angle.copysign(y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulp(v: f64) -> f64 {
        let v = v.abs();
        f64::from_bits(v.to_bits() + 1) - v
    }

    #[test]
    fn agrees_with_libm() {
        let mut worst_abs = 0.0f64;
        let mut worst_rel = 0.0f64;
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            // xorshift64*: reproducible inputs spread over many magnitudes and both signs.
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            let bits = state.wrapping_mul(0x2545_f491_4f6c_dd1d);
            #[allow(clippy::cast_precision_loss)]
            let unit = (bits >> 11) as f64 / (1u64 << 53) as f64;
            let exponent = f64::from(((bits & 0xff) as i32) - 128) / 8.0;
            (unit - 0.5) * 2f64.powf(exponent)
        };
        let mut inputs: Vec<(f64, f64)> = (0..1_000_000).map(|_| (next(), next())).collect();
        for special in [0.0, -0.0, 1.0, -1.0, 1e-300, -1e-300, 1e300, TAN_PI_12, 1.0 + 1e-16] {
            for other in [0.0, -0.0, 1.0, -1.0, 2.0, 1e-200, -3.0, TAN_PI_12] {
                inputs.push((special, other));
                inputs.push((other, special));
            }
        }
        for (y, x) in inputs {
            let (ours, libm) = (fast_atan2(y, x), y.atan2(x));
            assert_eq!(ours.is_sign_negative(), libm.is_sign_negative(), "sign at ({y}, {x})");
            let err = (ours - libm).abs();
            if libm.abs() >= 1e-3 {
                worst_abs = worst_abs.max(err / ulp(PI));
            } else if libm != 0.0 {
                worst_rel = worst_rel.max(err / ulp(libm));
            } else {
                assert_eq!(ours, 0.0, "at ({y}, {x})");
            }
        }
        assert!(worst_abs <= 2.0, "{worst_abs} ulp of pi");
        assert!(worst_rel <= 2.0, "{worst_rel} ulp");
    }
}
