//! Writes a parsed CLSF file back with some GOTO tool axes changed, everything else byte for
//! byte.

use std::io::Write;
use std::ops::Range;

use nalgebra::Vector3;
use thiserror::Error;

use super::frame::Frame;
use super::lexer::{Lexed, Lexer, Statement};
use super::number::{decimals, parse_number, write_fixed};
use super::records::{MIN_AXIS_LENGTH, Record, RecordKind};

/// Axis fields written with fewer decimals than this are widened to it: a tilted axis
/// rounded to `0`, `1` or `0.5` would not be the axis asked for.
pub(crate) const MIN_AXIS_DECIMALS: usize = 4;

/// The decimals of an axis added to a file that has no 6-number GOTO to copy them from: what
/// NX writes.
pub(crate) const DEFAULT_AXIS_DECIMALS: usize = 7;

/// A new CAM tool axis for one `GOTO` record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisChange {
    /// Index of the `GOTO` in [`super::ClsfFile::records`] (the `record` of its
    /// [`crate::formats::ClPoint`]).
    pub record: usize,
    /// The axis `(i, j, k)`, from the tip toward the spindle, in the program frame (the
    /// frame of [`crate::formats::ClProgram`]). It is written as given when its length is within
    /// 1e-3 of 1, so an axis read from the file comes back digit for digit, else normalised.
    pub axis: Vector3<f64>,
}

/// What the writer did besides the changes asked for.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct WriteSummary {
    /// How many records were changed as asked.
    pub changed: usize,
    /// Unchanged 3-number `GOTO`s that were given their original axis explicitly, because
    /// the changed `GOTO` before them would otherwise pass its new axis on to them.
    pub restored: Vec<usize>,
}

/// Why a file cannot be written back.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum WriteError {
    /// A change names a record the file does not have.
    #[error("change {change}: record {record} does not exist (the file has {records} records)")]
    NoSuchRecord {
        /// Position of the change in the list.
        change: usize,
        /// The record asked for.
        record: usize,
        /// How many records the file has.
        records: usize,
    },
    /// A change names a record that is not a `GOTO`.
    #[error("change {change}: record {record} (line {line}) is not a GOTO")]
    NotAGoto {
        /// Position of the change in the list.
        change: usize,
        /// The record asked for.
        record: usize,
        /// Its line.
        line: u64,
    },
    /// The changes are not in strictly increasing record order.
    #[error(
        "change {change}: record {record} follows record {previous}: changes must be in increasing record order, each record once"
    )]
    NotIncreasing {
        /// Position of the change in the list.
        change: usize,
        /// The record asked for.
        record: usize,
        /// The record of the change before.
        previous: usize,
    },
    /// A new axis is not finite or has zero length.
    #[error("change {change}: the axis ({}, {}, {}) for record {record} is not a finite, non-zero direction", axis.x, axis.y, axis.z)]
    InvalidAxis {
        /// Position of the change in the list.
        change: usize,
        /// The record asked for.
        record: usize,
        /// The axis given.
        axis: Vector3<f64>,
    },
    /// The output could not be written.
    #[error("cannot write the file: {0}")]
    Io(#[from] std::io::Error),
}

/// The text of a GOTO record and the content ranges of its fields.
struct GotoText<'a> {
    lexed: Lexed<'a>,
    fields: Vec<Range<usize>>,
}

impl GotoText<'_> {
    fn parse<'r>(record: &Record<'r>) -> Option<GotoText<'r>> {
        let lexed = Lexer::new(record.raw, record.line).next()?.ok()?;
        let fields =
            Statement::new(&lexed.content).fields().map(|f| f.start..f.end()).collect::<Vec<_>>();
        (fields.len() == 3 || fields.len() == 6).then_some(GotoText { lexed, fields })
    }

    fn field(&self, k: usize) -> &str {
        self.fields.get(k).and_then(|r| self.lexed.content.get(r.clone())).unwrap_or_default()
    }

    fn axis_decimals(&self) -> Option<[usize; 3]> {
        (self.fields.len() == 6).then(|| [3, 4, 5].map(|k| decimals(self.field(k))))
    }

    /// The record with some content ranges replaced and text inserted after content offsets.
    fn spliced(&self, replace: &[(Range<usize>, &str)]) -> String {
        let raw = self.lexed.raw;
        let mut edits: Vec<(Range<usize>, &str)> = Vec::new();
        for (range, text) in replace {
            if range.is_empty() {
                let at = self.lexed.source_offset(range.start);
                edits.push((at..at, text));
            } else {
                for (n, r) in self.lexed.source_ranges(range.clone()).into_iter().enumerate() {
                    edits.push((r, if n == 0 { text } else { "" }));
                }
            }
        }
        edits.sort_by_key(|(r, _)| (r.start, r.end));
        let mut out = String::with_capacity(raw.len() + 32);
        let mut at = 0;
        for (r, text) in edits {
            if r.start < at || r.end > raw.len() {
                continue;
            }
            out.push_str(&raw[at..r.start]);
            out.push_str(text);
            at = r.end;
        }
        out.push_str(&raw[at..]);
        out
    }
}

/// The axis the original file has in effect at some point: from a 6-number GOTO, or the
/// default before any.
#[derive(Clone, Copy)]
enum ModalAxis {
    Default,
    Record(usize),
}

fn format_axis(axis: &Vector3<f64>, decimals: [usize; 3]) -> [String; 3] {
    [0, 1, 2].map(|k| {
        let mut s = String::new();
        write_fixed(&mut s, axis[k], decimals[k].max(MIN_AXIS_DECIMALS));
        s
    })
}

/// The axis as given when it is unit length within 1e-3, else normalised: an axis read from
/// a file with 5 decimals is up to about 1e-5 off unit length, and must come back digit for
/// digit when written unchanged.
fn unit_enough(axis: Vector3<f64>) -> Vector3<f64> {
    if (axis.norm() - 1.0).abs() <= 1e-3 { axis } else { axis.normalize() }
}

fn values(texts: &[String; 3]) -> [f64; 3] {
    texts.clone().map(|t| parse_number(&t).unwrap_or(f64::NAN))
}

struct Writer<'f, 'a> {
    records: &'f [Record<'a>],
    first_decimals: Option<[usize; 3]>,
}

impl<'a> Writer<'_, 'a> {
    fn goto(&self, index: usize) -> Option<GotoText<'a>> {
        self.records.get(index).and_then(GotoText::parse)
    }

    /// The decimals for an axis added to a 3-number GOTO: those of the original axis in
    /// effect, else of the file's first 6-number GOTO, else NX's 7.
    fn insert_decimals(&mut self, modal: ModalAxis) -> [usize; 3] {
        if let ModalAxis::Record(j) = modal
            && let Some(d) = self.goto(j).and_then(|g| g.axis_decimals())
        {
            return d;
        }
        *self.first_decimals.get_or_insert_with(|| {
            self.records
                .iter()
                .filter(|r| matches!(r.kind, RecordKind::Goto(g) if g.axis.is_some()))
                .find_map(|r| GotoText::parse(r).and_then(|g| g.axis_decimals()))
                .unwrap_or([DEFAULT_AXIS_DECIMALS; 3])
        })
    }

    /// The exact text of the original axis in effect, as three fields.
    fn modal_text(&mut self, modal: ModalAxis) -> [String; 3] {
        if let ModalAxis::Record(j) = modal
            && let Some(g) = self.goto(j).filter(|g| g.fields.len() == 6)
        {
            return [3, 4, 5].map(|k| g.field(k).to_owned());
        }
        let d = self.insert_decimals(ModalAxis::Default);
        format_axis(&Vector3::z(), d)
    }
}

/// Writes `records`, whose texts are consecutive stretches of `text` covering all of it, with
/// `changes` applied.
pub(crate) fn write(
    text: &str,
    records: &[Record<'_>],
    changes: &[AxisChange],
    mut out: impl Write,
) -> Result<WriteSummary, WriteError> {
    check(records, changes)?;
    let mut w = Writer { records, first_decimals: None };
    let mut summary = WriteSummary::default();
    let mut frame = Frame::identity();
    let mut modal = ModalAxis::Default;
    // Whether the written file's axis in effect now differs from the original's.
    let mut differs = false;
    let mut pending = changes.iter().peekable();
    // Unchanged records are written straight from the text, a run at a time.
    let mut offset = 0;
    let mut run_start = 0;
    for (index, record) in records.iter().enumerate() {
        let mut replacement = None;
        match &record.kind {
            RecordKind::Msys(m) => frame = m.frame(),
            RecordKind::Goto(g) => {
                if let Some(change) = pending.next_if(|c| c.record == index)
                    && let Some(text) = w.goto(index)
                {
                    let axis = unit_enough(frame.axis_from_parent(&change.axis));
                    let (new, spliced) = if g.axis.is_some() {
                        let d = text.axis_decimals().unwrap_or([DEFAULT_AXIS_DECIMALS; 3]);
                        let new = format_axis(&axis, d);
                        let edits: Vec<_> =
                            (0..3).map(|k| (text.fields[3 + k].clone(), new[k].as_str())).collect();
                        let s = text.spliced(&edits);
                        (new, s)
                    } else {
                        let new = format_axis(&axis, w.insert_decimals(modal));
                        let insert = format!(",{},{},{}", new[0], new[1], new[2]);
                        let end = text.fields[2].end;
                        let s = text.spliced(&[(end..end, insert.as_str())]);
                        (new, s)
                    };
                    if g.axis.is_some() {
                        modal = ModalAxis::Record(index);
                    }
                    differs = values(&new) != values(&w.modal_text(modal));
                    summary.changed += 1;
                    replacement = Some(spliced);
                } else if g.axis.is_some() {
                    modal = ModalAxis::Record(index);
                    differs = false;
                } else if differs {
                    if let Some(text) = w.goto(index) {
                        let restore = w.modal_text(modal);
                        let insert = format!(",{},{},{}", restore[0], restore[1], restore[2]);
                        let end = text.fields[2].end;
                        replacement = Some(text.spliced(&[(end..end, insert.as_str())]));
                        summary.restored.push(index);
                    }
                    differs = false;
                }
            }
            _ => {}
        }
        if let Some(new) = replacement {
            out.write_all(text.as_bytes().get(run_start..offset).unwrap_or_default())?;
            out.write_all(new.as_bytes())?;
            run_start = offset + record.raw.len();
        }
        offset += record.raw.len();
    }
    out.write_all(text.as_bytes().get(run_start..).unwrap_or_default())?;
    out.flush()?;
    Ok(summary)
}

fn check(records: &[Record<'_>], changes: &[AxisChange]) -> Result<(), WriteError> {
    let mut previous: Option<usize> = None;
    for (n, c) in changes.iter().enumerate() {
        let Some(record) = records.get(c.record) else {
            return Err(WriteError::NoSuchRecord {
                change: n,
                record: c.record,
                records: records.len(),
            });
        };
        if let Some(p) = previous.filter(|&p| p >= c.record) {
            return Err(WriteError::NotIncreasing { change: n, record: c.record, previous: p });
        }
        if !matches!(record.kind, RecordKind::Goto(_)) || GotoText::parse(record).is_none() {
            return Err(WriteError::NotAGoto { change: n, record: c.record, line: record.line });
        }
        if !c.axis.iter().all(|v| v.is_finite()) || c.axis.norm() < MIN_AXIS_LENGTH {
            return Err(WriteError::InvalidAxis { change: n, record: c.record, axis: c.axis });
        }
        previous = Some(c.record);
    }
    Ok(())
}
