use thiserror::Error;

/// Errors of the kinematics: inverse, forward, and the checks on their inputs and outputs.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum KinematicsError {
    /// An input component is NaN or infinite.
    #[error("{what} is not finite")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// The tool axis has zero length and cannot be normalised.
    #[error("the tool axis has zero length")]
    ZeroAxis,
    /// The tool axis coincides with the singular axis: C, Q and B4 are collinear and the C
    /// axis angle and the legs have no unique solution (Sec. 2.3).
    #[error(
        "singular pose: the tool axis lies on the singular axis (|n x w| = {sin_eps:.3e}); the C axis and the legs have no unique solution"
    )]
    Singular {
        /// `|n x w|`, the sine of the angle between the two axes.
        sin_eps: f64,
    },
    /// The pose puts the wrist centre where the passive limb cannot reach.
    #[error("out of reach: {reason}")]
    Unreachable {
        /// What is wrong with the pose.
        reason: String,
    },
    /// A leg is outside its stroke.
    #[error("leg {leg} would be {length_mm:.3} mm, outside its stroke [{min_mm}, {max_mm}] mm")]
    StrokeExceeded {
        /// Leg number, 1 to 3.
        leg: usize,
        /// The length the pose needs, mm.
        length_mm: f64,
        /// The shortest the leg can be, mm.
        min_mm: f64,
        /// The longest the leg can be, mm.
        max_mm: f64,
    },
    /// The pose puts the wrist centre outside the task workspace.
    #[error("the wrist centre ({x:.1}, {y:.1}, {z:.1}) mm is outside the task workspace")]
    OutsideWorkspace {
        /// Wrist centre x0, mm.
        x: f64,
        /// Wrist centre y0, mm.
        y: f64,
        /// Wrist centre z0, mm.
        z: f64,
    },
    /// Newton's method for forward kinematics did not reach the tolerance.
    #[error(
        "forward kinematics did not converge after {iterations} iterations (leg residual {residual_mm:.3e} mm)"
    )]
    NotConverged {
        /// Iterations taken.
        iterations: usize,
        /// The largest leg-length residual at the last iterate, mm.
        residual_mm: f64,
    },
}

/// Errors in a robot configuration.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// The TOML text does not parse or has unknown or missing keys.
    #[error("{0}")]
    Toml(String),
    /// A value is out of its range.
    #[error("{key} = {value}: {reason}")]
    Invalid {
        /// The TOML key, with its table.
        key: &'static str,
        /// The value found.
        value: f64,
        /// What it must be.
        reason: &'static str,
    },
}

/// A text input that does not parse: where (line, and column where known) and what was
/// expected. File names are added by the caller, which knows them.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("line {line}{}: {message}", column.as_ref().map(|c| format!(", column {c}")).unwrap_or_default())]
pub struct ParseError {
    /// 1-based line number.
    pub line: u64,
    /// The column: a 1-based character position or a CSV column name.
    pub column: Option<String>,
    /// What was expected and what was found.
    pub message: String,
}

impl ParseError {
    /// A parse error at a line, with no column.
    ///
    /// ```
    /// let e = trimule::ParseError::at_line(3, "empty record");
    /// assert_eq!(e.to_string(), "line 3: empty record");
    /// ```
    #[must_use]
    pub fn at_line(line: u64, message: impl Into<String>) -> Self {
        Self { line, column: None, message: message.into() }
    }

    /// A parse error at a line and column.
    ///
    /// ```
    /// let e = trimule::ParseError::at(3, "wx", "expected a number, found \"a\"");
    /// assert_eq!(e.to_string(), "line 3, column wx: expected a number, found \"a\"");
    /// ```
    #[must_use]
    pub fn at(line: u64, column: impl Into<String>, message: impl Into<String>) -> Self {
        Self { line, column: Some(column.into()), message: message.into() }
    }
}

/// Errors of B-spline construction and interpolation.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SplineError {
    /// Not enough data points for the degree.
    #[error("{count} points given, at least {needed} needed")]
    TooFewPoints {
        /// Points given.
        count: usize,
        /// Points needed.
        needed: usize,
    },
    /// Two consecutive data points coincide: the chord between them is zero (Eq. 20).
    #[error("point {index} repeats point {}: consecutive points must differ", index - 1)]
    DuplicatePoint {
        /// 0-based index of the second of the two points.
        index: usize,
    },
    /// A data point has a NaN or infinite component.
    #[error("point {index} is not finite")]
    NonFinite {
        /// 0-based index of the point.
        index: usize,
    },
    /// A data set does not have one value per parameter.
    #[error("{count} values given for {expected} parameters")]
    WrongCount {
        /// Values given.
        count: usize,
        /// Parameters of the interpolation.
        expected: usize,
    },
    /// The knots or control points do not make a valid clamped B-spline.
    #[error("invalid B-spline: {reason}")]
    InvalidKnots {
        /// What is wrong.
        reason: String,
    },
    /// The collocation matrix is singular (the parameters violate Schoenberg-Whitney).
    #[error("the interpolation system is singular at row {row}")]
    SingularSystem {
        /// The row whose pivot vanished.
        row: usize,
    },
}

/// Errors of tool path construction, sampling and correction.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum PathError {
    /// The splines could not be built.
    #[error(transparent)]
    Spline(#[from] SplineError),
    /// A pose along the path is undefined or out of reach.
    #[error("at u = {u}: {source}")]
    Kinematics {
        /// Path parameter.
        u: f64,
        /// What went wrong.
        source: KinematicsError,
    },
    /// The correction passes did not bring every sample out of the singular cone.
    #[error(
        "the path is still singular after {passes} correction passes: eps = {eps_min:.3e} rad at u = {u}"
    )]
    NotResolved {
        /// Passes made.
        passes: usize,
        /// Parameter of the worst remaining sample.
        u: f64,
        /// Its `eps`, rad.
        eps_min: f64,
    },
    /// A setting is out of range.
    #[error("invalid setting: {reason}")]
    InvalidSettings {
        /// What is wrong.
        reason: String,
    },
}

/// Errors of motion planning and simulation.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum MotionError {
    /// A setting is out of range.
    #[error("invalid setting: {reason}")]
    InvalidSettings {
        /// What is wrong.
        reason: String,
    },
    /// Kinematics failed at a sample.
    #[error("at t = {t:.3} s: {source}")]
    Kinematics {
        /// Time, s.
        t: f64,
        /// What went wrong.
        source: KinematicsError,
    },
    /// The path failed at a sample.
    #[error("at t = {t:.3} s: {source}")]
    Path {
        /// Time, s.
        t: f64,
        /// What went wrong.
        source: PathError,
    },
    /// A spline needed for the motion could not be built.
    #[error(transparent)]
    Spline(#[from] SplineError),
}

/// Errors of the jobs on a whole cutter-location program, naming the lines concerned.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum CamError {
    /// A CAM point has no pose.
    #[error("line {line}: {source}")]
    Point {
        /// Its line.
        line: u64,
        /// Why.
        source: KinematicsError,
    },
    /// A stretch of a move could not be interpolated or corrected.
    #[error("lines {first_line}-{last_line}: {source}")]
    Path {
        /// First line of the stretch.
        first_line: u64,
        /// Last line of the stretch.
        last_line: u64,
        /// Why.
        source: PathError,
    },
    /// A stretch of a move could not be turned into joint motion.
    #[error("lines {first_line}-{last_line}: {source}")]
    Motion {
        /// First line of the stretch.
        first_line: u64,
        /// Last line of the stretch.
        last_line: u64,
        /// Why.
        source: MotionError,
    },
}
