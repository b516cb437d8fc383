//! The record kinds of CLSF/APT text and the parsing of each record's fields.

use std::borrow::Cow;

use nalgebra::Vector3;

use crate::formats::ParseError;
use crate::math::Sig;

use super::frame::{Frame, ORTHONORMAL_TOLERANCE};
use super::lexer::{Field, Lexed, Statement, quoted};
use super::number::{NumberError, parse_number};

/// Shorter than this, a tool axis is taken as zero: it names no direction.
pub(crate) const MIN_AXIS_LENGTH: f64 = 1e-6;

/// Longer than this, a tool axis is no direction either: CAM axes are unit vectors, give or
/// take their rounding, and a length of `1e308` is a corrupted number.
pub(crate) const MAX_AXIS_LENGTH: f64 = 1e3;

/// What is wrong with a CAM tool axis (`noun` in the message), if anything: its length (computed without overflow)
/// must lie in [`MIN_AXIS_LENGTH`, `MAX_AXIS_LENGTH`].
pub(crate) fn axis_problem(noun: &str, axis: &Vector3<f64>) -> Option<String> {
    let largest = axis.amax();
    // The length lies in [largest, largest sqrt 3]: most axes need no root.
    if (MIN_AXIS_LENGTH..=MAX_AXIS_LENGTH / 2.0).contains(&largest) {
        return None;
    }
    let length = if largest > 0.0 { largest * (axis / largest).norm() } else { 0.0 };
    // Formatted only for a message: this runs on every axis of a file.
    let shown = || format!("({},{},{})", Sig(axis.x), Sig(axis.y), Sig(axis.z));
    if !(length >= MIN_AXIS_LENGTH) {
        Some(format!("the {noun} {} has zero length: expected a direction", shown()))
    } else if length > MAX_AXIS_LENGTH {
        Some(format!("the {noun} {} is {} long: expected a unit direction", shown(), Sig(length)))
    } else {
        None
    }
}

/// One record of a CLSF file: its exact text and what it says.
///
/// A record is one physical line, or several joined by a trailing `$`. `raw` holds its bytes
/// exactly, line endings and trailing spaces included, so that the records of a file
/// concatenated give the file back.
#[derive(Debug, Clone, PartialEq)]
pub struct Record<'a> {
    /// The record's bytes, borrowed from the parsed text.
    pub raw: &'a str,
    /// 1-based line number of its first physical line.
    pub line: u64,
    /// What it says.
    pub kind: RecordKind<'a>,
}

/// What a record says. Numbers are as written, in the file's frame (`MSYS`) and units.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum RecordKind<'a> {
    /// `GOTO/x,y,z` or `GOTO/x,y,z,i,j,k`.
    Goto(Goto),
    /// `RAPID`: the next `GOTO` is a rapid move.
    Rapid,
    /// `FEDRAT/...`: the feed from here on.
    Fedrat(FeedRate),
    /// `MSYS/ox,oy,oz,xi,xj,xk,yi,yj,yk`: the frame of the coordinates that follow.
    Msys(Box<Msys>),
    /// `TOOL PATH/name,...`: an operation starts.
    ToolPath(ToolPathHeader<'a>),
    /// `TLDATA/...`: the tool's type and dimensions.
    Tldata(Tldata<'a>),
    /// `CIRCLE/xc,yc,zc,i,j,k[,r,...]`: the next `GOTO` ends a circular arc.
    Circle(Box<Circle>),
    /// `NURBS/`: a NURBS curve follows in `KNOT/` and `CNTRL/` records.
    Nurbs,
    /// `KNOT/k1,k2,...`: knot values of the current NURBS.
    Knot(Box<[f64]>),
    /// `CNTRL/x,y,z` (or `x,y,z,w`): a control point of the current NURBS.
    Cntrl(Cntrl),
    /// `UNITS/MM` or `UNITS/INCHES`.
    Units(Units),
    /// `MULTAX`, `MULTAX/ON` (true) or `MULTAX/OFF` (false).
    Multax(bool),
    /// `END-OF-PATH`: the operation ends.
    EndOfPath,
    /// A `$$` comment: the text after `$$`.
    Comment(&'a str),
    /// An empty or all-blank line.
    Blank,
    /// Any other record (`PAINT/`, `LOAD/TOOL`, `CUTCOM/`, `CYCLE/`, `FROM/`, ...), kept
    /// untouched: its major word.
    Other(Cow<'a, str>),
}

/// A `GOTO` record: a tool tip position and, when the record has six numbers, a CAM tool
/// axis (from the tip toward the spindle), both as written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Goto {
    /// `x, y, z`.
    pub position: Vector3<f64>,
    /// `i, j, k` when written; `None` keeps the previous axis.
    pub axis: Option<Vector3<f64>>,
}

/// The unit of a `FEDRAT`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FeedUnit {
    /// `MMPM`: millimetres per minute.
    MmPerMinute,
    /// `MMPR`: millimetres per spindle revolution.
    MmPerRevolution,
    /// `IPM`: inches per minute.
    InchPerMinute,
    /// `IPR`: inches per spindle revolution.
    InchPerRevolution,
    /// A bare number: per minute, in the file's `UNITS`.
    Unspecified,
}

/// A `FEDRAT` record: the feed value and its unit, as written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeedRate {
    /// The number.
    pub value: f64,
    /// Its unit.
    pub unit: FeedUnit,
}

/// An `MSYS` record as written: origin and X and Y axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Msys {
    /// `ox, oy, oz`.
    pub origin: Vector3<f64>,
    /// `xi, xj, xk`.
    pub x_axis: Vector3<f64>,
    /// `yi, yj, yk`.
    pub y_axis: Vector3<f64>,
}

impl Msys {
    /// The frame it sets up (Z = X x Y, axes orthonormalised). The parser has already checked
    /// the axes, so this is always a frame for a parsed record.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use trimule::formats::{RecordKind, parse_clsf};
    /// let file = parse_clsf(b"MSYS/0,0,0,0,1,0,1,0,0\n")?;
    /// let RecordKind::Msys(m) = &file.records()[0].kind else { unreachable!() };
    /// assert_eq!(m.frame().axis_to_parent(&Vector3::z()), -Vector3::z());
    /// # Ok::<(), trimule::formats::ParseError>(())
    /// ```
    #[must_use]
    pub fn frame(&self) -> Frame {
        Frame::from_axes(self.origin, self.x_axis, self.y_axis).unwrap_or_default()
    }
}

/// A `TOOL PATH` record: the operation's name and, after the `TOOL` word, the tool's name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ToolPathHeader<'a> {
    /// The first field: the operation name.
    pub name: Cow<'a, str>,
    /// The field after `TOOL`, if any.
    pub tool: Option<Cow<'a, str>>,
}

/// A `TLDATA` record: the tool type words and the numbers after them.
#[derive(Debug, Clone, PartialEq)]
pub struct Tldata<'a> {
    /// The words before the first number, as written: `MILL`, `DRILL,MILL`, ...
    pub tool_type: Cow<'a, str>,
    /// The numbers, in order; for `MILL` NX writes diameter, lower (corner) radius, length,
    /// taper angle, tip angle.
    pub numbers: Box<[f64]>,
}

impl Tldata<'_> {
    /// The tool diameter, the first number, in the file's units.
    ///
    /// ```
    /// use trimule::formats::{RecordKind, parse_clsf};
    /// let file = parse_clsf(b"TLDATA/MILL,12.0000,6.0000,75.0000,0.0000,0.0000\n")?;
    /// let RecordKind::Tldata(t) = &file.records()[0].kind else { unreachable!() };
    /// assert_eq!((t.tool_type.as_ref(), t.diameter()), ("MILL", Some(12.0)));
    /// # Ok::<(), trimule::formats::ParseError>(())
    /// ```
    #[must_use]
    pub fn diameter(&self) -> Option<f64> {
        self.numbers.first().copied()
    }
}

/// A `CIRCLE` record: centre, axis and radius of the arc that the next `GOTO` ends.
///
/// The tool travels clockwise about `axis` (a negative rotation by the right-hand rule), as
/// every arc of the NX reference files does; the further numbers NX writes (tolerance and
/// tool data) stay in the record's text. SolidWorks CAM writes six numbers, centre and axis:
/// the radius is then the distance of the tool from the centre, normal to the axis, where
/// the arc starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    /// `xc, yc, zc`.
    pub center: Vector3<f64>,
    /// `i, j, k`, as written.
    pub axis: Vector3<f64>,
    /// `r`, when written (a 6-number `CIRCLE` implies it by its start point).
    pub radius: Option<f64>,
}

/// A `CNTRL` record: a NURBS control point and its weight, if written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cntrl {
    /// `x, y, z`.
    pub point: Vector3<f64>,
    /// A fourth number, if any.
    pub weight: Option<f64>,
}

/// Length units of a CLSF file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Units {
    /// `UNITS/MM`, and the default.
    #[default]
    Millimetres,
    /// `UNITS/INCHES`: the program view converts to millimetres.
    Inches,
}

impl Units {
    /// Millimetres per unit.
    ///
    /// ```
    /// assert_eq!(trimule::formats::Units::Inches.to_mm(), 25.4);
    /// ```
    #[must_use]
    pub fn to_mm(self) -> f64 {
        match self {
            Self::Millimetres => 1.0,
            Self::Inches => 25.4,
        }
    }
}

/// Parses one lexed record.
pub(crate) fn parse_record<'a>(lexed: &Lexed<'a>) -> Result<RecordKind<'a>, ParseError> {
    if let Some(text) = lexed.comment {
        return Ok(RecordKind::Comment(text));
    }
    let st = Statement::new(&lexed.content);
    if st.word.is_empty() && !st.slash {
        return Ok(RecordKind::Blank);
    }
    let p = Parser { lexed, st };
    let word = st.word;
    let is = |name: &str| word.eq_ignore_ascii_case(name);
    Ok(if is("GOTO") {
        RecordKind::Goto(p.goto()?)
    } else if is("RAPID") {
        p.no_parameters("RAPID")?;
        RecordKind::Rapid
    } else if is("FEDRAT") {
        RecordKind::Fedrat(p.fedrat()?)
    } else if is("MSYS") {
        RecordKind::Msys(Box::new(p.msys()?))
    } else if is("TOOL PATH") {
        RecordKind::ToolPath(p.tool_path())
    } else if is("TLDATA") {
        RecordKind::Tldata(p.tldata()?)
    } else if is("CIRCLE") {
        RecordKind::Circle(Box::new(p.circle()?))
    } else if is("NURBS") {
        p.no_parameters("NURBS")?;
        RecordKind::Nurbs
    } else if is("KNOT") {
        RecordKind::Knot(p.knot()?)
    } else if is("CNTRL") {
        RecordKind::Cntrl(p.cntrl()?)
    } else if is("UNITS") {
        RecordKind::Units(p.units()?)
    } else if is("MULTAX") {
        RecordKind::Multax(p.multax()?)
    } else if is("END-OF-PATH") {
        p.no_parameters("END-OF-PATH")?;
        RecordKind::EndOfPath
    } else {
        RecordKind::Other(p.text(word, st.word_start))
    })
}

/// Whether a field is meant as a number (and so must be a valid one), rather than a word.
fn looks_numeric(field: &str) -> bool {
    let first = field.as_bytes().first().copied().unwrap_or(b'0');
    first.is_ascii_digit()
        || matches!(first, b'+' | b'-' | b'.')
        || ["nan", "inf", "infinity"].iter().any(|w| field.eq_ignore_ascii_case(w))
}

struct Parser<'l, 'a> {
    lexed: &'l Lexed<'a>,
    st: Statement<'l>,
}

impl<'a> Parser<'_, 'a> {
    fn error(&self, offset: usize, message: impl Into<String>) -> ParseError {
        self.lexed.error_at(offset, message)
    }

    /// The text of a stretch of the content, borrowed from the file where it lies on one line.
    fn text(&self, s: &str, start: usize) -> Cow<'a, str> {
        match &self.lexed.content {
            Cow::Borrowed(c) => Cow::Borrowed(c.get(start..start + s.len()).unwrap_or_default()),
            Cow::Owned(_) => Cow::Owned(s.to_owned()),
        }
    }

    fn number(&self, what: &str, name: &str, f: Field<'_>) -> Result<f64, ParseError> {
        parse_number(f.text).map_err(|e| {
            let message = match e {
                NumberError::Empty => {
                    format!("{what}: expected a number for {name}, found nothing")
                }
                NumberError::NotANumber => {
                    format!("{what}: expected a number for {name}, found {}", quoted(f.text))
                }
                NumberError::NonFinite => {
                    format!("{what}: {name} = {} is not a finite number", quoted(f.text))
                }
            };
            self.error(f.start, message)
        })
    }

    /// Reads up to `N` numbers; a count not in `allowed` is an error that names the counts
    /// the record may have (`expected`).
    fn numbers<const N: usize>(
        &self,
        what: &str,
        names: [&str; N],
        allowed: &[usize],
        expected: &str,
    ) -> Result<([f64; N], usize), ParseError> {
        let mut values = [0.0; N];
        let mut count = 0;
        for f in self.st.fields() {
            if count == N {
                return Err(self.error(
                    f.start,
                    format!("{what} with more than {N} numbers: expected {expected}"),
                ));
            }
            values[count] = self.number(what, names[count], f)?;
            count += 1;
        }
        if !allowed.contains(&count) {
            let (line, column) = self.lexed.position(self.st.end());
            return Err(ParseError::at(
                line,
                column,
                format!(
                    "{what} with {count} number{}: expected {expected}{}",
                    plural(count),
                    if count > 0 && allowed.iter().all(|&a| a != count) && count < N {
                        "; is the record cut short?"
                    } else {
                        ""
                    }
                ),
            ));
        }
        Ok((values, count))
    }

    fn no_parameters(&self, what: &str) -> Result<(), ParseError> {
        match self.st.fields().next() {
            Some(f) => Err(self.error(f.start, format!("{what} takes no parameters"))),
            None => Ok(()),
        }
    }

    /// The axis whose first number is field `first`, checked.
    fn axis(
        &self,
        what: &str,
        axis: Vector3<f64>,
        first: usize,
    ) -> Result<Vector3<f64>, ParseError> {
        if let Some(problem) = axis_problem("axis", &axis) {
            // The fields are split again only for the message.
            let offset = self.st.fields().nth(first).map_or(self.st.end(), |f| f.start);
            return Err(self.error(offset, format!("{what}: {problem}")));
        }
        Ok(axis)
    }

    fn goto(&self) -> Result<Goto, ParseError> {
        let ([x, y, z, i, j, k], n) = self.numbers(
            "GOTO",
            ["x", "y", "z", "i", "j", "k"],
            &[3, 6],
            "3 (x,y,z) or 6 (x,y,z,i,j,k)",
        )?;
        let axis = if n == 6 { Some(self.axis("GOTO", Vector3::new(i, j, k), 3)?) } else { None };
        Ok(Goto { position: Vector3::new(x, y, z), axis })
    }

    fn msys(&self) -> Result<Msys, ParseError> {
        let (v, _) = self.numbers(
            "MSYS",
            ["ox", "oy", "oz", "xi", "xj", "xk", "yi", "yj", "yk"],
            &[9],
            "9 (origin ox,oy,oz, X axis xi,xj,xk, Y axis yi,yj,yk)",
        )?;
        let msys = Msys {
            origin: Vector3::new(v[0], v[1], v[2]),
            x_axis: Vector3::new(v[3], v[4], v[5]),
            y_axis: Vector3::new(v[6], v[7], v[8]),
        };
        if Frame::from_axes(msys.origin, msys.x_axis, msys.y_axis).is_none() {
            let at = self.st.fields().nth(3).map_or(0, |f| f.start);
            return Err(self.error(
                at,
                format!(
                    "MSYS: the X and Y axes must be unit length and perpendicular within \
                     {ORTHONORMAL_TOLERANCE} (|X| = {:.6}, |Y| = {:.6}, X.Y = {:.6})",
                    msys.x_axis.norm(),
                    msys.y_axis.norm(),
                    msys.x_axis.dot(&msys.y_axis)
                ),
            ));
        }
        Ok(msys)
    }

    fn fedrat(&self) -> Result<FeedRate, ParseError> {
        const EXPECTED: &str = "a feed such as FEDRAT/MMPM,250 or FEDRAT/250";
        let mut value = None;
        let mut unit = None;
        for f in self.st.fields() {
            if looks_numeric(f.text) || f.text.is_empty() {
                if value.is_some() {
                    return Err(self
                        .error(f.start, format!("FEDRAT: a second number: expected {EXPECTED}")));
                }
                let v = self.number("FEDRAT", "the feed", f)?;
                if v < 0.0 {
                    return Err(self.error(f.start, format!("FEDRAT: the feed {v} is negative")));
                }
                value = Some(v);
            } else {
                let u = match f.text.to_ascii_uppercase().as_str() {
                    "MMPM" => FeedUnit::MmPerMinute,
                    "MMPR" => FeedUnit::MmPerRevolution,
                    "IPM" => FeedUnit::InchPerMinute,
                    "IPR" => FeedUnit::InchPerRevolution,
                    _ => {
                        return Err(self.error(
                            f.start,
                            format!(
                                "FEDRAT: unknown feed unit {}: expected MMPM, MMPR, IPM or IPR",
                                quoted(f.text)
                            ),
                        ));
                    }
                };
                if unit.replace(u).is_some() {
                    return Err(
                        self.error(f.start, format!("FEDRAT: a second unit: expected {EXPECTED}"))
                    );
                }
            }
        }
        match value {
            Some(value) => Ok(FeedRate { value, unit: unit.unwrap_or(FeedUnit::Unspecified) }),
            None => {
                Err(self
                    .error(self.st.end(), format!("FEDRAT without a number: expected {EXPECTED}")))
            }
        }
    }

    fn tool_path(&self) -> ToolPathHeader<'a> {
        let mut fields = self.st.fields();
        let name = fields.next().map_or(Cow::Borrowed(""), |f| self.text(f.text, f.start));
        let mut tool = None;
        while let Some(f) = fields.next() {
            if f.text.eq_ignore_ascii_case("TOOL") {
                tool = fields.next().map(|t| self.text(t.text, t.start));
                break;
            }
        }
        ToolPathHeader { name, tool }
    }

    fn tldata(&self) -> Result<Tldata<'a>, ParseError> {
        let mut words: Option<(usize, usize)> = None;
        let mut numbers = Vec::new();
        for f in self.st.fields() {
            if looks_numeric(f.text) || f.text.is_empty() {
                let v = self.number("TLDATA", "a tool dimension", f)?;
                if numbers.is_empty() && v < 0.0 {
                    return Err(
                        self.error(f.start, format!("TLDATA: the tool diameter {v} is negative"))
                    );
                }
                numbers.push(v);
            } else if numbers.is_empty() {
                let start = words.map_or(f.start, |w| w.0);
                words = Some((start, f.end()));
            }
        }
        let tool_type = match words {
            Some((a, b)) => self.text(&self.lexed.content[a..b], a),
            None => Cow::Borrowed(""),
        };
        Ok(Tldata { tool_type, numbers: numbers.into_boxed_slice() })
    }

    fn circle(&self) -> Result<Circle, ParseError> {
        let names = ["xc", "yc", "zc", "i", "j", "k", "r"];
        let mut v = [0.0; 7];
        let mut count = 0;
        for f in self.st.fields() {
            let name = names.get(count).copied().unwrap_or("a tolerance");
            let x = self.number("CIRCLE", name, f)?;
            if let Some(slot) = v.get_mut(count) {
                *slot = x;
            }
            count += 1;
        }
        if count < 6 {
            let (line, column) = self.lexed.position(self.st.end());
            return Err(ParseError::at(
                line,
                column,
                format!(
                    "CIRCLE with {count} number{}: expected at least 6 (centre xc,yc,zc, axis i,j,k, then the radius r if written)",
                    plural(count)
                ),
            ));
        }
        let axis = self.axis("CIRCLE", Vector3::new(v[3], v[4], v[5]), 3)?;
        let radius = (count >= 7).then_some(v[6]);
        if radius.is_some_and(|r| r <= 0.0) {
            let at = self.st.fields().nth(6).map_or(0, |f| f.start);
            return Err(self.error(at, format!("CIRCLE: the radius {} is not positive", v[6])));
        }
        Ok(Circle { center: Vector3::new(v[0], v[1], v[2]), axis, radius })
    }

    fn knot(&self) -> Result<Box<[f64]>, ParseError> {
        let knots = self
            .st
            .fields()
            .map(|f| self.number("KNOT", "a knot", f))
            .collect::<Result<Vec<_>, _>>()?;
        if knots.is_empty() {
            return Err(self.error(self.st.end(), "KNOT without numbers: expected knot values"));
        }
        Ok(knots.into_boxed_slice())
    }

    fn cntrl(&self) -> Result<Cntrl, ParseError> {
        let ([x, y, z, w], n) =
            self.numbers("CNTRL", ["x", "y", "z", "w"], &[3, 4], "3 (x,y,z) or 4 (x,y,z,w)")?;
        let weight = (n == 4).then_some(w);
        if let Some(w) = weight.filter(|w| *w <= 0.0) {
            let at = self.st.fields().nth(3).map_or(0, |f| f.start);
            return Err(self.error(at, format!("CNTRL: the weight {w} is not positive")));
        }
        Ok(Cntrl { point: Vector3::new(x, y, z), weight })
    }

    fn single_word(&self, what: &str, expected: &str) -> Result<Option<Field<'_>>, ParseError> {
        let mut fields = self.st.fields();
        let first = fields.next();
        if let Some(extra) = fields.next() {
            return Err(
                self.error(extra.start, format!("{what}: a second parameter: expected {expected}"))
            );
        }
        Ok(first)
    }

    fn units(&self) -> Result<Units, ParseError> {
        const EXPECTED: &str = "UNITS/MM or UNITS/INCHES";
        match self.single_word("UNITS", EXPECTED)? {
            Some(f) if f.text.eq_ignore_ascii_case("MM") => Ok(Units::Millimetres),
            Some(f)
                if f.text.eq_ignore_ascii_case("INCHES") || f.text.eq_ignore_ascii_case("INCH") =>
            {
                Ok(Units::Inches)
            }
            Some(f) => Err(self.error(
                f.start,
                format!("UNITS: unknown unit {}: expected {EXPECTED}", quoted(f.text)),
            )),
            None => {
                Err(self.error(self.st.end(), format!("UNITS without a unit: expected {EXPECTED}")))
            }
        }
    }

    fn multax(&self) -> Result<bool, ParseError> {
        const EXPECTED: &str = "MULTAX, MULTAX/ON or MULTAX/OFF";
        match self.single_word("MULTAX", EXPECTED)? {
            None => Ok(true),
            Some(f) if f.text.eq_ignore_ascii_case("ON") => Ok(true),
            Some(f) if f.text.eq_ignore_ascii_case("OFF") => Ok(false),
            Some(f) => Err(self.error(
                f.start,
                format!("MULTAX: unknown parameter {}: expected {EXPECTED}", quoted(f.text)),
            )),
        }
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}
