//! Builds the program-level view of parsed CLSF records: operations, moves split at RAPIDs,
//! CL points in mm in the program frame, arcs and NURBS curves sampled into points.

use nalgebra::Vector3;

use crate::formats::ParseError;
use crate::formats::cl_program::{
    AxisSource, CircleArc, ClPoint, ClProgram, Feed, Move, NurbsCurve, Operation,
};

use super::arc::{Arc, ArcError, interior_points};
use super::cycle::Cycle;
use super::frame::Frame;
use super::records::{Circle, FeedRate, FeedUnit, Record, RecordKind, Units};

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
    cycle: Option<Cycle>,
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
        match &record.kind {
            RecordKind::Comment(_) | RecordKind::Blank | RecordKind::Multax(_) => {}
            RecordKind::Other(word) => {
                if word.eq_ignore_ascii_case("GOHOME") || word.eq_ignore_ascii_case("FROM") {
                    // The tool leaves the path for a place this view does not track.
                    self.no_pending_circle(line)?;
                    self.close_curve()?;
                    self.close_move();
                    self.rapid = false;
                    self.position = None;
                } else if word.eq_ignore_ascii_case("INTOL") || word.eq_ignore_ascii_case("OUTTOL")
                {
                    let value = record.raw.split_once('/').and_then(|(_, p)| {
                        p.split(',').next().and_then(|f| f.trim().parse::<f64>().ok())
                    });
                    let Some(value) = value.filter(|v| v.is_finite() && *v >= 0.0) else {
                        return Err(ParseError::at_line(
                            line,
                            format!("{word}: expected one tolerance, a number not below zero"),
                        ));
                    };
                    let slot = if word.eq_ignore_ascii_case("INTOL") { 0 } else { 1 };
                    self.tolerances[slot] = Some(value * self.units.to_mm());
                    let stated = self.stated_tolerance();
                    if let Some(open) = &mut self.open {
                        open.op.tolerance = stated;
                    }
                } else if word.eq_ignore_ascii_case("CYCLE") {
                    self.no_pending_circle(line)?;
                    self.close_curve()?;
                    self.cycle = Cycle::read(record.raw, line, self.units.to_mm())?;
                }
            }
            RecordKind::Fedrat(f) => self.feed = Some(self.feed_of(*f)),
            RecordKind::Tldata(t) => {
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
            RecordKind::Goto(g) => {
                self.close_curve()?;
                let scale = self.units.to_mm();
                let position = self.frame.point_to_parent(&(g.position * scale));
                if !position.iter().all(|v| v.is_finite()) {
                    return Err(ParseError::at_line(
                        line,
                        "GOTO: the position is out of range once mapped through MSYS and UNITS",
                    ));
                }
                let (file_axis, axis_source) = match (g.axis, self.axis) {
                    (Some(a), _) => (a, AxisSource::Written),
                    (None, Some(a)) => (a, AxisSource::Inherited),
                    (None, None) => (Vector3::z(), AxisSource::Default),
                };
                self.axis = Some(file_axis);
                let axis = self.frame.axis_to_parent(&file_axis);
                let point = ClPoint {
                    record: index,
                    line,
                    position,
                    axis,
                    axis_source,
                    feed: self.feed,
                    rapid: std::mem::take(&mut self.rapid),
                    generated: false,
                };
                if let Some(cycle) = self.cycle {
                    if self.circle.is_some() {
                        return Err(ParseError::at_line(
                            line,
                            "GOTO in a canned cycle cannot end a CIRCLE: expected CYCLE/OFF before the arc",
                        ));
                    }
                    return self.hole(&cycle, &point);
                }
                if let Some((circle_index, circle_line, circle)) = self.circle.take() {
                    self.arc(circle_index, circle_line, &circle, &point)?;
                }
                if !point.rapid {
                    self.drop_curve_end_at(&point.position);
                }
                self.push(point, line);
            }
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
            RecordKind::ToolPath(t) => {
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
            }
            RecordKind::EndOfPath => {
                self.no_pending_circle(line)?;
                self.close_curve()?;
                self.close_operation();
            }
            RecordKind::Circle(c) => {
                if self.rapid {
                    return Err(ParseError::at_line(
                        line,
                        "CIRCLE after RAPID: a rapid move cannot be an arc; expected a GOTO",
                    ));
                }
                self.no_pending_circle(line)?;
                self.close_curve()?;
                if self.position.is_none() || !self.in_move() {
                    return Err(ParseError::at_line(
                        line,
                        "CIRCLE has no start point: expected a GOTO before it in the operation",
                    ));
                }
                self.circle = Some((index, line, **c));
            }
            RecordKind::Nurbs => {
                if self.rapid {
                    return Err(ParseError::at_line(
                        line,
                        "NURBS/ after RAPID: a rapid move cannot be a curve; expected a GOTO",
                    ));
                }
                self.no_pending_circle(line)?;
                self.close_curve()?;
                let (Some(start), true) = (self.position, self.in_move()) else {
                    return Err(ParseError::at_line(
                        line,
                        "NURBS/ has no start point: expected a GOTO before it in the operation",
                    ));
                };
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
            }
            RecordKind::Knot(knots) => {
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
                            format!("KNOT/: knot values must not decrease, but {k} follows {last}"),
                        ));
                    }
                    open.curve.knots.push(k);
                }
                open.last_record_line = line;
            }
            RecordKind::Cntrl(c) => {
                self.no_pending_circle(line)?;
                let p = self.frame.point_to_parent(&(c.point * self.units.to_mm()));
                let Some(open) = &mut self.curve else {
                    return Err(ParseError::at_line(
                        line,
                        "CNTRL/ outside a NURBS: expected NURBS/ before it",
                    ));
                };
                open.curve.control_points.push(p);
                open.weights.extend(c.weight);
                open.last_record_line = line;
            }
        }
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
        let axis = self.frame.axis_to_parent(&circle.axis);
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
                },
                line,
            );
        }
        Ok(())
    }

    /// The motion of a canned cycle at one hole, whose top is `top` ([`Cycle::motion`]): every
    /// point generated, since the `GOTO` gives only the top.
    fn hole(&mut self, cycle: &Cycle, top: &ClPoint) -> Result<(), ParseError> {
        let motion = cycle.motion();
        if self.generated + motion.len() > MAX_GENERATED_POINTS {
            return Err(ParseError::at_line(
                top.line,
                format!("canned cycles: more than {MAX_GENERATED_POINTS} points of motion"),
            ));
        }
        self.generated += motion.len();
        let a = top.axis.normalize();
        for (height, rapid) in motion {
            let point = ClPoint {
                position: top.position + a * height,
                feed: cycle.feed.or(top.feed),
                rapid,
                generated: true,
                ..*top
            };
            self.push(point, top.line);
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
        self.points.shrink_to_fit();
        Ok(ClProgram { points: self.points, operations: self.operations })
    }
}
