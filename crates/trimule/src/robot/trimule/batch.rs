//! Inverse kinematics over many poses at once, laid out so that the compiler vectorises it.
//!
//! Poses and results are structures of arrays (one slice per coordinate), and each pose is
//! solved by straight-line arithmetic, the same equations as [`super::inverse`] (Eqs. 4-15)
//! with [`fast_atan2`] and no branches that depend on the data: a failing pose is flagged and
//! re-solved by the scalar inverse afterwards to report its error.

use super::{Geometry, TriMule, inverse::SINGULAR_SIN_EPS};
use crate::math::fast_atan2;
use crate::robot::{
    BatchError, Joints, KinematicsError, Pose, PoseRows, PoseSlices, Robot,
    batch::{uneven_slices, wrong_output_shape},
};

/// Inverse kinematics results, one vector per quantity, in the order of the poses.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct InverseBatch {
    /// Leg lengths, mm.
    pub q1: Vec<f64>,
    /// Leg 2, mm.
    pub q2: Vec<f64>,
    /// Leg 3, mm.
    pub q3: Vec<f64>,
    /// Passive limb length, mm.
    pub q4: Vec<f64>,
    /// Passive limb angle about x0, rad.
    pub theta1: Vec<f64>,
    /// Passive limb angle about `s_{2,4}`, rad.
    pub theta2: Vec<f64>,
    /// C axis, rad.
    pub theta4: Vec<f64>,
    /// A axis, rad.
    pub theta5: Vec<f64>,
    /// Angle to the singular axis, rad.
    pub eps: Vec<f64>,
    /// `d_w / |r_Q|`.
    pub mu: Vec<f64>,
}

impl InverseBatch {
    /// The names of [`InverseBatch::columns`], in order.
    pub const COLUMNS: [&'static str; 10] =
        ["q1", "q2", "q3", "q4", "theta1", "theta2", "theta4", "theta5", "eps", "mu"];

    /// The ten columns in the order of `trimule ik`'s table: `q1, q2, q3, q4, theta1, theta2,
    /// theta4, theta5, eps, mu`.
    ///
    /// ```
    /// use trimule::TriMule;
    /// use trimule::robot::PoseSlices;
    /// let p = PoseSlices { x: &[0.0], y: &[10.0], z: &[1350.0], wx: &[0.0], wy: &[0.0], wz: &[1.0] };
    /// let batch = TriMule::default().inverse_batch(p)?;
    /// assert_eq!(batch.columns()[7], &batch.theta5[..]);
    /// # Ok::<(), trimule::robot::BatchError>(())
    /// ```
    #[must_use]
    pub fn columns(&self) -> [&[f64]; 10] {
        [
            &self.q1,
            &self.q2,
            &self.q3,
            &self.q4,
            &self.theta1,
            &self.theta2,
            &self.theta4,
            &self.theta5,
            &self.eps,
            &self.mu,
        ]
    }

    /// [`InverseBatch::columns`], to be written.
    fn columns_mut(&mut self) -> [&mut Vec<f64>; 10] {
        [
            &mut self.q1,
            &mut self.q2,
            &mut self.q3,
            &mut self.q4,
            &mut self.theta1,
            &mut self.theta2,
            &mut self.theta4,
            &mut self.theta5,
            &mut self.eps,
            &mut self.mu,
        ]
    }

    /// How many poses it holds.
    ///
    /// ```
    /// assert_eq!(trimule::robot::trimule::InverseBatch::default().len(), 0);
    /// ```
    #[must_use]
    pub fn len(&self) -> usize {
        self.q1.len()
    }

    /// Whether it holds none.
    ///
    /// ```
    /// assert!(trimule::robot::trimule::InverseBatch::default().is_empty());
    /// ```
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.q1.is_empty()
    }
}

/// The ten results of one pose, and whether they are valid.
struct Lane {
    values: [f64; 10],
    ok: bool,
}

/// Eqs. 4-15 for one pose without data-dependent branches; see [`super::inverse`] for the
/// reasoning behind each step.
#[inline(always)]
fn lane(g: &Geometry, p: [f64; 6]) -> Lane {
    let [x, y, z, wx, wy, wz] = p;
    // Each normalisation divides once and multiplies: divisions are the slowest lanes.
    let inv_w = 1.0 / (wx * wx + wy * wy + wz * wz).sqrt();
    let (wx, wy, wz) = (wx * inv_w, wy * inv_w, wz * inv_w);
    // Eq. 4: r_Q; Eq. 22: n.
    let (qx, qy, qz) = (x - g.d_w * wx, y - g.d_w * wy, z - g.d_w * wz);
    let rq = (qx * qx + qy * qy + qz * qz).sqrt();
    let inv_rq = 1.0 / rq;
    let (nx, ny, nz) = (qx * inv_rq, qy * inv_rq, qz * inv_rq);
    // Eqs. 5-6: v along the part of n normal to w.
    let cos_eps = nx * wx + ny * wy + nz * wz;
    let (px, py, pz) = (nx - cos_eps * wx, ny - cos_eps * wy, nz - cos_eps * wz);
    let sin_eps = (px * px + py * py + pz * pz).sqrt();
    let inv_sin = 1.0 / sin_eps;
    let (vx, vy, vz) = (px * inv_sin, py * inv_sin, pz * inv_sin);
    let (ux, uy, uz) = (vy * wz - vz * wy, vz * wx - vx * wz, vx * wy - vy * wx);
    // Eqs. 4, 7-8: r_P, q4, s34 = (l, m, n).
    let (rx, ry, rz) = (qx - g.d_v * vx, qy - g.d_v * vy, qz - g.d_v * vz);
    let rp = (rx * rx + ry * ry + rz * rz).sqrt();
    let q4 = rp - g.e;
    let inv_rp = 1.0 / rp;
    let (l, m, n) = (rx * inv_rp, ry * inv_rp, rz * inv_rp);
    let c2 = (m * m + n * n).sqrt();
    let inv_c2 = 1.0 / c2;
    let (s1, c1) = (-m * inv_c2, n * inv_c2);
    // Eq. 2: x34 = s24 x s34, s24 = (0, c1, s1).
    let (x34x, x34y, x34z) = (c2, s1 * l, -c1 * l);
    let theta1 = fast_atan2(-m, n);
    let theta2 = fast_atan2(l, c2);
    let theta4 = fast_atan2(c1 * uy + s1 * uz, x34x * ux + x34y * uy + x34z * uz);
    let theta5 = fast_atan2(l * vx + m * vy + n * vz, l * wx + m * wy + n * wz);
    // Eqs. 13-15 with r_P - e s34 = q4 s34.
    let (ax, ay, az) = (q4 * l, q4 * m, q4 * n);
    let leg = |dx: f64, dy: f64, dz: f64| (dx * dx + dy * dy + dz * dz).sqrt();
    let q1 = leg(ax, ay - g.a_y * c1 + g.b_y, az - g.a_y * s1);
    let q2 = leg(ax + g.a_x * x34x - g.b_x, ay + g.a_x * x34y, az + g.a_x * x34z);
    let q3 = leg(ax - g.a_x * x34x + g.b_x, ay - g.a_x * x34y, az - g.a_x * x34z);
    let values =
        [q1, q2, q3, q4, theta1, theta2, theta4, theta5, fast_atan2(sin_eps, cos_eps), g.d_w / rq];
    // The scalar inverse's checks, as one flag; NaN fails every comparison.
    let ok = sin_eps >= SINGULAR_SIN_EPS
        && q4 > 0.0
        && c2 > 1e-9
        && values.iter().all(|v| v.is_finite());
    Lane { values, ok }
}

/// Poses solved side by side: the inner loops run over fixed-size arrays of this many
/// lanes, which the compiler maps onto SIMD registers.
const LANES: usize = 16;

/// Where a batch reads its poses: one slice per coordinate ([`PoseSlices`]) or rows of six
/// ([`PoseRows`]). Either hands each lane the six values of its pose, so the results are the
/// same to the bit.
trait Poses: Copy + Sync {
    /// Coordinate `c` of pose `start + min(k, width - 1)` into `block[c][k]` for every lane
    /// `k`: a block of fewer than [`LANES`] poses repeats its last one.
    fn load(&self, start: usize, width: usize, block: &mut [[f64; LANES]; 6]);

    /// The pose at `k`, for the scalar inverse's verdict on it.
    fn pose_at(&self, k: usize) -> Result<Pose, KinematicsError>;
}

impl Poses for PoseSlices<'_> {
    #[inline(always)]
    fn load(&self, start: usize, width: usize, block: &mut [[f64; LANES]; 6]) {
        let columns = [self.x, self.y, self.z, self.wx, self.wy, self.wz];
        for (b, column) in block.iter_mut().zip(columns) {
            if width == LANES {
                b.copy_from_slice(&column[start..start + LANES]);
            } else {
                for (k, lane) in b.iter_mut().enumerate() {
                    *lane = column[start + k.min(width - 1)];
                }
            }
        }
    }

    fn pose_at(&self, k: usize) -> Result<Pose, KinematicsError> {
        self.pose(k)
    }
}

impl Poses for PoseRows<'_> {
    #[inline(always)]
    fn load(&self, start: usize, width: usize, block: &mut [[f64; LANES]; 6]) {
        self.gather(start, width, block);
    }

    fn pose_at(&self, k: usize) -> Result<Pose, KinematicsError> {
        self.pose(k)
    }
}

/// [`solve_lanes`] compiled for AVX-512 or AVX2 where the CPU has them (eight or four poses
/// per instruction instead of SSE2's two), else as built. All run the same operations in the
/// same order, without fused multiply-adds, so the results are the same to the bit.
#[allow(unsafe_code)]
fn solve_lanes_fastest<P: Poses>(
    g: &Geometry,
    poses: P,
    start: usize,
    out: [&mut [f64]; 10],
) -> Option<usize> {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: `solve_lanes_avx512` only needs AVX-512F, which the CPU has.
            return unsafe { solve_lanes_avx512(g, poses, start, out) };
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: `solve_lanes_avx2` only needs AVX2, which the CPU has.
            return unsafe { solve_lanes_avx2(g, poses, start, out) };
        }
    }
    solve_lanes(g, poses, start, out)
}

/// [`solve_lanes`] built with the CPU features `$features`.
macro_rules! solve_lanes_with {
    ($name:ident, $features:literal) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        fn $name<P: Poses>(
            g: &Geometry,
            poses: P,
            start: usize,
            out: [&mut [f64]; 10],
        ) -> Option<usize> {
            solve_lanes(g, poses, start, out)
        }
    };
}

solve_lanes_with!(solve_lanes_avx512, "avx512f");
solve_lanes_with!(solve_lanes_avx2, "avx2");

/// Solves the poses from `start` on into the output columns (as long as the columns), and
/// returns the index of the first pose that failed.
#[inline(always)]
fn solve_lanes<P: Poses>(
    g: &Geometry,
    poses: P,
    start: usize,
    mut out: [&mut [f64]; 10],
) -> Option<usize> {
    let n = out[0].len();
    let mut first_bad = None;
    let mut done = 0;
    while done < n {
        let width = LANES.min(n - done);
        let mut block = [[0.0; LANES]; 6];
        poses.load(start + done, width, &mut block);
        let mut values = [[0.0; LANES]; 10];
        let mut ok = [true; LANES];
        for k in 0..LANES {
            let r = lane(g, std::array::from_fn(|c| block[c][k]));
            for (v, r) in values.iter_mut().zip(r.values) {
                v[k] = r;
            }
            ok[k] = r.ok;
        }
        for (column, v) in out.iter_mut().zip(&values) {
            column[done..done + width].copy_from_slice(&v[..width]);
        }
        if first_bad.is_none() {
            first_bad = ok[..width].iter().position(|&o| !o).map(|k| start + done + k);
        }
        done += width;
    }
    first_bad
}

impl TriMule {
    /// Inverse kinematics of many poses (Eqs. 4-15): the same results as
    /// [`Robot::inverse`] pose by pose, to a few ulp ([`fast_atan2`]), in a layout the
    /// compiler vectorises. The stroke is not checked, as in [`Robot::inverse`]. Each axis is
    /// normalised by its squared length, without the scaling of [`crate::math::normalise`]:
    /// normalise axes whose components pass `1e150` or fall below `1e-150` first.
    ///
    /// # Errors
    /// [`BatchError`] naming the first pose that has no inverse kinematics, and why; a
    /// [`KinematicsError::NonFinite`] at index 0 when the slices differ in length.
    ///
    /// ```
    /// use trimule::TriMule;
    /// use trimule::robot::PoseSlices;
    /// let robot = TriMule::default();
    /// let (x, y, z) = ([0.0, 10.0], [10.0, -200.0], [1350.0, 1500.0]);
    /// let (wx, wy, wz) = ([0.0, 0.1], [0.0, 0.2], [1.0, 1.0]);
    /// let joints = robot.inverse_batch(PoseSlices { x: &x, y: &y, z: &z, wx: &wx, wy: &wy, wz: &wz })?;
    /// assert_eq!(joints.len(), 2);
    /// assert!((joints.mu[0] - 0.35).abs() < 1e-4);
    /// # Ok::<(), trimule::robot::BatchError>(())
    /// ```
    pub fn inverse_batch(&self, poses: PoseSlices<'_>) -> Result<InverseBatch, BatchError> {
        let mut out = InverseBatch::default();
        self.inverse_batch_into(poses, &mut out)?;
        Ok(out)
    }

    /// [`TriMule::inverse_batch`] into an existing result, reusing its memory.
    ///
    /// # Errors
    /// As [`TriMule::inverse_batch`].
    ///
    /// ```
    /// use trimule::TriMule;
    /// use trimule::robot::PoseSlices;
    /// use trimule::robot::trimule::InverseBatch;
    /// let robot = TriMule::default();
    /// let mut out = InverseBatch::default();
    /// let p = PoseSlices { x: &[0.0], y: &[10.0], z: &[1350.0], wx: &[0.0], wy: &[0.0], wz: &[1.0] };
    /// robot.inverse_batch_into(p, &mut out)?;
    /// assert_eq!(out.len(), 1);
    /// # Ok::<(), trimule::robot::BatchError>(())
    /// ```
    pub fn inverse_batch_into(
        &self,
        poses: PoseSlices<'_>,
        out: &mut InverseBatch,
    ) -> Result<(), BatchError> {
        let n = poses.count().ok_or_else(uneven_slices)?;
        let mut columns = out.columns_mut();
        resize(&mut columns, n);
        let first_bad =
            solve_lanes_fastest(&self.geometry, poses, 0, columns.map(Vec::as_mut_slice));
        match first_bad {
            None => Ok(()),
            Some(index) => Err(BatchError { index, source: self.scalar_error(poses, index) }),
        }
    }

    /// [`TriMule::inverse_batch`] over the threads of the current rayon pool, in chunks of
    /// 4096 poses (set the pool's size with `rayon::ThreadPoolBuilder` or `RAYON_NUM_THREADS`).
    ///
    /// # Errors
    /// As [`TriMule::inverse_batch`]; the failing pose named is the first in pose order.
    ///
    /// ```
    /// use trimule::TriMule;
    /// use trimule::robot::PoseSlices;
    /// let robot = TriMule::default();
    /// let n = 10_000;
    /// let (x, y, z) = (vec![0.0; n], vec![10.0; n], vec![1350.0; n]);
    /// let (wx, wy, wz) = (vec![0.0; n], vec![0.0; n], vec![1.0; n]);
    /// let p = PoseSlices { x: &x, y: &y, z: &z, wx: &wx, wy: &wy, wz: &wz };
    /// assert_eq!(robot.inverse_batch_parallel(p)?, robot.inverse_batch(p)?);
    /// # Ok::<(), trimule::robot::BatchError>(())
    /// ```
    #[cfg(feature = "parallel")]
    pub fn inverse_batch_parallel(
        &self,
        poses: PoseSlices<'_>,
    ) -> Result<InverseBatch, BatchError> {
        let mut out = InverseBatch::default();
        self.inverse_batch_parallel_into(poses, &mut out)?;
        Ok(out)
    }

    /// [`TriMule::inverse_batch_parallel`] into an existing result, reusing its memory: a
    /// stream of batches then touches no new memory.
    ///
    /// # Errors
    /// As [`TriMule::inverse_batch_parallel`].
    ///
    /// ```
    /// use trimule::TriMule;
    /// use trimule::robot::PoseSlices;
    /// use trimule::robot::trimule::InverseBatch;
    /// let robot = TriMule::default();
    /// let mut out = InverseBatch::default();
    /// for y in [10.0, 20.0] {
    ///     let p = PoseSlices { x: &[0.0], y: &[y], z: &[1350.0], wx: &[0.0], wy: &[0.0], wz: &[1.0] };
    ///     robot.inverse_batch_parallel_into(p, &mut out)?;
    ///     assert_eq!(out, robot.inverse_batch(p)?);
    /// }
    /// # Ok::<(), trimule::robot::BatchError>(())
    /// ```
    #[cfg(feature = "parallel")]
    pub fn inverse_batch_parallel_into(
        &self,
        poses: PoseSlices<'_>,
        out: &mut InverseBatch,
    ) -> Result<(), BatchError> {
        solve_into(self, poses, out.columns_mut(), false)
    }

    /// The scalar inverse's verdict on one pose of a batch.
    fn scalar_error(&self, poses: impl Poses, k: usize) -> KinematicsError {
        match poses.pose_at(k).and_then(|p| self.inverse(&p)) {
            Err(e) => e,
            // Rounding put the pose on the other side of a threshold than the scalar code.
            Ok(_) => KinematicsError::Singular { sin_eps: SINGULAR_SIN_EPS },
        }
    }
}

/// Every column `n` long: each element is written by the solve, so the old values need not
/// be cleared.
fn resize(columns: &mut [&mut Vec<f64>; 10], n: usize) {
    for v in columns.iter_mut() {
        if v.capacity() < n {
            // Zeroed memory from the allocator (fresh pages are zero already), not a memset
            // the solve would overwrite: the first touch of a new page is then the solve's.
            **v = vec![0.0; n];
        } else {
            v.resize(n, 0.0);
        }
    }
}

/// The batch inverse into `columns` (in [`InverseBatch::COLUMNS`] order), over the threads of
/// the current rayon pool in chunks of 4096 poses where the `parallel` feature is on; with
/// `stroke`, each pose's legs within the stroke ([`Robot::check_stroke`]), the batch of
/// [`Robot::inverse_batch_columns`].
pub(super) fn solve_into(
    robot: &TriMule,
    poses: PoseSlices<'_>,
    mut columns: [&mut Vec<f64>; 10],
    stroke: bool,
) -> Result<(), BatchError> {
    let n = poses.count().ok_or_else(uneven_slices)?;
    resize(&mut columns, n);
    solve_chunks(robot, poses, columns.map(Vec::as_mut_slice), stroke)
}

/// [`solve_into`] within the stroke of poses in rows, into columns as long as the rows: the
/// batch of [`Robot::inverse_rows_into`], which reads each chunk's rows as they lie.
pub(super) fn solve_rows_within_stroke(
    robot: &TriMule,
    poses: PoseRows<'_>,
    columns: &mut [&mut [f64]],
) -> Result<(), BatchError> {
    let columns: &mut [&mut [f64]; 10] = columns.try_into().map_err(|_| wrong_output_shape())?;
    if columns.iter().any(|c| c.len() != poses.len()) {
        return Err(wrong_output_shape());
    }
    solve_chunks(robot, poses, columns.each_mut().map(|c| &mut **c), true)
}

/// Why the first failing pose of a batch fails: no inverse kinematics, or legs outside the
/// stroke (a pose that has both fails for the first).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Failure {
    Inverse,
    Stroke,
}

/// The batch inverse of `poses` into `columns` (each as long as the poses), in chunks of
/// 4096 poses on the threads of the current rayon pool where the `parallel` feature is on.
/// With `stroke`, each chunk's legs are checked as soon as it is solved, while its columns
/// are in the cache. The error names the first failing pose in pose order.
fn solve_chunks(
    robot: &TriMule,
    poses: impl Poses,
    mut columns: [&mut [f64]; 10],
    stroke: bool,
) -> Result<(), BatchError> {
    const CHUNK: usize = 4096;
    let n = columns[0].len();
    let g = robot.geometry;
    let solve = |(c, mut chunk): (usize, [&mut [f64]; 10])| {
        let start = c * CHUNK;
        let bad = solve_lanes_fastest(&g, poses, start, chunk.each_mut().map(|c| &mut **c));
        let solved = bad.map_or(chunk[0].len(), |b| b - start);
        let over = if stroke { first_beyond_stroke(robot, &chunk, solved) } else { None };
        over.map(|row| (start + row, Failure::Stroke)).or(bad.map(|b| (b, Failure::Inverse)))
    };
    let first = {
        let mut pieces = columns.each_mut().map(|c| c.chunks_mut(CHUNK));
        let chunks: Vec<[&mut [f64]; 10]> = (0..n.div_ceil(CHUNK))
            .map(|_| pieces.each_mut().map(|c| c.next().expect("one chunk per column")))
            .collect();
        #[cfg(feature = "parallel")]
        let first = {
            use rayon::prelude::*;
            chunks.into_par_iter().enumerate().filter_map(solve).min()
        };
        #[cfg(not(feature = "parallel"))]
        let first = chunks.into_iter().enumerate().find_map(solve);
        first
    };
    match first {
        None => Ok(()),
        Some((index, Failure::Inverse)) => {
            Err(BatchError { index, source: robot.scalar_error(poses, index) })
        }
        Some((index, Failure::Stroke)) => {
            let source = robot
                .check_stroke(&joints_at(&columns, index))
                .expect_err("the stroke check failed on this pose");
            Err(BatchError { index, source })
        }
    }
}

/// The first of the first `rows` rows of a batch's columns whose joints fail
/// [`Robot::check_stroke`].
fn first_beyond_stroke(robot: &TriMule, columns: &[&mut [f64]; 10], rows: usize) -> Option<usize> {
    let [q1, q2, q3, _, _, _, theta4, theta5, ..] = columns.each_ref().map(|c| &c[..rows]);
    let joints = q1.iter().zip(q2).zip(q3).zip(theta4).zip(theta5);
    joints
        .map(|((((&a, &b), &c), &d), &e)| Joints([a, b, c, d, e]))
        .position(|q| robot.check_stroke(&q).is_err())
}

/// The joints of row `row` of a batch's columns.
fn joints_at(columns: &[&mut [f64]; 10], row: usize) -> Joints {
    let [q1, q2, q3, _, _, _, theta4, theta5, ..] = columns.each_ref().map(|c| c[row]);
    Joints([q1, q2, q3, theta4, theta5])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The dispatched build gives the plain build's results to the bit, from columns and
    /// from rows alike.
    #[test]
    fn every_build_gives_the_same_bits() {
        let g = Geometry::default();
        let n = 1000;
        let cols: Vec<Vec<f64>> = (0..6)
            .map(|c| {
                (0..n)
                    .map(|k| {
                        #[allow(clippy::cast_precision_loss)]
                        let t = k as f64 / n as f64;
                        match c {
                            0 => 300.0 * (5.0 * t).sin(),
                            1 => -190.0 + 300.0 * (3.0 * t).cos(),
                            2 => 1450.0 + 100.0 * t,
                            3 => 0.2 * (7.0 * t).sin(),
                            4 => 0.2 * (11.0 * t).cos(),
                            _ => 1.0,
                        }
                    })
                    .collect()
            })
            .collect();
        let poses = PoseSlices::from_columns(std::array::from_fn(|c| cols[c].as_slice()));
        let flat: Vec<f64> = (0..n).flat_map(|k| cols.iter().map(move |c| c[k])).collect();
        let rows = PoseRows::new(&flat).expect("six values a row");
        let (mut a, mut b, mut c) =
            (InverseBatch::default(), InverseBatch::default(), InverseBatch::default());
        for batch in [&mut a, &mut b, &mut c] {
            resize(&mut batch.columns_mut(), n);
        }
        assert_eq!(solve_lanes(&g, poses, 0, a.columns_mut().map(Vec::as_mut_slice)), None);
        assert_eq!(solve_lanes_fastest(&g, poses, 0, b.columns_mut().map(Vec::as_mut_slice)), None);
        assert_eq!(solve_lanes_fastest(&g, rows, 0, c.columns_mut().map(Vec::as_mut_slice)), None);
        for other in [&b, &c] {
            for (x, y) in a.columns().iter().zip(other.columns()) {
                assert!(x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits()));
            }
        }
    }
}
