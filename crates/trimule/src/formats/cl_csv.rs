//! CSV tool paths: `x,y,z,i,j,k` with an optional `feed` column, read into the same program
//! view as CLSF.

use nalgebra::Vector3;

use crate::ParseError;
use crate::formats::cl_program::{AxisSource, ClPoint, ClProgram, Feed, Move, Operation};
use crate::formats::numeric_csv::read_numeric_csv;

const COLUMNS: [&str; 6] = ["x", "y", "z", "i", "j", "k"];

/// Reads a CSV tool path into a program of one unnamed operation with one move.
///
/// The header names `x,y,z,i,j,k` (mm; CAM tool axis from the tip toward the spindle, as
/// in CLSF) and optionally `feed` (mm/min), in any order. Each row is a point whose
/// `record` is its row index from 0.
///
/// # Errors
/// [`ParseError`] with the line and column name, as [`crate::read_numeric_csv`] gives
/// them, and for a zero tool axis, a negative feed, or a file with no rows.
///
/// ```
/// use trimule::{Feed, read_cl_csv};
/// let program = read_cl_csv(b"x,y,z,i,j,k,feed\n0,0,0,0,0,1,500\n1,0,0,0,0.6,0.8,500\n")?;
/// assert_eq!(program.points.len(), 2);
/// assert_eq!(program.points[1].axis.y, 0.6);
/// assert_eq!(program.points[1].feed, Some(Feed::PerMinute(500.0)));
/// let err = read_cl_csv(b"x,y,z,i,j,k\n0,0,0,0,0,0\n").unwrap_err();
/// assert_eq!(err.to_string(), "line 2, column i: the tool axis (0,0,0) has zero length: expected a direction");
/// # Ok::<(), trimule::ParseError>(())
/// ```
pub fn read_cl_csv(bytes: &[u8]) -> Result<ClProgram, ParseError> {
    let points = if has_feed_column(bytes) {
        let rows = read_numeric_csv(bytes, ["x", "y", "z", "i", "j", "k", "feed"])?;
        rows.iter()
            .enumerate()
            .map(|(n, r)| {
                let feed = r.values[6];
                if feed < 0.0 {
                    return Err(ParseError::at(
                        r.line,
                        "feed",
                        format!("the feed {feed} is negative"),
                    ));
                }
                point(n, r.line, &r.values, Some(Feed::PerMinute(feed)))
            })
            .collect::<Result<Vec<_>, _>>()?
    } else {
        let rows = read_numeric_csv(bytes, COLUMNS)?;
        rows.iter()
            .enumerate()
            .map(|(n, r)| point(n, r.line, &r.values, None))
            .collect::<Result<Vec<_>, _>>()?
    };
    let Some(first) = points.first() else {
        return Err(ParseError::at_line(2, "no points: expected rows of numbers after the header"));
    };
    let n = points.len();
    let operation = Operation {
        line: first.line,
        points: 0..n,
        moves: vec![Move { points: 0..n, curves: Vec::new() }],
        ..Operation::default()
    };
    Ok(ClProgram { points, operations: vec![operation] })
}

fn point(record: usize, line: u64, v: &[f64], feed: Option<Feed>) -> Result<ClPoint, ParseError> {
    let axis = Vector3::new(v[3], v[4], v[5]);
    if axis.norm() < crate::formats::clsf::MIN_AXIS_LENGTH {
        return Err(ParseError::at(
            line,
            "i",
            format!(
                "the tool axis ({},{},{}) has zero length: expected a direction",
                v[3], v[4], v[5]
            ),
        ));
    }
    Ok(ClPoint {
        record,
        line,
        position: Vector3::new(v[0], v[1], v[2]),
        axis,
        axis_source: AxisSource::Written,
        feed,
        rapid: false,
        generated: false,
    })
}

/// Whether the header (the first non-blank line) has a `feed` column; the CSV reader then
/// checks the header exactly.
fn has_feed_column(bytes: &[u8]) -> bool {
    let header = bytes
        .split(|&b| b == b'\n')
        .find(|l| !l.iter().all(u8::is_ascii_whitespace))
        .unwrap_or_default();
    header.split(|&b| b == b',').any(|f| f.trim_ascii() == b"feed")
}
