//! The program-level view of a cutter-location file: operations, continuous moves, and CL
//! points in millimetres in the program frame, with the time the tool stands still, the
//! records passed through and the warnings. CLSF, CSV tool paths and bare tables read into it.

use std::ops::Range;

use nalgebra::Vector3;

/// The farthest a CAM point may lie, mm (a kilometre): a NURBS control point beyond it from
/// its program's origin is refused as it is read (its curve's sampling would run to the cap
/// of generated points), and a CAM point beyond it from the robot, once placed, is an error of
/// its own line before any length or sample count is worked out from it; the automatic
/// placement passes over such points.
pub(crate) const FARTHEST_POINT_MM: f64 = 1e6;

/// A tool path as operations of continuous moves over one flat list of CL points.
///
/// The points of all operations lie in `points`, in file order; operations and moves hold
/// ranges into it, so a million-point path is one allocation. Positions are in millimetres
/// in the program frame (the parent of every `MSYS`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ClProgram {
    /// Every CL point, in order.
    pub points: Vec<ClPoint>,
    /// The operations, in order.
    pub operations: Vec<Operation>,
    /// Where the tool stands still and for how long (`DELAY/`, a cycle's dwell), in file
    /// order: time the robot spends, which a plan, its cycle time and its program must hold.
    pub dwells: Vec<Dwell>,
    /// Where `FROM/` records say the tool starts, in file order.
    pub starts: Vec<ToolStart>,
    /// The records read and passed through (not interpreted: the spindle, coolant, text for
    /// the operator, ...), by name in order of first appearance, with their counts.
    pub passed_through: Vec<PassedThrough>,
    /// What the reader noticed that did not stop it, each naming its line.
    pub warnings: Vec<ClWarning>,
}

/// Time the tool stands still at a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dwell {
    /// Index in [`ClProgram::points`] of the point the tool stands at; `None` before the
    /// first point (the tool stands where it starts).
    pub point: Option<usize>,
    /// How long, s.
    pub seconds: f64,
    /// The line of the record that asks for it (the `DELAY/`, or a cycle's hole `GOTO`).
    pub line: u64,
}

/// A `FROM/` record: where the tool is before the motion that follows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToolStart {
    /// Tool tip, mm, program frame.
    pub position: Vector3<f64>,
    /// CAM tool axis, program frame (the record's, else the one in effect).
    pub axis: Vector3<f64>,
    /// The record's line.
    pub line: u64,
}

/// Records of one name passed through.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PassedThrough {
    /// The record's major word, upper case (`SPINDL`, `COOLNT`, `PPRINT`, ...).
    pub name: String,
    /// How many.
    pub count: usize,
    /// The line of the first.
    pub first_line: u64,
}

/// Something the reader noticed that did not stop it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ClWarning {
    /// The line it concerns.
    pub line: u64,
    /// What, and what trimule did.
    pub message: String,
}

impl std::fmt::Display for ClWarning {
    /// `line N: message`, as errors are written.
    ///
    /// ```
    /// let w = trimule::formats::ClWarning { line: 4, message: "look".into() };
    /// assert_eq!(w.to_string(), "line 4: look");
    /// ```
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
}

impl ClProgram {
    /// A program of one unnamed operation with one move through all of `points`: what a
    /// table of points reads into.
    pub(crate) fn one_move(points: Vec<ClPoint>) -> Self {
        let n = points.len();
        let operation = Operation {
            line: points.first().map_or(1, |p| p.line),
            points: 0..n,
            moves: vec![Move { points: 0..n, ..Move::default() }],
            ..Operation::default()
        };
        Self { points, operations: vec![operation], ..Self::default() }
    }

    /// The points of a move (or of any range of this program's points).
    ///
    /// ```
    /// use trimule::formats::parse_clsf;
    /// let file = parse_clsf(b"GOTO/0,0,0\nGOTO/1,0,0\nRAPID\nGOTO/1,0,5\nGOTO/2,0,5\n")?;
    /// let program = file.program(&Default::default())?;
    /// let moves = &program.operations[0].moves;
    /// assert_eq!(moves.len(), 2);
    /// let second = program.points_of(&moves[1].points);
    /// assert!(second[0].rapid && !second[1].rapid);
    /// assert_eq!(second[1].position.x, 2.0);
    /// # Ok::<(), trimule::formats::ParseError>(())
    /// ```
    #[must_use]
    pub fn points_of(&self, range: &Range<usize>) -> &[ClPoint] {
        self.points.get(range.clone()).unwrap_or_default()
    }

    /// The time the tool stands still in all ([`ClProgram::dwells`]), s.
    ///
    /// ```
    /// use trimule::formats::parse_clsf;
    /// let file = parse_clsf(b"GOTO/0,0,0\nDELAY/1.5\nGOTO/1,0,0\nDELAY/0.25\n")?;
    /// assert_eq!(file.program(&Default::default())?.dwell_seconds(), 1.75);
    /// # Ok::<(), trimule::formats::ParseError>(())
    /// ```
    #[must_use]
    pub fn dwell_seconds(&self) -> f64 {
        self.dwells.iter().map(|d| d.seconds).sum()
    }
}

/// Whether a tip's motion `d` (mm) runs along the CAM axis `axis`: its sideways travel within
/// 1e-3 of its length plus 1e-4 mm, what CAM systems' 4-decimal coordinates leave. Into a hole
/// or out of it, the tool moves so.
pub(crate) fn along_axis(d: &Vector3<f64>, axis: &Vector3<f64>) -> bool {
    let axis = axis.normalize();
    (d - axis * d.dot(&axis)).norm() <= 1e-3 * d.norm() + 1e-4
}

/// One operation: a `TOOL PATH` ... `END-OF-PATH` block, or the points of a file that has
/// none.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Operation {
    /// The `TOOL PATH` name; `None` for points outside any `TOOL PATH`.
    pub name: Option<String>,
    /// Index of the `TOOL PATH` record, if any.
    pub record: Option<usize>,
    /// 1-based line where the operation starts.
    pub line: u64,
    /// The tool diameter from the `TLDATA` in effect, mm.
    pub tool_diameter: Option<f64>,
    /// The tool's lower (corner) radius from a `TLDATA/MILL`, mm.
    pub corner_radius: Option<f64>,
    /// The chord tolerance the program states, mm: the smaller of the `INTOL` and `OUTTOL`
    /// in effect (the band the CAM system allowed on either side of the part).
    pub tolerance: Option<f64>,
    /// Its points, a range of [`ClProgram::points`].
    pub points: Range<usize>,
    /// Its continuous moves, in order.
    pub moves: Vec<Move>,
}

impl Operation {
    /// The end-mill radius `r` for surface-error estimates: half the `TLDATA` diameter.
    ///
    /// ```
    /// use trimule::formats::parse_clsf;
    /// let text = b"TOOL PATH/P1,TOOL,EM\nTLDATA/MILL,32.0000,5.0000,75.0000,0.0000,0.0000\nGOTO/0,0,0\nEND-OF-PATH\n";
    /// let program = parse_clsf(text)?.program(&Default::default())?;
    /// assert_eq!(program.operations[0].tool_radius(), Some(16.0));
    /// # Ok::<(), trimule::formats::ParseError>(())
    /// ```
    #[must_use]
    pub fn tool_radius(&self) -> Option<f64> {
        self.tool_diameter.map(|d| d / 2.0)
    }
}

/// A continuous move: points joined by cutting motion. A move that follows a `RAPID` starts
/// with the rapid's end point (marked [`ClPoint::rapid`]): the motion to it is not cutting,
/// the motion from it is.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Move {
    /// Its points, a range of [`ClProgram::points`].
    pub points: Range<usize>,
    /// Its NURBS curves, in order, each also sampled into points of the move.
    pub curves: Vec<NurbsCurve>,
    /// `CIRCLE` arcs of the move, in order: the programmed path between their points is the
    /// arc, not the chords.
    pub arcs: Vec<CircleArc>,
}

/// A `CIRCLE` arc of a move: the points from [`CircleArc::from`] to [`CircleArc::to`] lie on
/// it (those between are generated), and the tool turns clockwise about `axis` (the NX
/// convention; an arc written `COUNTERCLOCKWISE` is held with its axis reversed), a change of
/// radius or height between the ends spread linearly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CircleArc {
    /// Index in [`ClProgram::points`] of the point the arc starts from.
    pub from: usize,
    /// Index of its end point, the `GOTO` after the `CIRCLE`.
    pub to: usize,
    /// A point on its axis, mm, program frame.
    pub center: Vector3<f64>,
    /// Its axis, a unit vector in the program frame.
    pub axis: Vector3<f64>,
}

/// A `NURBS/` curve as written, and the points it was sampled into.
///
/// It runs from [`NurbsCurve::start`], the tool position before it, which is the point
/// [`NurbsCurve::after`] unless another curve came between, to its last control point
/// (the reading is documented in [`crate::formats::Nurbs`]). Control points are in mm in the
/// program frame; knots are as written.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NurbsCurve {
    /// Index of the `NURBS/` record.
    pub record: usize,
    /// Its line.
    pub line: u64,
    /// Index in [`ClProgram::points`] of the last point before the curve.
    pub after: usize,
    /// Where the curve starts, mm, program frame.
    pub start: Vector3<f64>,
    /// The `KNOT/` values, in order.
    pub knots: Vec<f64>,
    /// The `CNTRL/` points, mm, program frame.
    pub control_points: Vec<Vector3<f64>>,
    /// The `CNTRL/` weights, when every control point has one.
    pub weights: Option<Vec<f64>>,
    /// The points sampled on it (after its start, up to its end), a range of
    /// [`ClProgram::points`], each [`ClPoint::generated`].
    pub points: Range<usize>,
    /// The curve's parameter at the point `after + k` of [`ClProgram::points`], for `k` in
    /// `0..params.len()`: its start, then each sampled point. When the cutting `GOTO` after the
    /// curve repeats its end, that `GOTO` takes the last sampled point's place (and parameter).
    pub params: Vec<f64>,
}

impl NurbsCurve {
    /// The curve, ready to evaluate.
    ///
    /// # Errors
    /// [`crate::formats::NurbsError`] when its records do not make a curve.
    ///
    /// ```
    /// let text = b"GOTO/0,0,0,0,0,1\nNURBS/\nKNOT/0.5,1\nCNTRL/1,1,0\nCNTRL/2,1,0\nCNTRL/3,0,0\nCNTRL/4,0,0\n";
    /// let program = trimule::formats::parse_clsf(text)?.program(&Default::default())?;
    /// let curve = &program.operations[0].moves[0].curves[0];
    /// assert_eq!(curve.nurbs().unwrap().point_at(1.0), nalgebra::Vector3::new(4.0, 0.0, 0.0));
    /// assert_eq!(program.points[curve.points.end - 1].position, nalgebra::Vector3::new(4.0, 0.0, 0.0));
    /// # Ok::<(), trimule::formats::ParseError>(())
    /// ```
    pub fn nurbs(&self) -> Result<crate::formats::Nurbs, crate::formats::NurbsError> {
        crate::formats::Nurbs::from_records(
            self.start,
            &self.knots,
            &self.control_points,
            self.weights.as_deref(),
        )
    }
}

/// Where a point's tool axis comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AxisSource {
    /// Written on the point's own record.
    Written,
    /// Kept from an earlier record (a 3-number `GOTO`, or a point on an arc or a curve).
    Inherited,
    /// No axis was written before: the default `(0, 0, 1)` of the frame.
    Default,
}

/// A feed, converted to millimetres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Feed {
    /// mm/min.
    PerMinute(f64),
    /// mm per spindle revolution.
    PerRevolution(f64),
}

/// What made a CL point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PointSource {
    /// Its own `GOTO` (or a row of a CSV path or table): written back by `fix`.
    Record,
    /// Generated on a `CIRCLE` arc.
    Arc,
    /// Generated on a `NURBS/` curve.
    Curve,
    /// Generated by a canned cycle at a hole's `GOTO`.
    Cycle,
    /// A `GOHOME`: the tool goes back to its start.
    Gohome,
    /// A `GODLTA`: an incremental move.
    Godlta,
}

/// How a point belongs to a hole: its tool axis is the hole's axis, and `fix` must leave it
/// as it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum HoleMotion {
    /// A plunge (or its retract) written as `GOTO`s: a cutting move along the tool axis with
    /// the axis unchanged.
    Plunge,
    /// A drilling cycle (`DRILL`, `DEEP`, `BRKCHP`, ...).
    Drill,
    /// A tapping cycle: the feed in and out must be synchronised with the spindle.
    Tap,
    /// A boring or reaming cycle: the spindle may have to stop or orient at the bottom.
    Bore,
}

impl HoleMotion {
    /// Whether the motion needs the spindle synchronised with the feed (or stopped), which
    /// the controller, not a joint program, must do.
    ///
    /// ```
    /// use trimule::formats::HoleMotion;
    /// assert!(HoleMotion::Tap.needs_the_spindle() && !HoleMotion::Drill.needs_the_spindle());
    /// ```
    #[must_use]
    pub fn needs_the_spindle(self) -> bool {
        matches!(self, Self::Tap | Self::Bore)
    }
}

/// One cutter-location point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClPoint {
    /// Index of its record: the `GOTO`, the `CIRCLE` or `NURBS/` for a point generated on
    /// an arc or a curve, the hole's `GOTO` for a cycle's, the `GOHOME` or `GODLTA` (for a
    /// CSV path or a table, the data row, counting from 0).
    pub record: usize,
    /// 1-based line of that record.
    pub line: u64,
    /// Tool tip, mm, program frame.
    pub position: Vector3<f64>,
    /// CAM tool axis `(i, j, k)`, from the tip toward the spindle, in the program frame, not
    /// negated and not normalised (CAM systems write unit vectors).
    pub axis: Vector3<f64>,
    /// Whether the axis was written on this point's record.
    pub axis_source: AxisSource,
    /// The feed in effect (also for rapid points, where it does not apply).
    pub feed: Option<Feed>,
    /// The motion to this point is a rapid: it starts a move and is itself not cutting.
    pub rapid: bool,
    /// Not a `GOTO` of its own (generated on an arc, a curve or by a cycle, or a `GOHOME` or
    /// `GODLTA`): never written back. The same as `source != PointSource::Record`.
    pub generated: bool,
    /// What made it.
    pub source: PointSource,
    /// The hole it makes, if any: its axis must not be changed.
    pub hole: Option<HoleMotion>,
}
