//! The tool path: tip and axis B-splines through the CAM points on one parameter u, sampled
//! with `eps` and `mu`.

use nalgebra::{Unit, Vector3};

use std::sync::Arc;

use crate::path::{Nearest, PathError, ProgrammedPath};
use crate::robot::{KinematicsError, Pose, Robot, cone_angle};
use crate::spline::{BSpline, Interpolation, span_from};

/// A tool path as two cubic B-splines on one parameter `u in [0, 1]` (Eq. 17): the tool tip
/// `r_C(u)` and the tool axis `w(u)`, interpolating CAM poses at centripetal parameters of the
/// tips (Eqs. 19-21).
///
/// `w(u)` is a spline of vectors, not of unit vectors; the path's axis at `u` is `w(u)`
/// normalised, which is what the singular axis (Eq. 22), `eps` (Eq. 29) and inverse kinematics
/// use.
///
/// A path also knows the programmed path it models ([`ProgrammedPath`]) and where on `u` each
/// programmed piece starts and ends: the straight lines through its poses unless it was built
/// with [`ToolPath::with_programmed`] or fitted by [`crate::path::fit_programmed`].
#[derive(Debug, Clone, PartialEq)]
pub struct ToolPath {
    params: Vec<f64>,
    tip: BSpline,
    axis: BSpline,
    programmed: Arc<Programmed>,
}

/// The programmed path and the parameters `u` of its pieces' ends.
#[derive(Debug, PartialEq)]
struct Programmed {
    /// Shared by the rounds of a fit, which model one programmed path with new splines.
    path: Arc<ProgrammedPath>,
    point_params: Vec<f64>,
}

/// The path's degree, as in the paper (G2 continuity).
pub const PATH_DEGREE: usize = 3;

impl Programmed {
    /// `path` modelled by a spline on `tip`'s domain, piece `k` from `u = point_params[k]` to
    /// the next.
    fn new(
        tip: &BSpline,
        path: Arc<ProgrammedPath>,
        point_params: Vec<f64>,
    ) -> Result<Self, PathError> {
        let increasing = point_params.windows(2).all(|w| w[0] < w[1]);
        let ends = point_params.first() == Some(&tip.domain().0)
            && point_params.last() == Some(&tip.domain().1);
        if point_params.len() != path.pieces().len() + 1 || !increasing || !ends {
            return Err(PathError::InvalidSettings {
                reason: format!(
                    "{} piece parameters for {} programmed pieces: one more, increasing over the \
                     path's domain, expected",
                    point_params.len(),
                    path.pieces().len()
                ),
            });
        }
        Ok(Self { path, point_params })
    }
}

/// The centripetal parameters of `poses` and the tip and axis splines through them.
fn splines(poses: &[Pose], degree: usize) -> Result<(Vec<f64>, BSpline, BSpline), PathError> {
    let tips: Vec<Vector3<f64>> = poses.iter().map(Pose::tip).collect();
    let axes: Vec<Vector3<f64>> = poses.iter().map(|p| p.axis().into_inner()).collect();
    let fit = Interpolation::centripetal(&tips, degree)?;
    let (params, tip) = (fit.params().to_vec(), fit.fit(&tips)?);
    Ok((params, tip, fit.into_fit(&axes)?))
}

/// One sample of a path: parameter, pose, singular axis `n` (Eq. 22), `eps` (Eq. 29), `mu`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathSample {
    /// Path parameter.
    pub u: f64,
    /// Tool pose at `u`.
    pub pose: Pose,
    /// Singular axis at `u`.
    pub n: Unit<Vector3<f64>>,
    /// Angle between tool axis and singular axis, rad.
    pub eps: f64,
    /// `mu = d_w / |r_Q|`.
    pub mu: f64,
}

impl ToolPath {
    /// Interpolates CAM poses (robot frame) with cubic B-splines (Eqs. 19-21).
    ///
    /// # Errors
    /// Fewer than four poses, or two consecutive poses with the same tip (the centripetal
    /// parameters of Eq. 20 need distinct tips).
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use trimule::Pose;
    /// use trimule::path::ToolPath;
    /// let poses: Vec<Pose> = (0..5)
    ///     .map(|k| Pose::new(Vector3::new(k as f64, 0.0, 1400.0), Vector3::new(0.1, 0.0, 1.0)))
    ///     .collect();
    /// let path = ToolPath::interpolate(&poses)?;
    /// assert!((path.tip_at(path.params()[3]) - poses[3].tip()).norm() < 1e-12);
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    pub fn interpolate(poses: &[Pose]) -> Result<Self, PathError> {
        Self::interpolate_with_degree(poses, PATH_DEGREE)
    }

    /// Interpolates with B-splines of another degree: 1 or 2 for moves of two or three CAM
    /// points, which a cubic cannot interpolate.
    ///
    /// # Errors
    /// As [`ToolPath::interpolate`], with `degree + 1` poses needed.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use trimule::Pose;
    /// use trimule::path::ToolPath;
    /// let poses = [Pose::new(Vector3::new(0.0, 0.0, 1400.0), Vector3::z()), Pose::new(Vector3::new(5.0, 0.0, 1400.0), Vector3::z())];
    /// let line = ToolPath::interpolate_with_degree(&poses, 1)?;
    /// assert!((line.tip_at(0.5).x - 2.5).abs() < 1e-12);
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    pub fn interpolate_with_degree(poses: &[Pose], degree: usize) -> Result<Self, PathError> {
        let (params, tip, axis) = splines(poses, degree)?;
        let programmed = Arc::new(Programmed {
            path: Arc::new(ProgrammedPath::polyline(poses)?),
            point_params: params.clone(),
        });
        Ok(Self { tip, axis, params, programmed })
    }

    /// The splines of [`ToolPath::interpolate_with_degree`] as a model of `programmed`, whose
    /// piece `k` runs from `u = point_params(params)[k]` to the next: a fit's round, without
    /// the straight lines through `poses` that [`ToolPath::with_programmed`] would replace.
    ///
    /// # Errors
    /// As [`ToolPath::interpolate_with_degree`] and [`ToolPath::with_programmed`].
    pub(crate) fn interpolate_modelling(
        poses: &[Pose],
        degree: usize,
        programmed: &Arc<ProgrammedPath>,
        point_params: impl FnOnce(&[f64]) -> Vec<f64>,
    ) -> Result<Self, PathError> {
        let (params, tip, axis) = splines(poses, degree)?;
        let model = Programmed::new(&tip, Arc::clone(programmed), point_params(&params))?;
        Ok(Self { tip, axis, params, programmed: Arc::new(model) })
    }

    /// The same splines as a model of another programmed path, whose piece `k` runs from
    /// `u = point_params[k]` to `point_params[k + 1]`.
    ///
    /// # Errors
    /// [`PathError::InvalidSettings`] unless `point_params` has one more value than the path
    /// has pieces, increasing from 0 to 1.
    ///
    /// ```
    /// use nalgebra::{Unit, Vector3};
    /// use trimule::Pose;
    /// use trimule::path::{Piece, ProgrammedPath, ToolPath};
    /// let poses: Vec<Pose> = (0..=8).map(|k| {
    ///     let a = f64::from(k) * std::f64::consts::FRAC_PI_8;
    ///     Pose::new(Vector3::new(10.0 * a.cos(), 10.0 * a.sin(), 1400.0), Vector3::z())
    /// }).collect();
    /// let circle = Piece::arc(poses[0], poses[8], Vector3::new(0.0, 0.0, 1400.0), Unit::new_normalize(Vector3::z()))?;
    /// let path = ToolPath::interpolate(&poses)?.with_programmed(ProgrammedPath::new(vec![circle])?, vec![0.0, 1.0])?;
    /// assert!((path.programmed().length() - 10.0 * std::f64::consts::PI).abs() < 1e-9);
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    pub fn with_programmed(
        self,
        programmed: ProgrammedPath,
        point_params: Vec<f64>,
    ) -> Result<Self, PathError> {
        let model = Programmed::new(&self.tip, Arc::new(programmed), point_params)?;
        Ok(Self { programmed: Arc::new(model), ..self })
    }

    /// The programmed path this path models.
    #[must_use]
    pub fn programmed(&self) -> &ProgrammedPath {
        &self.programmed.path
    }

    /// The parameters `u` of the programmed path's points (where its pieces start and end),
    /// the CL points among [`ToolPath::params`].
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::{Pose, path::ToolPath};
    /// # let poses: Vec<Pose> = (0..4).map(|k| Pose::new(Vector3::new(k as f64, 0.0, 1400.0), Vector3::z())).collect();
    /// let path = ToolPath::interpolate(&poses)?;
    /// assert_eq!(path.point_params(), path.params());
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    #[must_use]
    pub fn point_params(&self) -> &[f64] {
        &self.programmed.point_params
    }

    /// The programmed piece whose stretch of `u` holds `u`.
    #[must_use]
    pub fn piece_at(&self, u: f64) -> usize {
        let p = &self.programmed.point_params;
        p.partition_point(|&b| b <= u).saturating_sub(1).min(p.len() - 2)
    }

    /// The point of the programmed path nearest `tip` among the pieces that the parameters
    /// `u_lo..=u_hi` of this path model, with the programmed tool axis there.
    #[must_use]
    pub fn programmed_nearest(
        &self,
        tip: &Vector3<f64>,
        u_lo: f64,
        u_hi: f64,
    ) -> (Nearest, Unit<Vector3<f64>>) {
        self.programmed.path.nearest_with_axis(tip, self.piece_at(u_lo)..self.piece_at(u_hi) + 1)
    }

    /// The parameters `u_bar_k` of the CAM poses.
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::{Pose, path::ToolPath};
    /// # let poses: Vec<Pose> = (0..4).map(|k| Pose::new(Vector3::new(k as f64, 0.0, 1400.0), Vector3::z())).collect();
    /// let path = ToolPath::interpolate(&poses)?;
    /// assert_eq!(path.params().len(), 4);
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    #[must_use]
    pub fn params(&self) -> &[f64] {
        &self.params
    }

    /// The tool tip spline `r_C(u)`.
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::{Pose, path::ToolPath};
    /// # let poses: Vec<Pose> = (0..4).map(|k| Pose::new(Vector3::new(k as f64, 0.0, 1400.0), Vector3::z())).collect();
    /// let path = ToolPath::interpolate(&poses)?;
    /// assert_eq!(path.tip_spline().degree(), 3);
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    #[must_use]
    pub fn tip_spline(&self) -> &BSpline {
        &self.tip
    }

    /// The tool axis spline `w(u)`, before normalisation.
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::{Pose, path::ToolPath};
    /// # let poses: Vec<Pose> = (0..4).map(|k| Pose::new(Vector3::new(k as f64, 0.0, 1400.0), Vector3::z())).collect();
    /// let path = ToolPath::interpolate(&poses)?;
    /// assert_eq!(path.axis_spline().control_points().len(), 4);
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    #[must_use]
    pub fn axis_spline(&self) -> &BSpline {
        &self.axis
    }

    /// The same path with another axis spline on the same knots.
    ///
    /// # Errors
    /// [`PathError::Spline`] when the axis spline's knots differ from the tip spline's.
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::{Pose, path::ToolPath};
    /// # let poses: Vec<Pose> = (0..4).map(|k| Pose::new(Vector3::new(k as f64, 0.0, 1400.0), Vector3::z())).collect();
    /// let path = ToolPath::interpolate(&poses)?;
    /// let same = path.with_axis_spline(path.axis_spline().clone())?;
    /// assert_eq!(same, path);
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    pub fn with_axis_spline(&self, axis: BSpline) -> Result<Self, PathError> {
        if axis.knots() != self.tip.knots() || axis.degree() != self.tip.degree() {
            return Err(PathError::Spline(crate::spline::SplineError::InvalidKnots {
                reason: "the axis spline must share the tip spline's knots".into(),
            }));
        }
        Ok(Self {
            params: self.params.clone(),
            tip: self.tip.clone(),
            axis,
            programmed: Arc::clone(&self.programmed),
        })
    }

    /// The tool tip `r_C(u)`.
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::{Pose, path::ToolPath};
    /// # let poses: Vec<Pose> = (0..4).map(|k| Pose::new(Vector3::new(k as f64, 0.0, 1400.0), Vector3::z())).collect();
    /// let path = ToolPath::interpolate(&poses)?;
    /// assert!((path.tip_at(1.0) - Vector3::new(3.0, 0.0, 1400.0)).norm() < 1e-12);
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    #[must_use]
    pub fn tip_at(&self, u: f64) -> Vector3<f64> {
        self.tip.evaluate(u)
    }

    /// The pose at `u`: tip and normalised axis.
    ///
    /// # Errors
    /// [`PathError::Kinematics`] where `w(u)` vanishes (axes that turn through 180 degrees
    /// between two CAM points).
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::{Pose, path::ToolPath};
    /// # let poses: Vec<Pose> = (0..4).map(|k| Pose::new(Vector3::new(k as f64, 0.0, 1400.0), Vector3::z())).collect();
    /// let path = ToolPath::interpolate(&poses)?;
    /// assert!((path.pose_at(0.5)?.axis().z - 1.0).abs() < 1e-12);
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    pub fn pose_at(&self, u: f64) -> Result<Pose, PathError> {
        self.pose_and_axis(u).map(|(pose, _)| pose)
    }

    /// The normalised axis `w(u)` alone: [`ToolPath::pose_at`]'s, without the tip.
    pub(crate) fn axis_at(&self, u: f64) -> Result<Unit<Vector3<f64>>, PathError> {
        let span = self.axis.find_span(u);
        let axis = self.axis.combine(span, &self.axis.basis_functions(span, u));
        Pose::try_new(Vector3::zeros(), axis)
            .map(|pose| pose.axis())
            .map_err(|source| PathError::Kinematics { u, source })
    }

    /// The pose at `u` and the axis spline's value `W(u)` before normalisation.
    fn pose_and_axis(&self, u: f64) -> Result<(Pose, Vector3<f64>), PathError> {
        self.pose_and_axis_in(self.tip.find_span(u), u)
    }

    /// [`ToolPath::pose_and_axis`] in a known knot span of `u`.
    fn pose_and_axis_in(&self, span: usize, u: f64) -> Result<(Pose, Vector3<f64>), PathError> {
        // The two splines share their knots, so one span search and one basis serve both.
        let basis = self.tip.basis_functions(span, u);
        let axis = self.axis.combine(span, &basis);
        let pose = Pose::try_new(self.tip.combine(span, &basis), axis)
            .map_err(|source| PathError::Kinematics { u, source })?;
        Ok((pose, axis))
    }

    /// The path sampled at `m + 1` evenly spaced parameters `u_k = k/m` (Eq. 28), with the
    /// singular axis `n(u)` (Eq. 22) and `eps(u)` (Eq. 29) at each.
    ///
    /// # Errors
    /// [`PathError::InvalidSettings`] for `m = 0`; [`PathError::Kinematics`] where the pose or
    /// its singular axis is undefined.
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::{Pose, TriMule, path::ToolPath};
    /// # let poses: Vec<Pose> = (0..4).map(|k| Pose::new(Vector3::new(k as f64, 0.0, 1400.0), Vector3::new(0.0, 0.1, 1.0))).collect();
    /// let path = ToolPath::interpolate(&poses)?;
    /// let samples = path.sample(&TriMule::default(), 10)?;
    /// assert_eq!(samples.len(), 11);
    /// assert!(samples.iter().all(|s| s.eps > 0.05));
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    pub fn sample<R: Robot>(&self, robot: &R, m: usize) -> Result<Vec<PathSample>, PathError> {
        if m == 0 {
            return Err(PathError::InvalidSettings {
                reason: "at least one segment (m >= 1)".into(),
            });
        }
        #[allow(clippy::cast_precision_loss)]
        let mf = m as f64;
        (0..=m)
            .map(|k| {
                #[allow(clippy::cast_precision_loss)]
                let u = k as f64 / mf;
                self.sample_at(robot, u)
            })
            .collect()
    }

    /// One sample at `u`.
    ///
    /// # Errors
    /// As [`ToolPath::sample`].
    ///
    /// ```
    /// # use nalgebra::Vector3; use trimule::{Pose, TriMule, path::ToolPath};
    /// # let poses: Vec<Pose> = (0..4).map(|k| Pose::new(Vector3::new(k as f64, 0.0, 1400.0), Vector3::z())).collect();
    /// let path = ToolPath::interpolate(&poses)?;
    /// let s = path.sample_at(&TriMule::default(), 0.0)?;
    /// assert!(s.eps < 1e-12); // the tool points straight at B4 from (0, 0, 1400)
    /// # Ok::<(), trimule::path::PathError>(())
    /// ```
    pub fn sample_at<R: Robot>(&self, robot: &R, u: f64) -> Result<PathSample, PathError> {
        self.sample_with_axis_norm(robot, u).map(|(sample, _)| sample)
    }

    /// [`ToolPath::sample_at`] and `|w(u)|` before normalisation, from one basis evaluation:
    /// the detection's bound on the tool axis's rate needs the length.
    pub(crate) fn sample_with_axis_norm<R: Robot>(
        &self,
        robot: &R,
        u: f64,
    ) -> Result<(PathSample, f64), PathError> {
        let (pose, axis) = self.pose_and_axis(u)?;
        let n = singular_axis(robot, &pose, u)?;
        let sample =
            PathSample { u, pose, n, eps: cone_angle(&pose.axis(), &n), mu: robot.mu(&pose) };
        Ok((sample, axis.norm()))
    }

    /// The knot span of `u` (as [`BSpline::find_span`] numbers it), walked forward from `from`,
    /// a span at or before it: a scan's parameters come in increasing order.
    pub(crate) fn span_from(&self, u: f64, from: usize) -> usize {
        let n = self.tip.control_points().len() - 1;
        span_from(self.tip.knots(), self.tip.degree(), n, u, from)
    }

    /// What the detection needs of the path at `u` in its knot span `span`: the pose, its
    /// singular axis `n` (Eq. 22), `eps` (Eq. 29) and `|w(u)|` before normalisation, without
    /// `mu`; the same values as [`ToolPath::sample_with_axis_norm`].
    pub(crate) fn detection_at<R: Robot>(
        &self,
        robot: &R,
        span: usize,
        u: f64,
    ) -> Result<Detection, PathError> {
        let (pose, axis) = self.pose_and_axis_in(span, u)?;
        let n = singular_axis(robot, &pose, u)?;
        Ok(Detection { pose, n, eps: cone_angle(&pose.axis(), &n), axis_norm: axis.norm() })
    }

    /// `eps(u)` alone (Eq. 29), as [`ToolPath::sample_at`] gives it, without `mu`: what the
    /// detection's searches between samples evaluate.
    pub(crate) fn eps_at<R: Robot>(&self, robot: &R, u: f64) -> Result<f64, PathError> {
        let pose = self.pose_at(u)?;
        Ok(cone_angle(&pose.axis(), &singular_axis(robot, &pose, u)?))
    }
}

/// What [`ToolPath::detection_at`] gives at one parameter.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Detection {
    pub(crate) pose: Pose,
    /// The singular axis (Eq. 22).
    pub(crate) n: Unit<Vector3<f64>>,
    /// Eq. 29, rad.
    pub(crate) eps: f64,
    /// `|w(u)|` before normalisation.
    pub(crate) axis_norm: f64,
}

/// The singular axis `n` of `pose` (Eq. 22), its error placed at `u`.
fn singular_axis<R: Robot>(
    robot: &R,
    pose: &Pose,
    u: f64,
) -> Result<Unit<Vector3<f64>>, PathError> {
    robot.singular_axis(pose).map_err(|source: KinematicsError| PathError::Kinematics { u, source })
}
