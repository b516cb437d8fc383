//! The spline as a model of the programmed path: its deviation from it (the fit deviation),
//! and a fit refined by points inserted on the programmed pieces until it holds a tolerance.

use crate::path::{PATH_DEGREE, PathError, ProgrammedPath, ToolPath};
use crate::robot::{Pose, cone_angle};

/// How far a spline may stray from the programmed path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitTolerance {
    /// Largest distance of the spline's tip from the programmed path, mm.
    pub tip_mm: f64,
    /// Largest angle between the spline's axis and the programmed axis, rad.
    pub axis_rad: f64,
}

/// The largest deviation of a spline from the programmed path it models.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FitDeviation {
    /// Of the tip, mm.
    pub tip_mm: f64,
    /// Of the tool axis, rad.
    pub axis_rad: f64,
}

impl FitDeviation {
    /// Whether both are within `tolerance`.
    #[must_use]
    pub fn within(&self, tolerance: &FitTolerance) -> bool {
        self.tip_mm <= tolerance.tip_mm && self.axis_rad <= tolerance.axis_rad
    }

    /// The larger of the two, tip and axis each.
    #[must_use]
    pub fn max(self, other: Self) -> Self {
        Self { tip_mm: self.tip_mm.max(other.tip_mm), axis_rad: self.axis_rad.max(other.axis_rad) }
    }
}

/// A fitted path and what the fit achieved.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// The spline, modelling the programmed path ([`ToolPath::programmed`]).
    pub path: ToolPath,
    /// Its deviation from the programmed path.
    pub deviation: FitDeviation,
    /// Whether the deviation is within the tolerance asked for.
    pub within_tolerance: bool,
    /// Points inserted on the programmed pieces beyond their ends.
    pub points_added: usize,
}

/// Refinement rounds at most: each halves the spacing of the points where the fit strays.
const MAX_ROUNDS: usize = 12;

/// At most this many interpolation points per programmed piece, on average.
const MAX_POINTS_PER_PIECE: usize = 64;

/// Samples of the spline between two interpolation points at most / at least, and their
/// largest spacing, mm.
const MAX_SAMPLES: usize = 64;
const MIN_SAMPLES: usize = 8;
const SAMPLE_SPACING_MM: f64 = 0.05;

/// The spline through the ends of the programmed pieces (cubic, or of lower degree for fewer
/// than four points); where it strays from the programmed path by more than `tolerance`,
/// the midpoints of the offending intervals and of their neighbours on the same piece are
/// inserted and the spline fitted again, at most 12 rounds and 64 points per piece on average
/// (caps fixed before the work starts; the last fit within them is kept). [`Fit::within_tolerance`] says whether it got there.
///
/// # Errors
/// Those of [`ToolPath::interpolate_with_degree`].
///
/// ```
/// use nalgebra::Vector3;
/// use trimule::Pose;
/// use trimule::path::{FitTolerance, ProgrammedPath, fit_programmed};
/// // An L: its corner makes a cubic through its three points overshoot.
/// let p = |x: f64, y: f64| Pose::new(Vector3::new(x, y, 1400.0), Vector3::z());
/// let programmed = ProgrammedPath::polyline(&[p(0.0, 0.0), p(10.0, 0.0), p(10.0, 1.0), p(20.0, 1.0)])?;
/// let tolerance = FitTolerance { tip_mm: 0.005, axis_rad: 1e-3 };
/// let fit = fit_programmed(&programmed, &tolerance)?;
/// assert!(fit.within_tolerance && fit.points_added > 0);
/// assert!(fit.path.fit_deviation()?.tip_mm <= 0.005);
/// # Ok::<(), trimule::path::PathError>(())
/// ```
pub fn fit_programmed(
    programmed: &ProgrammedPath,
    tolerance: &FitTolerance,
) -> Result<Fit, PathError> {
    let pieces = programmed.pieces();
    // Interpolation points as (piece, t); every piece end is one.
    let mut points: Vec<(usize, f64)> = (0..pieces.len()).map(|k| (k, 0.0)).collect();
    points.push((pieces.len() - 1, 1.0));
    let cap = MAX_POINTS_PER_PIECE * pieces.len() + 1;
    let mut round = 0;
    loop {
        let path = fit_points(programmed, &points)?;
        let intervals = interval_deviations(&path)?;
        let deviation = intervals.iter().copied().fold(FitDeviation::default(), FitDeviation::max);
        let within = deviation.within(tolerance);
        let points_added = points.len() - pieces.len() - 1;
        if within || round == MAX_ROUNDS {
            return Ok(Fit { path, deviation, within_tolerance: within, points_added });
        }
        round += 1;
        let bad: Vec<bool> = intervals.iter().map(|d| !d.within(tolerance)).collect();
        let mut refined = Vec::with_capacity(points.len() * 2);
        for (j, pair) in points.windows(2).enumerate() {
            refined.push(pair[0]);
            let (piece, t0) = pair[0];
            let t1 = if pair[1].0 == piece { pair[1].1 } else { 1.0 };
            // An interval's neighbours on the same piece share its fault: a cubic's error
            // spreads over a few spans.
            let near = |i: usize| bad.get(i).copied().unwrap_or(false) && points[i].0 == piece;
            if bad[j] || (j > 0 && near(j - 1)) || near(j + 1) {
                refined.push((piece, 0.5 * (t0 + t1)));
            }
        }
        refined.push(*points.last().expect("two points at least"));
        if refined.len() > cap {
            return Ok(Fit { path, deviation, within_tolerance: false, points_added });
        }
        points = refined;
    }
}

/// The spline through `points` (piece, t) of `programmed`.
fn fit_points(programmed: &ProgrammedPath, points: &[(usize, f64)]) -> Result<ToolPath, PathError> {
    let pieces = programmed.pieces();
    let poses: Vec<Pose> = points.iter().map(|&(k, t)| pieces[k].pose_at(t)).collect();
    let degree = PATH_DEGREE.min(poses.len() - 1);
    let path = ToolPath::interpolate_with_degree(&poses, degree)?;
    let point_params: Vec<f64> = points
        .iter()
        .zip(path.params())
        .filter(|((_, t), _)| *t == 0.0)
        .map(|(_, &u)| u)
        .chain(path.params().last().copied())
        .collect();
    path.with_programmed(programmed.clone(), point_params)
}

/// The deviation of `path` from its programmed path between each pair of its interpolation
/// points: the tip's distance from the programmed pieces around, and the angle between its
/// axis and the programmed axis at the nearest point.
fn interval_deviations(path: &ToolPath) -> Result<Vec<FitDeviation>, PathError> {
    let params = path.params();
    let pieces = path.programmed().pieces();
    params
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let k = path.piece_at(0.5 * (a + b));
            let chord = (path.tip_at(b) - path.tip_at(a)).norm();
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let n = ((chord / SAMPLE_SPACING_MM).ceil() as usize).clamp(MIN_SAMPLES, MAX_SAMPLES);
            let mut worst = FitDeviation::default();
            for i in 1..n {
                #[allow(clippy::cast_precision_loss)]
                let u = a + (b - a) * i as f64 / n as f64;
                let pose = path.pose_at(u)?;
                let near = path.programmed().nearest(&pose.tip(), k.saturating_sub(1)..k + 2);
                let axis = pieces[near.piece].axis_at(near.t);
                worst = worst.max(FitDeviation {
                    tip_mm: near.distance,
                    axis_rad: cone_angle(&pose.axis(), &axis),
                });
            }
            Ok(worst)
        })
        .collect()
}

impl ToolPath {
    /// The largest deviation of this path from the programmed path it models
    /// ([`ToolPath::programmed`]), sampled between its interpolation points every 50 um (8 to
    /// 64 samples each): of a fitted path, the fit deviation; of a corrected one, the fit and
    /// the correction's change of the tool axis together.
    ///
    /// # Errors
    /// [`PathError::Kinematics`] where the axis spline vanishes.
    ///
    /// ```
    /// use trimule::PaperCase;
    /// let path = PaperCase::default().tool_path()?;
    /// let fit = path.fit_deviation()?;
    /// assert!(fit.tip_mm < 1e-6 && fit.axis_rad < 1e-6); // the paper's points lie on a smooth arc
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    pub fn fit_deviation(&self) -> Result<FitDeviation, PathError> {
        Ok(interval_deviations(self)?.into_iter().fold(FitDeviation::default(), FitDeviation::max))
    }
}
