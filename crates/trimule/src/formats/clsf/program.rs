//! Builds the program-level view of parsed CLSF records: operations, moves split at RAPIDs,
//! CL points in mm in the program frame, arcs and NURBS curves sampled into points, canned
//! cycles expanded, dwells, the records passed through and the warnings.

use std::collections::HashMap;

use nalgebra::Vector3;

use crate::formats::cl_program::{
    AxisSource, CircleArc, ClPoint, ClProgram, ClWarning, Dwell, Feed, HoleMotion, Move,
    NurbsCurve, Operation, PassedThrough, PointSource, ToolStart, along_axis,
};
use crate::formats::{FARTHEST_POINT_MM, ParseError};

use crate::math::{Exact, Sig};

use super::arc::{Arc, ArcError, interior_points};
use super::cycle::{Cycle, CycleRecord, Reading, State};
use super::feeds::{Delay, FeedRate, FeedUnit};
use super::frame::Frame;
use super::records::{
    ArcDirection, Circle, Cntrl, Delta, Goto, Record, RecordKind, Tldata, ToolPathHeader, Units,
    numbers_of,
};
use super::text::BOM;
use super::words;

/// The chord tolerance used when none is given, mm.
pub const DEFAULT_CHORD_TOLERANCE_MM: f64 = 0.01;

/// At most this many points are generated on arcs in one program, so that a tiny tolerance
/// or a damaged file cannot exhaust memory (4e6 points are about 350 MB).
pub(crate) const MAX_GENERATED_POINTS: usize = 4_000_000;

/// Settings of the program-level view.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProgramOptions {
    chord_tolerance: f64,
}

impl Default for ProgramOptions {
    fn default() -> Self {
        Self { chord_tolerance: DEFAULT_CHORD_TOLERANCE_MM }
    }
}

impl ProgramOptions {
    /// Options with the chord tolerance for `CIRCLE` expansion, mm; `None` unless it is
    /// finite and positive.
    ///
    /// ```
    /// use trimule::formats::ProgramOptions;
    /// assert_eq!(ProgramOptions::with_chord_tolerance(0.002).unwrap().chord_tolerance(), 0.002);
    /// assert!(ProgramOptions::with_chord_tolerance(0.0).is_none());
    /// assert_eq!(ProgramOptions::default().chord_tolerance(), 0.01);
    /// ```
    #[must_use]
    pub fn with_chord_tolerance(mm: f64) -> Option<Self> {
        (mm.is_finite() && mm > 0.0).then_some(Self { chord_tolerance: mm })
    }

    /// The largest distance allowed between an arc and the chords that replace it, mm.
    ///
    /// ```
    /// assert_eq!(trimule::formats::ProgramOptions::default().chord_tolerance(), 0.01);
    /// ```
    #[must_use]
    pub fn chord_tolerance(&self) -> f64 {
        self.chord_tolerance
    }
}

/// A NURBS being collected from its `KNOT/` and `CNTRL/` records.
struct OpenCurve {
    curve: NurbsCurve,
    weights: Vec<f64>,
    last_record_line: u64,
}

struct OpenOperation {
    op: Operation,
    /// Opened by a `TOOL PATH`, so an `END-OF-PATH` must close it.
    named: bool,
    /// The current move: where its points start, and its curves.
    current: Option<Move>,
}

/// Where a record puts the tool: its record and line, the tip and the axis (program frame).
struct Placed {
    record: usize,
    line: u64,
    position: Vector3<f64>,
    axis: Vector3<f64>,
    axis_source: AxisSource,
}

pub(super) struct Builder {
    tolerance: f64,
    points: Vec<ClPoint>,
    operations: Vec<Operation>,
    open: Option<OpenOperation>,
    frame: Frame,
    units: Units,
    /// The last axis written, as written (file frame): 3-number GOTOs keep these numbers.
    axis: Option<Vector3<f64>>,
    feed: Option<Feed>,
    tool_diameter: Option<f64>,
    corner_radius: Option<f64>,
    /// `INTOL` and `OUTTOL` in effect, mm.
    tolerances: [Option<f64>; 2],
    rapid: bool,
    /// The canned cycle between `CYCLE/...` and `CYCLE/OFF`.
    cycle: Option<Box<Cycle>>,
    /// The line of a `CYCLE/ON` or `CYCLE/INIT` whose cycle has not been given yet.
    cycle_marker: Option<u64>,
    /// The spindle speed in force (`SPINDL/`), rev/min.
    rpm: Option<f64>,
    /// The line of a `MULTAX/OFF` in force.
    multax_off: Option<u64>,
    /// The last `FROM/`: where `GOHOME` without a position goes.
    from: Option<ToolStart>,
    dwells: Vec<Dwell>,
    starts: Vec<ToolStart>,
    passed: Vec<PassedThrough>,
    /// Index in `passed` by name.
    passed_index: HashMap<String, usize>,
    warnings: Vec<ClWarning>,
    /// The pending `CIRCLE`: its record, its line, and what it says.
    circle: Option<(usize, u64, Circle)>,
    curve: Option<OpenCurve>,
    /// The tool position, mm, program frame: the last point or the end of the last curve.
    position: Option<Vector3<f64>>,
    generated: usize,
    /// The line of the last record read.
    last_line: u64,
}

/// Builds the program view of `records`.
pub(crate) fn build(
    records: &[Record<'_>],
    options: &ProgramOptions,
) -> Result<ClProgram, ParseError> {
    let count = |f: fn(&RecordKind<'_>) -> bool| records.iter().filter(|r| f(&r.kind)).count();
    let gotos = count(|k| matches!(k, RecordKind::Goto(_)));
    // An arc at the default tolerance gives some tens of points; reserving for that keeps
    // the points vector from doubling past what it needs, and it is trimmed at the end.
    let circles = count(|k| matches!(k, RecordKind::Circle(_)));
    let mut b = Builder::new(options, gotos + 16 * circles);
    for (index, record) in records.iter().enumerate() {
        b.record(index, record)?;
    }
    b.finish()
}

impl Builder {
    /// A builder whose points vector is reserved for `points`.
    pub(super) fn new(options: &ProgramOptions, points: usize) -> Self {
        Self {
            tolerance: options.chord_tolerance,
            points: Vec::with_capacity(points),
            operations: Vec::new(),
            open: None,
            frame: Frame::identity(),
            units: Units::Millimetres,
            axis: None,
            feed: None,
            tool_diameter: None,
            corner_radius: None,
            tolerances: [None, None],
            rapid: false,
            cycle: None,
            cycle_marker: None,
            rpm: None,
            multax_off: None,
            from: None,
            dwells: Vec::new(),
            starts: Vec::new(),
            passed: Vec::new(),
            passed_index: HashMap::new(),
            warnings: Vec::new(),
            circle: None,
            curve: None,
            position: None,
            generated: 0,
            last_line: 1,
        }
    }

    /// Takes in the record `index`, in file order.
    pub(super) fn record(&mut self, index: usize, record: &Record<'_>) -> Result<(), ParseError> {
        let line = record.line;
        self.last_line = line;
        if index > 0 && record.raw.starts_with(BOM) {
            self.warn(
                line,
                "a UTF-8 byte-order mark in the middle of the file (two files joined?): the record after it is read",
            );
        }
        match &record.kind {
            RecordKind::Comment(_) | RecordKind::Blank => {}
            RecordKind::Multax(on) => self.multax_off = (!on).then_some(line),
            RecordKind::Other(word) => self.other(word, record.raw, line)?,
            RecordKind::Fedrat(f) => self.feed = Some(self.feed_of(*f)),
            RecordKind::Spindl(rpm) => {
                self.rpm = *rpm;
                self.pass("SPINDL", line);
            }
            RecordKind::Tldata(t) => self.tool_data(t),
            RecordKind::Cycle(c) => self.cycle_record(c, line)?,
            RecordKind::Tlaxis(a) => {
                self.no_pending_circle(line)?;
                self.axis = Some(*a);
            }
            RecordKind::From(g) => self.tool_start(g, line)?,
            RecordKind::Gohome(home) => self.gohome(index, home.as_deref(), line)?,
            RecordKind::Godlta(d) => self.godlta(index, *d, line)?,
            RecordKind::Delay(d) => self.dwell(d, line)?,
            RecordKind::Goto(g) => self.goto(index, g, line)?,
            RecordKind::Rapid => {
                self.no_pending_circle(line)?;
                self.close_curve()?;
                self.rapid = true;
            }
            RecordKind::Msys(m) => {
                self.no_pending_circle(line)?;
                self.frame = m.frame().scaled(self.units.to_mm());
            }
            RecordKind::Units(u) => {
                self.no_pending_circle(line)?;
                self.units = *u;
            }
            RecordKind::ToolPath(t) => self.tool_path(index, t, line)?,
            RecordKind::EndOfPath => {
                self.no_pending_circle(line)?;
                self.close_curve()?;
                self.close_operation();
            }
            RecordKind::Circle(c) => self.circle_start(index, c, line)?,
            RecordKind::Nurbs => self.nurbs_start(index, line)?,
            RecordKind::Knot(knots) => self.knots(knots, line)?,
            RecordKind::Cntrl(c) => self.control_point(c, line)?,
        }
        Ok(())
    }

    /// `TLDATA`: the tool's diameter and corner radius, for the operation open and those after.
    fn tool_data(&mut self, t: &Tldata<'_>) {
        let scale = self.units.to_mm();
        self.tool_diameter = t.diameter().map(|d| d * scale);
        self.corner_radius = if t.tool_type.eq_ignore_ascii_case("MILL") {
            t.numbers.get(1).map(|r| r * scale)
        } else {
            None
        };
        if let Some(open) = &mut self.open {
            open.op.tool_diameter = self.tool_diameter;
            open.op.corner_radius = self.corner_radius;
        }
    }

    /// `CYCLE/`: a canned cycle for the `GOTO`s after it, its end, or a marker that one follows.
    fn cycle_record(&mut self, c: &CycleRecord, line: u64) -> Result<(), ParseError> {
        self.no_pending_circle(line)?;
        self.close_curve()?;
        let state = State { scale: self.units.to_mm(), rpm: self.rpm, feed: self.feed };
        match c.reading(&state, line)? {
            Reading::Off => {
                self.cycle = None;
                self.cycle_marker = None;
            }
            Reading::Marker => self.cycle_marker = Some(line),
            Reading::Cycle(mut cycle) => {
                if cycle.pecks_unknown {
                    self.warn(
                            line,
                            format!(
                                "CYCLE/{} gives no peck depth: each hole is planned as one feed to its depth, without the pecks' retracts and their time",
                                c.name()
                            ),
                        );
                }
                cycle.initial = self.position;
                self.cycle = Some(cycle);
                self.cycle_marker = None;
            }
        }
        Ok(())
    }

    /// `FROM/`: where the tool is; the move ends there, and the motion after starts from it.
    fn tool_start(&mut self, g: &Goto, line: u64) -> Result<(), ParseError> {
        // The tool is here; the motion that follows starts from it.
        self.no_pending_circle(line)?;
        self.close_curve()?;
        self.close_move();
        self.rapid = false;
        let position = self.map_position(g, line, "FROM")?;
        if let Some(a) = g.axis {
            self.axis = Some(a);
        }
        let axis = self.frame.axis_to_parent(&self.axis.unwrap_or_else(Vector3::z));
        let start = ToolStart { position, axis, line };
        self.starts.push(start);
        self.from = Some(start);
        self.position = Some(position);
        Ok(())
    }

    /// `DELAY/`: the tool stands at the last point for a time, in seconds or revolutions.
    fn dwell(&mut self, d: &Delay, line: u64) -> Result<(), ParseError> {
        self.no_pending_circle(line)?;
        let seconds = match *d {
            Delay::Seconds(t) => t,
            Delay::Revolutions(n) => match self.rpm {
                Some(rpm) if rpm > 0.0 => n / rpm * 60.0,
                _ => {
                    return Err(ParseError::at_line(
                        line,
                        format!(
                            "DELAY/REV,{n}: a dwell in spindle revolutions, and no SPINDL/ speed in force: its time is unknown; add SPINDL/RPM,n before it or give the dwell in seconds"
                        ),
                    ));
                }
            },
        };
        let point = self.points.len().checked_sub(1);
        self.dwells.push(Dwell { point, seconds, line });
        Ok(())
    }

    /// `GOTO/`: a CL point, the end of a pending `CIRCLE`, or a hole of the cycle in force.
    fn goto(&mut self, index: usize, g: &Goto, line: u64) -> Result<(), ParseError> {
        self.close_curve()?;
        let position = self.map_position(g, line, "GOTO")?;
        if let (Some(_), Some(off)) = (g.axis, self.multax_off) {
            self.warn(
                    line,
                    format!(
                        "GOTO with a tool axis after MULTAX/OFF (line {off}): the axis is read as written"
                    ),
                );
            self.multax_off = None;
        }
        let (file_axis, axis_source) = match (g.axis, self.axis) {
            (Some(a), _) => (a, AxisSource::Written),
            (None, Some(a)) => (a, AxisSource::Inherited),
            (None, None) => (Vector3::z(), AxisSource::Default),
        };
        self.axis = Some(file_axis);
        let axis = self.frame.axis_to_parent(&file_axis);
        let rapid = std::mem::take(&mut self.rapid);
        let at = Placed { record: index, line, position, axis, axis_source };
        let point = self.point(at, rapid, PointSource::Record);
        if let Some(cycle) = self.cycle.take() {
            if self.circle.is_some() {
                return Err(ParseError::at_line(
                    line,
                    "GOTO in a canned cycle cannot end a CIRCLE: expected CYCLE/OFF before the arc",
                ));
            }
            let done = self.hole(&cycle, &point);
            self.cycle = Some(cycle);
            return done;
        }
        if let Some(marker) = self.cycle_marker {
            return Err(ParseError::at_line(
                line,
                format!(
                    "GOTO after CYCLE/ON or CYCLE/INIT (line {marker}) but before any cycle type: expected CYCLE/DRILL,... (or CYCLE/OFF) first"
                ),
            ));
        }
        if let Some((circle_index, circle_line, circle)) = self.circle.take() {
            self.arc(circle_index, circle_line, &circle, &point)?;
        }
        if !point.rapid {
            self.drop_curve_end_at(&point.position);
        }
        self.push(point, line);
        Ok(())
    }

    /// `TOOL PATH/`: a named operation starts.
    fn tool_path(
        &mut self,
        index: usize,
        t: &ToolPathHeader<'_>,
        line: u64,
    ) -> Result<(), ParseError> {
        self.no_pending_circle(line)?;
        self.close_curve()?;
        if let Some(open) = self.open.as_ref().filter(|o| o.named) {
            return Err(ParseError::at_line(
                line,
                format!(
                    "TOOL PATH/{} starts before the END-OF-PATH of TOOL PATH/{} (line {})",
                    t.name,
                    open.op.name.as_deref().unwrap_or_default(),
                    open.op.line
                ),
            ));
        }
        self.close_operation();
        self.open_operation(Some(t.name.to_string()), Some(index), line, true);
        Ok(())
    }

    /// `CIRCLE/`: an arc from the tool's position, ended by the next `GOTO`.
    fn circle_start(&mut self, index: usize, c: &Circle, line: u64) -> Result<(), ParseError> {
        self.curve_start("CIRCLE", "an arc", line)?;
        self.circle = Some((index, line, *c));
        Ok(())
    }

    /// `NURBS/`: a curve from the tool's position, its `KNOT/` and `CNTRL/` records to come.
    fn nurbs_start(&mut self, index: usize, line: u64) -> Result<(), ParseError> {
        let start = self.curve_start("NURBS/", "a curve", line)?;
        self.curve = Some(OpenCurve {
            curve: NurbsCurve {
                record: index,
                line,
                after: self.points.len() - 1,
                start,
                ..NurbsCurve::default()
            },
            weights: Vec::new(),
            last_record_line: line,
        });
        Ok(())
    }

    /// Where an arc or a curve (the record `what`, a motion of `shape`) starts: the tool's
    /// position in a move. After a `RAPID`, or with no point before it, it is refused.
    fn curve_start(
        &mut self,
        what: &str,
        shape: &str,
        line: u64,
    ) -> Result<Vector3<f64>, ParseError> {
        if self.rapid {
            return Err(ParseError::at_line(
                line,
                format!("{what} after RAPID: a rapid move cannot be {shape}; expected a GOTO"),
            ));
        }
        self.no_pending_circle(line)?;
        self.close_curve()?;
        match (self.position, self.in_move()) {
            // The start is a curve's first control point and an arc's first point: one
            // beyond any machine's reach sends the sampling to its cap, as a far CNTRL/ does.
            (Some(start), true) if !(start.amax() <= FARTHEST_POINT_MM) => {
                Err(ParseError::at_line(
                    line,
                    format!(
                        "{what} starts from a point {} mm from the origin, beyond any machine's reach (a corrupt number in the GOTO before it?)",
                        Sig(start.amax())
                    ),
                ))
            }
            (Some(start), true) => Ok(start),
            _ => Err(ParseError::at_line(
                line,
                format!("{what} has no start point: expected a GOTO before it in the operation"),
            )),
        }
    }

    /// `KNOT/`: knot values of the open curve, not decreasing.
    fn knots(&mut self, knots: &[f64], line: u64) -> Result<(), ParseError> {
        self.no_pending_circle(line)?;
        let Some(open) = &mut self.curve else {
            return Err(ParseError::at_line(
                line,
                "KNOT/ outside a NURBS: expected NURBS/ before it",
            ));
        };
        for &k in knots.iter() {
            if let Some(&last) = open.curve.knots.last().filter(|&&last| k < last) {
                return Err(ParseError::at_line(
                    line,
                    format!(
                        "KNOT/: knot values must not decrease, but {} follows {}",
                        Exact(k),
                        Exact(last)
                    ),
                ));
            }
            open.curve.knots.push(k);
        }
        open.last_record_line = line;
        Ok(())
    }

    /// `CNTRL/`: a control point (and weight) of the open curve.
    fn control_point(&mut self, c: &Cntrl, line: u64) -> Result<(), ParseError> {
        self.no_pending_circle(line)?;
        let p = self.frame.point_to_parent(&(c.point * self.units.to_mm()));
        let Some(open) = &mut self.curve else {
            return Err(ParseError::at_line(
                line,
                "CNTRL/ outside a NURBS: expected NURBS/ before it",
            ));
        };
        // A curve lies within its control points' hull: a point beyond any machine's reach
        // would send the sampling to its cap (4e6 points) for a file of a few lines.
        if !(p.amax() <= FARTHEST_POINT_MM) {
            return Err(ParseError::at_line(
                line,
                format!(
                    "CNTRL/ point at {} mm from the origin, beyond any machine's reach (a corrupt number?)",
                    Sig(p.amax())
                ),
            ));
        }
        open.curve.control_points.push(p);
        open.weights.extend(c.weight);
        open.last_record_line = line;
        Ok(())
    }

    /// A record of no kind of its own: read (`INTOL`, `OUTTOL`, `CSYS`), refused, or passed
    /// through and counted ([`words`]).
    fn other(&mut self, word: &str, raw: &[u8], line: u64) -> Result<(), ParseError> {
        // The name is the first word: `PPRINT SOME TEXT` is a `PPRINT`.
        let name = word.split_whitespace().next().unwrap_or_default().to_ascii_uppercase();
        match name.as_str() {
            "INTOL" | "OUTTOL" => {
                let value = numbers_of(raw).first().copied().flatten();
                let Some(value) = value.filter(|v| *v >= 0.0) else {
                    return Err(ParseError::at_line(
                        line,
                        format!("{name}: expected one tolerance, a number not below zero"),
                    ));
                };
                let slot = usize::from(name == "OUTTOL");
                self.tolerances[slot] = Some(value * self.units.to_mm());
                let stated = self.stated_tolerance();
                if let Some(open) = &mut self.open {
                    open.op.tolerance = stated;
                }
                return Ok(());
            }
            "CSYS" => return csys(raw, line),
            "ORIGIN" => self.warn(
                line,
                "ORIGIN/ sets the machine's program zero, which the part's placement decides here: passed through",
            ),
            _ => {}
        }
        if let Some(why) = words::refusal(&name) {
            return Err(ParseError::at_line(line, format!("{name} is refused: {why}")));
        }
        if let Some(motion) = words::misspelt(&name) {
            return Err(ParseError::at_line(
                line,
                format!(
                    "{name}: unknown record, close to {motion}: a misspelt {motion}? A record that may move the tool is not passed through; correct the word"
                ),
            ));
        }
        let numbers = numbers_of(raw);
        if matches!(numbers.len(), 3 | 6)
            && numbers.iter().all(Option::is_some)
            && words::may_be_a_position(&name)
        {
            self.warn(
                line,
                format!(
                    "{name}/ with {} numbers is not a record trimule knows: passed through; if it moves the tool, that motion is missing",
                    numbers.len()
                ),
            );
        }
        self.pass(&name, line);
        Ok(())
    }

    /// A point a record of its own makes, at the feed in force.
    fn point(&self, at: Placed, rapid: bool, source: PointSource) -> ClPoint {
        ClPoint {
            record: at.record,
            line: at.line,
            position: at.position,
            axis: at.axis,
            axis_source: at.axis_source,
            feed: self.feed,
            rapid,
            generated: source != PointSource::Record,
            source,
            hole: None,
        }
    }

    /// Counts a record passed through.
    fn pass(&mut self, name: &str, line: u64) {
        match self.passed_index.get(name) {
            Some(&k) => self.passed[k].count += 1,
            None => {
                self.passed_index.insert(name.to_owned(), self.passed.len());
                self.passed.push(PassedThrough {
                    name: name.to_owned(),
                    count: 1,
                    first_line: line,
                });
            }
        }
    }

    fn warn(&mut self, line: u64, message: impl Into<String>) {
        self.warnings.push(ClWarning { line, message: message.into() });
    }

    /// A record's position in mm in the program frame.
    fn map_position(&self, g: &Goto, line: u64, what: &str) -> Result<Vector3<f64>, ParseError> {
        let position = self.frame.point_to_parent(&(g.position * self.units.to_mm()));
        if !position.iter().all(|v| v.is_finite()) {
            return Err(ParseError::at_line(
                line,
                format!("{what}: the position is out of range once mapped through MSYS and UNITS"),
            ));
        }
        Ok(position)
    }

    /// The tool axis in effect, program frame.
    fn axis_in_effect(&self) -> (Vector3<f64>, AxisSource) {
        match self.axis {
            Some(a) => (self.frame.axis_to_parent(&a), AxisSource::Inherited),
            None => (Vector3::z(), AxisSource::Default),
        }
    }

    /// `GOHOME`: a rapid back to its position, else to the last `FROM`; the move ends there.
    fn gohome(&mut self, index: usize, home: Option<&Goto>, line: u64) -> Result<(), ParseError> {
        self.no_pending_circle(line)?;
        self.close_curve()?;
        let (position, axis) = match home {
            Some(g) => {
                if let Some(a) = g.axis {
                    self.axis = Some(a);
                }
                (self.map_position(g, line, "GOHOME")?, self.axis_in_effect().0)
            }
            None => match self.from {
                Some(from) => (from.position, from.axis),
                None => {
                    return Err(ParseError::at_line(
                        line,
                        "GOHOME without a position and no FROM/ before it: where the tool goes is unknown; write GOHOME/x,y,z",
                    ));
                }
            },
        };
        let axis_source = if home.is_some_and(|g| g.axis.is_some()) {
            AxisSource::Written
        } else {
            AxisSource::Inherited
        };
        self.rapid = false;
        let at = Placed { record: index, line, position, axis, axis_source };
        let point = self.point(at, true, PointSource::Gohome);
        self.push(point, line);
        self.close_move();
        Ok(())
    }

    /// `GODLTA`: a move from where the tool is, by a vector or along the tool axis.
    fn godlta(&mut self, index: usize, delta: Delta, line: u64) -> Result<(), ParseError> {
        self.no_pending_circle(line)?;
        self.close_curve()?;
        if self.cycle.is_some() {
            return Err(ParseError::at_line(
                line,
                "GODLTA inside a canned cycle: trimule reads a cycle's holes from GOTOs only; expected CYCLE/OFF before it",
            ));
        }
        let Some(from) = self.position else {
            return Err(ParseError::at_line(
                line,
                "GODLTA moves from where the tool is, and no position comes before it: expected a GOTO or FROM first",
            ));
        };
        let scale = self.units.to_mm();
        let (axis, _) = self.axis_in_effect();
        let by = match delta {
            Delta::AlongAxis(d) => axis.normalize() * (d * scale),
            Delta::By(v) => self.frame.axis_to_parent(&(v * scale)),
        };
        let position = from + by;
        if !position.iter().all(|v| v.is_finite()) {
            return Err(ParseError::at_line(line, "GODLTA: the position is out of range"));
        }
        let rapid = std::mem::take(&mut self.rapid);
        let at = Placed { record: index, line, position, axis, axis_source: AxisSource::Inherited };
        let point = self.point(at, rapid, PointSource::Godlta);
        self.push(point, line);
        Ok(())
    }

    fn in_move(&self) -> bool {
        self.open.as_ref().is_some_and(|o| o.current.is_some())
    }

    fn feed_of(&self, f: FeedRate) -> Feed {
        match f.unit {
            FeedUnit::MmPerMinute => Feed::PerMinute(f.value),
            FeedUnit::MmPerRevolution => Feed::PerRevolution(f.value),
            FeedUnit::InchPerMinute => Feed::PerMinute(f.value * 25.4),
            FeedUnit::InchPerRevolution => Feed::PerRevolution(f.value * 25.4),
            FeedUnit::Unspecified => Feed::PerMinute(f.value * self.units.to_mm()),
        }
    }

    fn no_pending_circle(&self, line: u64) -> Result<(), ParseError> {
        match self.circle {
            Some((_, circle_line, _)) => Err(ParseError::at_line(
                line,
                format!(
                    "CIRCLE at line {circle_line} is not followed by the GOTO of its end point"
                ),
            )),
            None => Ok(()),
        }
    }

    fn arc(
        &mut self,
        index: usize,
        line: u64,
        circle: &Circle,
        end: &ClPoint,
    ) -> Result<(), ParseError> {
        // `position` was checked when the CIRCLE was read.
        let Some(start) = self.position else { return Ok(()) };
        let center = self.frame.point_to_parent(&(circle.center * self.units.to_mm()));
        // The arc turns clockwise about `axis` (NX's convention): a counterclockwise one turns
        // clockwise about the opposite axis.
        let axis = self.frame.axis_to_parent(&circle.axis)
            * if circle.direction == Some(ArcDirection::Counterclockwise) { -1.0 } else { 1.0 };
        // A 6-number CIRCLE: the arc starts where the tool is.
        let radius = circle.radius.map_or_else(
            || {
                let a = axis.normalize();
                let r = start - center;
                (r - a * r.dot(&a)).norm()
            },
            |r| r * self.units.to_mm(),
        );
        if !(radius > 1e-9) {
            return Err(ParseError::at_line(
                line,
                "CIRCLE without a radius: the tool is on the arc's axis, so the arc has no radius",
            ));
        }
        // An arc lies within its radius of its centre: one beyond any machine's reach would be
        // sampled to the cap of generated points (4e6) for a file of a few lines.
        if !(center.amax() + radius <= FARTHEST_POINT_MM) {
            return Err(ParseError::at_line(
                line,
                format!(
                    "CIRCLE of radius {} mm about a centre {} mm from the origin, beyond any machine's reach (a corrupt number?)",
                    Sig(radius),
                    Sig(center.amax())
                ),
            ));
        }
        let arc = Arc { center, axis, radius };
        let budget = MAX_GENERATED_POINTS - self.generated;
        let points = interior_points(&arc, &start, &end.position, self.tolerance, budget)
            .map_err(|e| match e {
                ArcError::OffCircle { which, distance } => ParseError::at_line(
                    line,
                    format!(
                        "CIRCLE: the arc's {which} point is {distance:.4} mm off the circle of radius {radius:.4} mm",
                    ),
                ),
                ArcError::TooManyPoints { needed } => ParseError::at_line(
                    line,
                    format!(
                        "CIRCLE: expanding arcs at a chord tolerance of {} mm needs more than \
                         {MAX_GENERATED_POINTS} points ({needed} for this one): use a larger tolerance",
                        self.tolerance
                    ),
                ),
            })?;
        self.generated += points.len();
        let template = self.points.last().copied();
        // The arc is programmed geometry when it starts from the move's last point.
        let from = self.points.len().checked_sub(1);
        if let (Some(from), Some(m)) = (from, self.open.as_mut().and_then(|o| o.current.as_mut()))
            && m.points.contains(&from)
            && self.points[from].position == start
            && !end.rapid
        {
            m.arcs.push(CircleArc {
                from,
                to: from + points.len() + 1,
                center: arc.center,
                axis: arc.axis.normalize(),
            });
        }
        for position in points {
            let axis = template.map_or(end.axis, |p| p.axis);
            self.push(
                ClPoint {
                    record: index,
                    line,
                    position,
                    axis,
                    axis_source: AxisSource::Inherited,
                    feed: end.feed,
                    rapid: false,
                    generated: true,
                    source: PointSource::Arc,
                    hole: None,
                },
                line,
            );
        }
        Ok(())
    }

    /// The motion of a canned cycle at one hole, whose top is `top` ([`Cycle::motion`]): every
    /// point generated and marked with the hole, since the `GOTO` gives only the top.
    fn hole(&mut self, cycle: &Cycle, top: &ClPoint) -> Result<(), ParseError> {
        let a = top.axis.normalize();
        let initial = cycle.initial.map(|p| (p - top.position).dot(&a));
        let motion = cycle.motion(initial, top.line)?;
        if self.generated + motion.len() > MAX_GENERATED_POINTS {
            return Err(ParseError::at_line(
                top.line,
                format!("canned cycles: more than {MAX_GENERATED_POINTS} points of motion"),
            ));
        }
        self.generated += motion.len();
        for step in motion {
            let point = ClPoint {
                position: top.position + a * step.height,
                feed: step.feed.or(cycle.feed).or(top.feed),
                rapid: step.rapid,
                generated: true,
                source: PointSource::Cycle,
                hole: Some(cycle.hole),
                ..*top
            };
            self.push(point, top.line);
            if let Some(seconds) = cycle.dwell.filter(|_| step.dwell) {
                let point = Some(self.points.len() - 1);
                self.dwells.push(Dwell { point, seconds, line: top.line });
            }
        }
        Ok(())
    }

    /// The smaller of `INTOL` and `OUTTOL` (a zero one, a one-sided band, does not count).
    fn stated_tolerance(&self) -> Option<f64> {
        self.tolerances.iter().flatten().copied().filter(|t| *t > 0.0).reduce(f64::min)
    }

    fn push(&mut self, point: ClPoint, line: u64) {
        if self.open.is_none() {
            self.open_operation(None, None, line, false);
        }
        let index = self.points.len();
        if let Some(open) = &mut self.open {
            if point.rapid
                && let Some(done) = open.current.take()
            {
                open.op.moves.push(done);
            }
            open.current.get_or_insert_with(|| Move { points: index..index, ..Move::default() });
        }
        self.position = Some(point.position);
        self.points.push(point);
        if let Some(m) = self.open.as_mut().and_then(|o| o.current.as_mut()) {
            m.points.end = index + 1;
        }
    }

    fn open_operation(
        &mut self,
        name: Option<String>,
        record: Option<usize>,
        line: u64,
        named: bool,
    ) {
        let start = self.points.len();
        self.open = Some(OpenOperation {
            op: Operation {
                name,
                record,
                line,
                tool_diameter: self.tool_diameter,
                corner_radius: self.corner_radius,
                tolerance: self.stated_tolerance(),
                points: start..start,
                moves: Vec::new(),
            },
            named,
            current: None,
        });
    }

    fn close_move(&mut self) {
        if let Some(open) = &mut self.open
            && let Some(m) = open.current.take()
        {
            open.op.moves.push(m);
        }
    }

    fn close_operation(&mut self) {
        if let Some(mut open) = self.open.take() {
            if let Some(m) = open.current.take() {
                open.op.moves.push(m);
            }
            open.op.points.end = self.points.len();
            self.operations.push(open.op);
        }
    }

    fn close_curve(&mut self) -> Result<(), ParseError> {
        let Some(OpenCurve { mut curve, weights, last_record_line }) = self.curve.take() else {
            return Ok(());
        };
        if curve.knots.is_empty() || curve.control_points.is_empty() {
            return Err(ParseError::at_line(
                last_record_line,
                format!(
                    "NURBS/ at line {} ends without {}: expected KNOT/ and CNTRL/ records",
                    curve.line,
                    if curve.knots.is_empty() { "KNOT/ values" } else { "CNTRL/ points" }
                ),
            ));
        }
        if !weights.is_empty() {
            if weights.len() != curve.control_points.len() {
                return Err(ParseError::at_line(
                    last_record_line,
                    format!(
                        "NURBS/ at line {}: {} of {} CNTRL/ points have a weight: expected all or none",
                        curve.line,
                        weights.len(),
                        curve.control_points.len()
                    ),
                ));
            }
            curve.weights = Some(weights);
        }
        let nurbs = curve.nurbs().map_err(|e| {
            ParseError::at_line(last_record_line, format!("NURBS/ at line {}: {e}", curve.line))
        })?;
        let budget = MAX_GENERATED_POINTS - self.generated;
        let Some(params) = nurbs.sample(self.tolerance, budget) else {
            return Err(ParseError::at_line(
                curve.line,
                format!(
                    "NURBS/: sampling curves at a chord tolerance of {} mm needs more than \
                     {MAX_GENERATED_POINTS} points: use a larger tolerance",
                    self.tolerance
                ),
            ));
        };
        self.generated += params.len() - 1;
        // The curve inherits the tool axis and the feed of the point before it.
        let template = self.points[curve.after];
        let start = self.points.len();
        for &t in &params[1..] {
            let point = ClPoint {
                record: curve.record,
                line: curve.line,
                position: nurbs.point_at(t),
                axis_source: AxisSource::Inherited,
                feed: self.feed,
                rapid: false,
                generated: true,
                source: PointSource::Curve,
                hole: None,
                ..template
            };
            self.push(point, curve.line);
        }
        curve.points = start..self.points.len();
        curve.params = params;
        if let Some(m) = self.open.as_mut().and_then(|o| o.current.as_mut()) {
            m.curves.push(curve);
        }
        Ok(())
    }

    /// Drops the last point when it ends a NURBS curve at `position`: the cutting `GOTO` after
    /// the curve repeats it, and a point written twice would stop the motion there.
    fn drop_curve_end_at(&mut self, position: &Vector3<f64>) {
        let Some(m) = self.open.as_mut().and_then(|o| o.current.as_mut()) else { return };
        let Some(curve) = m.curves.last_mut() else { return };
        let ends_move = curve.points.end == self.points.len() && m.points.end == self.points.len();
        let repeated = self
            .points
            .last()
            .is_some_and(|p| p.generated && (p.position - position).norm() < 1e-9);
        if ends_move && repeated && curve.points.len() > 1 {
            self.points.pop();
            curve.points.end -= 1;
            m.points.end -= 1;
            self.generated -= 1;
        }
    }

    /// The program, once every record is in.
    pub(super) fn finish(mut self) -> Result<ClProgram, ParseError> {
        let last_line = self.last_line;
        if let Some((_, circle_line, _)) = self.circle {
            return Err(ParseError::at_line(
                circle_line,
                "CIRCLE is not followed by the GOTO of its end point: the file ends",
            ));
        }
        self.close_curve()?;
        if let Some(open) = self.open.as_ref().filter(|o| o.named) {
            return Err(ParseError::at_line(
                last_line,
                format!(
                    "the file ends inside TOOL PATH/{} (line {}): expected END-OF-PATH; the file may be truncated",
                    open.op.name.as_deref().unwrap_or_default(),
                    open.op.line
                ),
            ));
        }
        self.close_operation();
        if self.points.is_empty() {
            return Err(ParseError::at_line(
                last_line,
                "no CL point in the file: expected GOTO/x,y,z records (a program with nothing to machine is more likely a failed export)",
            ));
        }
        mark_plunges(&mut self.points, &self.operations);
        self.points.shrink_to_fit();
        Ok(ClProgram {
            points: self.points,
            operations: self.operations,
            dwells: self.dwells,
            starts: self.starts,
            passed_through: self.passed,
            warnings: self.warnings,
        })
    }
}

/// Shorter than this, a cutting span is no plunge: rounding alone can point it anywhere, mm.
const MIN_PLUNGE_MM: f64 = 0.05;

/// Marks the plunges written as `GOTO`s ([`HoleMotion::Plunge`]): a cutting span of a move
/// along the tool axis, tip first, the axis the same at both ends. Its axis is the hole's (or
/// the entry's): `fix` must not tilt it. A retract (spindle first) is not marked: it makes no
/// hole. The span runs [`along_axis`].
fn mark_plunges(points: &mut [ClPoint], operations: &[Operation]) {
    for m in operations.iter().flat_map(|o| &o.moves) {
        for k in m.points.start + 1..m.points.end {
            let (a, b) = (&points[k - 1], &points[k]);
            let arc_or_curve =
                |p: &ClPoint| matches!(p.source, PointSource::Arc | PointSource::Curve);
            if b.rapid || arc_or_curve(a) || arc_or_curve(b) || a.axis != b.axis {
                continue;
            }
            let d = b.position - a.position;
            let tip_first = d.dot(&a.axis) < 0.0;
            if tip_first && d.norm() >= MIN_PLUNGE_MM && along_axis(&d, &a.axis) {
                for p in [k - 1, k] {
                    points[p].hole.get_or_insert(HoleMotion::Plunge);
                }
            }
        }
    }
}

/// `CSYS/` (SolidWorks CAM): read when it is the identity, as 9 numbers (origin, X and Y axes,
/// as `MSYS`) or 12 (a 3x4 matrix, rows of the rotation with the translation last); any other
/// is refused, as trimule cannot tell whether the points after it are in it.
fn csys(raw: &[u8], line: u64) -> Result<(), ParseError> {
    let numbers: Option<Vec<f64>> = numbers_of(raw).into_iter().collect();
    let identity: &[f64] = match numbers.as_deref().map(<[f64]>::len) {
        Some(9) => &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0],
        Some(12) => &[1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0],
        _ => &[],
    };
    let is_identity = numbers.as_deref().is_some_and(|v| {
        v.len() == identity.len() && v.iter().zip(identity).all(|(a, b)| (a - b).abs() <= 1e-9)
    });
    if is_identity {
        return Ok(());
    }
    Err(ParseError::at_line(
        line,
        "CSYS is refused: a coordinate system other than the identity, and trimule cannot tell whether the points after it are in it; post the program in one part frame (or with MSYS)",
    ))
}
