//! The stretches of each cutting move that one spline can carry, in the robot frame.

use crate::cam::CamError;
use crate::formats::ClProgram;
use crate::path::{PATH_DEGREE, ToolPath};
use crate::robot::{Pose, WorkpieceFrame};

/// A stretch of a cutting move that one spline can interpolate: consecutive CAM points with
/// distinct tips (the centripetal parameters of Eq. 20 need them), in the robot frame.
#[derive(Debug, Clone, PartialEq)]
pub struct PathSegment {
    /// Index of the operation in [`ClProgram::operations`].
    pub operation: usize,
    /// Index of the move in its operation.
    pub move_index: usize,
    /// Indices of the segment's points in [`ClProgram::points`].
    pub points: Vec<usize>,
    /// Their poses in {R0}.
    pub poses: Vec<Pose>,
    /// Line of its first point.
    pub first_line: u64,
    /// Line of its last point.
    pub last_line: u64,
    /// Why the segment ends where it does, if not at the end of its move.
    pub break_reason: Option<&'static str>,
}

impl PathSegment {
    /// The segment's tool path: cubic, or of lower degree for two or three points; `None`
    /// for a single point.
    ///
    /// # Errors
    /// [`CamError::Path`] when the splines cannot be built.
    ///
    /// ```
    /// use trimule::cam::path_segments;
    /// use trimule::formats::{ClProgram, read_cl_csv};
    /// use trimule::robot::WorkpieceFrame;
    /// let program = read_cl_csv(b"x,y,z,i,j,k\n0,0,0,0,0,1\n1,0,0,0,0,1\n2,0,0,0,0,1\n")?;
    /// let frame = WorkpieceFrame { rotation: nalgebra::Rotation3::identity(), offset: nalgebra::Vector3::new(0.0, 0.0, -1400.0) };
    /// let segments = path_segments(&program, &frame).unwrap();
    /// assert_eq!(segments[0].tool_path().unwrap().unwrap().tip_spline().degree(), 2);
    /// # Ok::<(), trimule::formats::ParseError>(())
    /// ```
    pub fn tool_path(&self) -> Result<Option<ToolPath>, CamError> {
        if self.poses.len() < 2 {
            return Ok(None);
        }
        let degree = PATH_DEGREE.min(self.poses.len() - 1);
        ToolPath::interpolate_with_degree(&self.poses, degree)
            .map(Some)
            .map_err(|source| self.path_error(source))
    }

    /// `m` for this segment's path (Eq. 28).
    ///
    /// ```
    /// use trimule::CamSettings;
    /// use trimule::cam::path_segments;
    /// use trimule::formats::read_cl_csv;
    /// use trimule::robot::WorkpieceFrame;
    /// let program = read_cl_csv(b"x,y,z,i,j,k\n0,0,0,0,0,1\n1000,0,0,0,0,1\n")?;
    /// let frame = WorkpieceFrame { rotation: nalgebra::Rotation3::identity(), offset: nalgebra::Vector3::zeros() };
    /// let segment = &path_segments(&program, &frame).unwrap()[0];
    /// assert_eq!(segment.samples(&CamSettings::default()), 20_000);
    /// # Ok::<(), trimule::formats::ParseError>(())
    /// ```
    #[must_use]
    pub fn samples(&self, settings: &crate::cam::CamSettings) -> usize {
        let length: f64 = self.poses.windows(2).map(|w| (w[1].tip() - w[0].tip()).norm()).sum();
        settings.samples_for(self.poses.len().saturating_sub(1), length)
    }

    /// The segment's path corrected (Sec. 3) at its sampling density, without kept samples.
    ///
    /// # Errors
    /// [`CamError::Path`] when the correction fails.
    pub(crate) fn correct<R: crate::robot::Robot>(
        &self,
        robot: &R,
        path: &ToolPath,
        settings: &crate::cam::CamSettings,
    ) -> Result<crate::path::Correction, CamError> {
        let correction = crate::path::CorrectionSettings {
            samples: self.samples(settings),
            keep_samples: false,
            ..settings.correction
        };
        crate::path::correct_path(robot, path, &correction).map_err(|e| self.path_error(e))
    }

    /// A path error on this segment, with its lines.
    pub(crate) fn path_error(&self, source: crate::path::PathError) -> CamError {
        CamError::Path { first_line: self.first_line, last_line: self.last_line, source }
    }

    /// A motion error on this segment, with its lines.
    pub(crate) fn motion_error(&self, source: crate::motion::MotionError) -> CamError {
        CamError::Motion { first_line: self.first_line, last_line: self.last_line, source }
    }
}

/// Tips closer than this are one point for the spline.
const SAME_TIP_MM: f64 = 1e-9;

/// Unit axes closer than this, component by component, are one axis: a repeated point.
const SAME_AXIS: f64 = 1e-12;

/// The cutting moves of a program, as spline segments in the robot frame. A point that
/// repeats the one before (tip and axis) is left out; a move is split where two consecutive
/// points share a tip with different axes (a reorientation in place); its arcs and curves
/// come as the points they were sampled into.
///
/// # Errors
/// [`CamError::Point`] for a point whose pose cannot be formed.
///
/// ```
/// use trimule::cam::path_segments;
/// use trimule::formats::read_cl_csv;
/// use trimule::robot::WorkpieceFrame;
/// let program = read_cl_csv(b"x,y,z,i,j,k\n0,0,0,0,0,1\n0,0,0,0,0.1,1\n1,0,0,0,0,1\n")?;
/// let frame = WorkpieceFrame { rotation: nalgebra::Rotation3::identity(), offset: nalgebra::Vector3::zeros() };
/// let segments = path_segments(&program, &frame).unwrap();
/// assert_eq!(segments.len(), 2);
/// assert_eq!(segments[0].break_reason, Some("the tool turns in place"));
/// # Ok::<(), trimule::formats::ParseError>(())
/// ```
pub fn path_segments(
    program: &ClProgram,
    frame: &WorkpieceFrame,
) -> Result<Vec<PathSegment>, CamError> {
    let mut segments = Vec::new();
    for (operation, op) in program.operations.iter().enumerate() {
        for (move_index, mv) in op.moves.iter().enumerate() {
            let empty = || PathSegment {
                operation,
                move_index,
                points: Vec::new(),
                poses: Vec::new(),
                first_line: 0,
                last_line: 0,
                break_reason: None,
            };
            let mut current = empty();
            for index in mv.points.clone() {
                let point = &program.points[index];
                let pose = frame
                    .to_robot(point.position, point.axis)
                    .map_err(|source| CamError::Point { line: point.line, source })?;
                let same_tip = current
                    .poses
                    .last()
                    .is_some_and(|last: &Pose| (last.tip() - pose.tip()).norm() < SAME_TIP_MM);
                // A repeated point (same tip, same axis) adds nothing: the tool does not turn.
                let repeated = same_tip
                    && current.poses.last().is_some_and(|last: &Pose| {
                        (last.axis().into_inner() - pose.axis().into_inner()).amax() < SAME_AXIS
                    });
                if repeated {
                    current.last_line = point.line;
                    continue;
                }
                if same_tip {
                    current.break_reason = Some("the tool turns in place");
                    segments.push(std::mem::replace(&mut current, empty()));
                }
                if current.points.is_empty() {
                    current.first_line = point.line;
                }
                current.last_line = point.line;
                current.points.push(index);
                current.poses.push(pose);
            }
            if !current.points.is_empty() {
                segments.push(current);
            }
        }
    }
    Ok(segments)
}

/// `work` on every segment, on the threads of the rayon pool when the `parallel` feature is
/// on, the results in segment order; `progress` hears of each finished segment.
pub(crate) fn map_segments<T: Send>(
    segments: &[PathSegment],
    progress: &dyn crate::progress::Progress,
    work: impl Fn(&PathSegment) -> T + Sync + Send,
) -> Vec<T> {
    let done = std::sync::atomic::AtomicUsize::new(0);
    let total = segments.len();
    let run = |segment: &PathSegment| {
        let result = work(segment);
        let finished = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        progress.advance(finished, total);
        result
    };
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        segments.par_iter().map(run).collect()
    }
    #[cfg(not(feature = "parallel"))]
    {
        segments.iter().map(run).collect()
    }
}
