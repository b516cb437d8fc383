//! Inverse and forward kinematics of many rows at once, as tables of columns: what `ik` and
//! `fk` write and what a front end hands over as arrays.

use std::borrow::Cow;

use nalgebra::Vector3;

use crate::math::normalise;
use crate::robot::{Joints, KinematicsError, Pose, Robot};

/// Poses as one slice per coordinate: tool tips `x, y, z` (mm) and tool axes `wx, wy, wz`
/// (spindle to tip, any non-zero length), in {R0}.
#[derive(Debug, Clone, Copy)]
pub struct PoseSlices<'a> {
    /// Tip x.
    pub x: &'a [f64],
    /// Tip y.
    pub y: &'a [f64],
    /// Tip z.
    pub z: &'a [f64],
    /// Axis x.
    pub wx: &'a [f64],
    /// Axis y.
    pub wy: &'a [f64],
    /// Axis z.
    pub wz: &'a [f64],
}

impl<'a> PoseSlices<'a> {
    /// The six columns `x, y, z, wx, wy, wz`, in that order.
    ///
    /// ```
    /// let columns = [vec![0.0], vec![10.0], vec![1350.0], vec![0.0], vec![0.0], vec![1.0]];
    /// let poses = trimule::robot::PoseSlices::from_columns(columns.each_ref().map(Vec::as_slice));
    /// assert_eq!(poses.z, &[1350.0]);
    /// ```
    #[must_use]
    pub fn from_columns(columns: [&'a [f64]; 6]) -> Self {
        let [x, y, z, wx, wy, wz] = columns;
        Self { x, y, z, wx, wy, wz }
    }

    /// The number of poses, when every slice has the same length.
    ///
    /// ```
    /// use trimule::robot::PoseSlices;
    /// let p = PoseSlices { x: &[0.0], y: &[0.0], z: &[0.0], wx: &[0.0], wy: &[0.0], wz: &[1.0, 2.0] };
    /// assert_eq!(p.count(), None);
    /// ```
    #[must_use]
    pub fn count(&self) -> Option<usize> {
        let n = self.x.len();
        [self.y, self.z, self.wx, self.wy, self.wz].iter().all(|s| s.len() == n).then_some(n)
    }

    /// The pose at `k`, its axis normalised ([`Pose::try_new`]).
    ///
    /// # Errors
    /// As [`Pose::try_new`].
    pub fn pose(&self, k: usize) -> Result<Pose, KinematicsError> {
        let tip = Vector3::new(self.x[k], self.y[k], self.z[k]);
        Pose::try_new(tip, Vector3::new(self.wx[k], self.wy[k], self.wz[k]))
    }
}

/// Poses as rows of six values, `x, y, z, wx, wy, wz` each (as [`PoseSlices`]), one row after
/// the other: a C-ordered `(n, 6)` array, read as it lies without splitting it into columns.
/// An axis whose squared length is not a normal finite number (`1e155` or `1e-300`
/// components) is normalised as its row is read ([`PoseRows::row`]), as [`inverse_table`]
/// normalises it on its copy: every pose reaches a batch as it would from [`inverse_table`].
#[derive(Debug, Clone, Copy)]
pub struct PoseRows<'a> {
    values: &'a [f64],
}

impl<'a> PoseRows<'a> {
    /// The rows of `values`, six values each; `None` when its length is not a multiple of six.
    ///
    /// ```
    /// let rows = trimule::robot::PoseRows::new(&[0.0, 10.0, 1350.0, 0.0, 0.0, 1.0]).unwrap();
    /// assert_eq!(rows.len(), 1);
    /// assert!(trimule::robot::PoseRows::new(&[0.0; 5]).is_none());
    /// ```
    #[must_use]
    pub fn new(values: &'a [f64]) -> Option<Self> {
        values.len().is_multiple_of(6).then_some(Self { values })
    }

    /// The number of poses.
    #[must_use]
    pub fn len(&self) -> usize {
        self.values.len() / 6
    }

    /// Whether there are none.
    ///
    /// ```
    /// assert!(trimule::robot::PoseRows::new(&[]).unwrap().is_empty());
    /// ```
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// The row at `k`: its six values, the axis normalised when its squared length is not a
    /// normal finite number, as it is given otherwise.
    ///
    /// ```
    /// let rows = trimule::robot::PoseRows::new(&[0.0, 10.0, 1350.0, 0.0, 0.0, 1e-300]).unwrap();
    /// assert_eq!(rows.row(0), [0.0, 10.0, 1350.0, 0.0, 0.0, 1.0]);
    /// ```
    #[must_use]
    #[inline]
    pub fn row(&self, k: usize) -> [f64; 6] {
        let r = &self.values[6 * k..6 * k + 6];
        let [wx, wy, wz] = tamed_axis([r[3], r[4], r[5]]);
        [r[0], r[1], r[2], wx, wy, wz]
    }

    /// Rows `start..start + width` side by side, as [`PoseRows::row`] reads them: coordinate
    /// `c` of row `start + min(k, width - 1)` into `block[c][k]` for every lane `k` (a block
    /// of fewer than `L` rows repeats its last). The lanes' axes are checked together, and
    /// normalised only in the rare block that has an extreme one.
    #[inline(always)]
    pub(crate) fn gather<const L: usize>(
        &self,
        start: usize,
        width: usize,
        block: &mut [[f64; L]; 6],
    ) {
        let rows = &self.values[6 * start..6 * (start + width)];
        for k in 0..L {
            let row = &rows[6 * k.min(width - 1)..][..6];
            for (b, &v) in block.iter_mut().zip(row) {
                b[k] = v;
            }
        }
        let [.., wx, wy, wz] = block;
        let extreme = wx.iter().zip(&*wy).zip(&*wz);
        if extreme.fold(false, |any, ((&x, &y), &z)| any | extreme_axis(x, y, z)) {
            for ((x, y), z) in wx.iter_mut().zip(wy).zip(wz) {
                [*x, *y, *z] = tamed_axis([*x, *y, *z]);
            }
        }
    }

    /// The pose at `k`, its axis normalised ([`Pose::try_new`]).
    ///
    /// # Errors
    /// As [`Pose::try_new`].
    pub fn pose(&self, k: usize) -> Result<Pose, KinematicsError> {
        let [x, y, z, wx, wy, wz] = self.row(k);
        Pose::try_new(Vector3::new(x, y, z), Vector3::new(wx, wy, wz))
    }

    /// The six columns `x, y, z, wx, wy, wz` of the rows as they are read ([`PoseRows::row`]).
    ///
    /// ```
    /// let rows = trimule::robot::PoseRows::new(&[1.0, 2.0, 3.0, 0.0, 0.0, 1.0, 4.0, 5.0, 6.0, 0.0, 1.0, 0.0]).unwrap();
    /// assert_eq!(rows.columns()[2], [3.0, 6.0]);
    /// ```
    #[must_use]
    pub fn columns(&self) -> [Vec<f64>; 6] {
        let mut columns: [Vec<f64>; 6] = std::array::from_fn(|_| Vec::with_capacity(self.len()));
        for k in 0..self.len() {
            for (column, v) in columns.iter_mut().zip(self.row(k)) {
                column.push(v);
            }
        }
        columns
    }
}

/// A row of a batch that has no inverse (or forward) kinematics.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("row {index}: {source}")]
pub struct BatchError {
    /// 0-based index of the first failing row.
    pub index: usize,
    /// Why it fails.
    pub source: KinematicsError,
}

/// The error of slices of different lengths.
pub(crate) fn uneven_slices() -> BatchError {
    BatchError {
        index: 0,
        source: KinematicsError::NonFinite { what: "pose slices of different lengths" },
    }
}

/// The error of output columns other than a batch fills: not one per name of
/// [`Robot::inverse_columns`], or not as long as the poses.
pub(crate) fn wrong_output_shape() -> BatchError {
    BatchError {
        index: 0,
        source: KinematicsError::NonFinite { what: "output columns of the wrong shape" },
    }
}

/// [`Robot::inverse_batch_columns`] pose by pose: the joints, then `eps` and `mu`, each pose within
/// the stroke. What a machine without a batch of its own gives.
pub(crate) fn inverse_pose_by_pose<R: Robot + ?Sized>(
    robot: &R,
    poses: PoseSlices<'_>,
    out: &mut Vec<Vec<f64>>,
) -> Result<(), BatchError> {
    let n = poses.count().ok_or_else(uneven_slices)?;
    out.resize_with(7, Vec::new);
    out.truncate(7);
    for column in out.iter_mut() {
        column.clear();
        column.reserve(n);
    }
    for k in 0..n {
        let solution = poses
            .pose(k)
            .and_then(|pose| robot.inverse_within_stroke(&pose))
            .map_err(|source| BatchError { index: k, source })?;
        let values = solution.joints.0.into_iter().chain([solution.eps, solution.mu]);
        for (column, v) in out.iter_mut().zip(values) {
            column.push(v);
        }
    }
    Ok(())
}

/// Inverse kinematics of a table of poses within the stroke ([`Robot::inverse_batch_columns`]), into
/// `out`, one column per name of [`Robot::inverse_columns`]. Axes of any finite non-zero
/// length are taken: the few whose squared length a batch cannot form (`1e155` or `1e-300`
/// components) are normalised first, on a copy, and every other pose reaches the batch bit
/// for bit.
///
/// # Errors
/// [`BatchError`] naming the first pose without inverse kinematics within the stroke.
///
/// ```
/// use trimule::robot::{PoseSlices, inverse_table};
/// let robot = trimule::TriMule::default();
/// let p = PoseSlices { x: &[0.0, 0.0], y: &[10.0, 10.0], z: &[1350.0, 1350.0], wx: &[0.0, 0.0], wy: &[0.0, 0.0], wz: &[1.0, 1e-300] };
/// let mut out = Vec::new();
/// inverse_table(&robot, p, &mut out)?;
/// assert_eq!(out.len(), 10);
/// assert_eq!(out[0][0], out[0][1]); // the tiny axis is the same direction
/// # Ok::<(), trimule::robot::BatchError>(())
/// ```
pub fn inverse_table<R: Robot + ?Sized>(
    robot: &R,
    poses: PoseSlices<'_>,
    out: &mut Vec<Vec<f64>>,
) -> Result<(), BatchError> {
    poses.count().ok_or_else(uneven_slices)?;
    let axes = normalised_extreme_axes(poses);
    let poses = PoseSlices { wx: &axes[0], wy: &axes[1], wz: &axes[2], ..poses };
    robot.inverse_batch_columns(poses, out)
}

/// Whether a batch cannot form the squared length of the axis `(x, y, z)`: it is not a normal
/// finite number.
#[inline]
fn extreme_axis(x: f64, y: f64, z: f64) -> bool {
    let squared = x * x + y * y + z * z;
    !(squared.is_finite() && squared >= f64::MIN_POSITIVE)
}

/// The axis normalised without overflow or underflow ([`normalise`]) when it is extreme
/// ([`extreme_axis`]) and has a direction, as it is otherwise.
#[inline]
fn tamed_axis(axis: [f64; 3]) -> [f64; 3] {
    let [x, y, z] = axis;
    if !extreme_axis(x, y, z) {
        return axis;
    }
    normalise(&Vector3::new(x, y, z)).map_or(axis, |u| [u.x, u.y, u.z])
}

/// The axes' columns with those whose squared length is not a normal finite number
/// normalised ([`tamed_axis`]): the same slices when there are none, a copy otherwise.
fn normalised_extreme_axes(poses: PoseSlices<'_>) -> [Cow<'_, [f64]>; 3] {
    let extreme = |k: usize| extreme_axis(poses.wx[k], poses.wy[k], poses.wz[k]);
    let n = poses.x.len();
    if !(0..n).any(extreme) {
        return [poses.wx, poses.wy, poses.wz].map(Cow::Borrowed);
    }
    let mut axes = [poses.wx, poses.wy, poses.wz].map(<[f64]>::to_vec);
    for k in (0..n).filter(|&k| extreme(k)) {
        [axes[0][k], axes[1][k], axes[2][k]] = tamed_axis([axes[0][k], axes[1][k], axes[2][k]]);
    }
    axes.map(Cow::Owned)
}

/// [`inverse_table`] of poses in rows, into columns the caller holds: `out` has one slice per
/// name of [`Robot::inverse_columns`], each as long as the poses, and every element is
/// written. The same bits as [`inverse_table`] on the rows' columns, without forming them
/// where the robot has a batch of its own ([`Robot::inverse_rows_into`]).
///
/// # Errors
/// [`BatchError`] naming the first pose without inverse kinematics within the stroke (`out`
/// then holds what the batch wrote); a [`KinematicsError::NonFinite`] at index 0 when `out`
/// does not have the columns' number or length.
///
/// ```
/// use trimule::Robot;
/// use trimule::robot::{PoseRows, PoseSlices, inverse_rows, inverse_table};
/// let robot = trimule::Machine::default();
/// let rows = [0.0, 10.0, 1350.0, 0.0, 0.0, 1.0, 5.0, 10.0, 1360.0, 0.0, 0.1, 1.0];
/// let mut columns = vec![[0.0; 2]; robot.inverse_columns().len()];
/// let mut out: Vec<&mut [f64]> = columns.iter_mut().map(|c| &mut c[..]).collect();
/// inverse_rows(&robot, PoseRows::new(&rows).unwrap(), &mut out)?;
/// let p = PoseSlices { x: &[0.0, 5.0], y: &[10.0, 10.0], z: &[1350.0, 1360.0], wx: &[0.0, 0.0], wy: &[0.0, 0.1], wz: &[1.0, 1.0] };
/// let mut table = Vec::new();
/// inverse_table(&robot, p, &mut table)?;
/// assert!(columns.iter().zip(&table).all(|(a, b)| a[..] == b[..]));
/// # Ok::<(), trimule::robot::BatchError>(())
/// ```
pub fn inverse_rows<R: Robot + ?Sized>(
    robot: &R,
    poses: PoseRows<'_>,
    out: &mut [&mut [f64]],
) -> Result<(), BatchError> {
    let fits = out.len() == robot.inverse_columns().len();
    if !fits || out.iter().any(|c| c.len() != poses.len()) {
        return Err(wrong_output_shape());
    }
    robot.inverse_rows_into(poses, out)
}

/// [`Robot::inverse_rows_into`] by the robot's columns: the rows split into columns,
/// [`Robot::inverse_batch_columns`], the results copied into `out`. What a machine without a
/// batch of its own on rows gives.
pub(crate) fn inverse_rows_by_columns<R: Robot + ?Sized>(
    robot: &R,
    poses: PoseRows<'_>,
    out: &mut [&mut [f64]],
) -> Result<(), BatchError> {
    let columns = poses.columns();
    let mut table = Vec::new();
    robot.inverse_batch_columns(
        PoseSlices::from_columns(columns.each_ref().map(Vec::as_slice)),
        &mut table,
    )?;
    for (out, column) in out.iter_mut().zip(&table) {
        out.copy_from_slice(column);
    }
    Ok(())
}

/// The columns [`forward_table`] fills, in order: the tool tip `x, y, z` (mm), the tool axis
/// `wx, wy, wz` (spindle to tip), the passive joints ([`Robot::passive_columns`]) and the
/// Newton `iterations`: the table `trimule fk` writes.
///
/// ```
/// let columns = trimule::robot::forward_columns(&trimule::TriMule::default());
/// assert_eq!(columns[6..], ["theta1", "theta2", "q4", "iterations"]);
/// ```
pub fn forward_columns<R: Robot + ?Sized>(robot: &R) -> Vec<&'static str> {
    let mut columns = vec!["x", "y", "z", "wx", "wy", "wz"];
    columns.extend(robot.passive_columns());
    columns.push("iterations");
    columns
}

/// Forward kinematics within the stroke of every row of `joints` (one slice per joint of
/// [`crate::robot::MachineSpec::names`]) into `out`, one column per name of
/// [`forward_columns`]. Each row is solved from the passive joints of the row before, as
/// along a path, the first from `seed`; `seed` is left at the last row's, so that a table
/// read in blocks continues where the block before ended (start from [`Robot::home`]).
///
/// # Errors
/// [`BatchError`] naming the first row whose legs are outside their stroke or whose
/// iteration does not converge; `out` then holds the rows before it.
///
/// ```
/// use trimule::Robot;
/// use trimule::robot::{forward_table, inverse_table, PoseSlices};
/// let robot = trimule::TriMule::default();
/// let poses = PoseSlices { x: &[0.0, 5.0], y: &[10.0, 10.0], z: &[1350.0, 1360.0], wx: &[0.0, 0.0], wy: &[0.0, 0.1], wz: &[1.0, 1.0] };
/// let mut ik = Vec::new();
/// inverse_table(&robot, poses, &mut ik)?;
/// let joints = [&ik[0][..], &ik[1][..], &ik[2][..], &ik[6][..], &ik[7][..]];
/// let (mut seed, mut fk) = (robot.home(), Vec::new());
/// forward_table(&robot, joints, &mut seed, &mut fk)?;
/// assert!((fk[0][1] - 5.0).abs() < 1e-6 && (fk[2][1] - 1360.0).abs() < 1e-6);
/// # Ok::<(), trimule::robot::BatchError>(())
/// ```
pub fn forward_table<R: Robot + ?Sized>(
    robot: &R,
    joints: [&[f64]; 5],
    seed: &mut R::Passive,
    out: &mut Vec<Vec<f64>>,
) -> Result<(), BatchError> {
    let n = joints[0].len();
    if joints.iter().any(|c| c.len() != n) {
        return Err(BatchError {
            index: 0,
            source: KinematicsError::NonFinite { what: "joint slices of different lengths" },
        });
    }
    let passive = robot.passive_columns().len();
    out.resize_with(7 + passive, Vec::new);
    out.truncate(7 + passive);
    for column in out.iter_mut() {
        column.clear();
        column.reserve(n);
    }
    // Each row reads one value of each of the five slices.
    #[allow(clippy::needless_range_loop)]
    for row in 0..n {
        let q = Joints::from_array(std::array::from_fn(|c| joints[c][row]));
        let fk = robot
            .forward_within_stroke(&q, seed)
            .map_err(|source| BatchError { index: row, source })?;
        *seed = fk.passive;
        let (r, w) = (fk.pose.tip(), fk.pose.axis());
        for (column, v) in out.iter_mut().zip([r.x, r.y, r.z, w.x, w.y, w.z]) {
            column.push(v);
        }
        robot.push_passive(&fk.passive, &mut out[6..6 + passive]);
        #[allow(clippy::cast_precision_loss)]
        out[6 + passive].push(fk.iterations as f64);
    }
    Ok(())
}
