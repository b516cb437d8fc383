//! CSV of named numeric columns, each error naming its line and column.

use std::io::Read;

use crate::formats::ParseError;

/// One data row of a numeric CSV table: its line in the text and its values in the order of
/// the columns asked for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NumericRow<const N: usize> {
    /// 1-based line number of the record.
    pub line: u64,
    /// The values, in the order of the `columns` given to [`read_numeric_csv`].
    pub values: [f64; N],
}

/// Reads a CSV table of finite numbers whose header names exactly `columns`, in any order.
///
/// Blank lines are skipped and fields are trimmed. Every failure names the line and column:
/// a missing or unknown header column, a record with the wrong number of fields, a field
/// that is not a number, or one that is NaN or infinite.
///
/// # Errors
/// [`ParseError`] at the first problem.
///
/// ```
/// use trimule::formats::read_numeric_csv;
/// let rows = read_numeric_csv("b,a\n2,1\n4,3\n".as_bytes(), ["a", "b"])?;
/// assert_eq!(rows[1].values, [3.0, 4.0]);
/// assert_eq!(rows[1].line, 3);
/// let err = read_numeric_csv("a,b\n1,x\n".as_bytes(), ["a", "b"]).unwrap_err();
/// assert_eq!(err.to_string(), "line 2, column b: expected a number, found \"x\"");
/// # Ok::<(), trimule::formats::ParseError>(())
/// ```
pub fn read_numeric_csv<const N: usize, R: Read>(
    mut reader: R,
    columns: [&str; N],
) -> Result<Vec<NumericRow<N>>, ParseError> {
    let mut bytes = Vec::new();
    reader
        .read_to_end(&mut bytes)
        .map_err(|e| ParseError::at_line(1, format!("cannot read the input: {e}")))?;
    // The csv crate miscounts lines across blank lines; count them from byte offsets.
    let mut lines = LineCounter::new(&bytes);
    let mut csv = csv::ReaderBuilder::new()
        .has_headers(false)
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(bytes.as_slice());
    let mut records = csv.records();
    let expected = columns.join(",");
    let header = match records.next() {
        None => {
            return Err(ParseError::at_line(
                1,
                format!("empty input: expected the header {expected}"),
            ));
        }
        Some(r) => r.map_err(|e| csv_error(&e, &mut lines))?,
    };
    let header_line = lines.line_of(&header);
    let mut position = [usize::MAX; N];
    for (index, name) in header.iter().enumerate() {
        let Some(k) = columns.iter().position(|c| *c == name) else {
            return Err(ParseError::at(
                header_line,
                (index + 1).to_string(),
                format!("unknown column \"{name}\": the header must be {expected}"),
            ));
        };
        if position[k] != usize::MAX {
            return Err(ParseError::at(header_line, name, "column named twice in the header"));
        }
        position[k] = index;
    }
    if let Some(k) = position.iter().position(|&p| p == usize::MAX) {
        return Err(ParseError::at_line(
            header_line,
            format!("the header lacks column \"{}\": it must be {expected}", columns[k]),
        ));
    }
    let mut rows = Vec::new();
    for record in records {
        let record = record.map_err(|e| csv_error(&e, &mut lines))?;
        let line = lines.line_of(&record);
        if record.len() != N {
            return Err(ParseError::at_line(
                line,
                format!("expected {N} fields ({expected}), found {}", record.len()),
            ));
        }
        let mut values = [0.0; N];
        for (k, value) in values.iter_mut().enumerate() {
            let field = &record[position[k]];
            let parsed: f64 = field.parse().map_err(|_| {
                ParseError::at(line, columns[k], format!("expected a number, found \"{field}\""))
            })?;
            if !parsed.is_finite() {
                return Err(ParseError::at(
                    line,
                    columns[k],
                    format!("{field} is not a finite number"),
                ));
            }
            *value = parsed;
        }
        rows.push(NumericRow { line, values });
    }
    Ok(rows)
}

/// Turns increasing byte offsets into 1-based line numbers in one pass over the text.
struct LineCounter<'a> {
    text: &'a [u8],
    offset: usize,
    line: u64,
}

impl<'a> LineCounter<'a> {
    fn new(text: &'a [u8]) -> Self {
        Self { text, offset: 0, line: 1 }
    }

    fn line_at(&mut self, byte: u64) -> u64 {
        let byte = usize::try_from(byte).unwrap_or(usize::MAX).min(self.text.len());
        if byte < self.offset {
            *self = Self::new(self.text);
        }
        let newlines = self.text[self.offset..byte].iter().filter(|&&b| b == b'\n').count();
        self.line += newlines as u64;
        self.offset = byte;
        self.line
    }

    /// A record's position is where the reader resumed, before any blank lines it skipped.
    fn line_of(&mut self, record: &csv::StringRecord) -> u64 {
        let Some(p) = record.position() else { return 0 };
        let start = usize::try_from(p.byte()).unwrap_or(usize::MAX).min(self.text.len());
        let skipped = self.text[start..].iter().take_while(|&&b| b == b'\n' || b == b'\r').count();
        self.line_at((start + skipped) as u64)
    }
}

fn csv_error(e: &csv::Error, lines: &mut LineCounter<'_>) -> ParseError {
    let line = e.position().map_or(0, |p| lines.line_at(p.byte()));
    let message = match e.kind() {
        csv::ErrorKind::Utf8 { .. } => "the text is not valid UTF-8".to_owned(),
        _ => e.to_string(),
    };
    ParseError::at_line(line, message)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        read_numeric_csv(text.as_bytes(), ["x", "y"]).unwrap_err().to_string()
    }

    #[test]
    fn every_failure_names_its_line() {
        assert_eq!(err(""), "line 1: empty input: expected the header x,y");
        assert_eq!(err("x,z\n"), "line 1, column 2: unknown column \"z\": the header must be x,y");
        assert_eq!(err("x\n"), "line 1: the header lacks column \"y\": it must be x,y");
        assert_eq!(err("x,x\n"), "line 1, column x: column named twice in the header");
        assert_eq!(err("x,y\n1,2\n3\n"), "line 3: expected 2 fields (x,y), found 1");
        assert_eq!(err("x,y\n1,NaN\n"), "line 2, column y: NaN is not a finite number");
        assert_eq!(err("x,y\n1,inf\n"), "line 2, column y: inf is not a finite number");
        assert_eq!(err("x,y\n1,1e999\n"), "line 2, column y: 1e999 is not a finite number");
        assert!(
            read_numeric_csv(&b"x,y\n\xff,1\n"[..], ["x", "y"])
                .unwrap_err()
                .to_string()
                .contains("UTF-8")
        );
    }

    #[test]
    fn blank_lines_and_spaces_are_tolerated() {
        let rows = read_numeric_csv(" x , y \n\n 1 , 2 \n\n3,4\n".as_bytes(), ["x", "y"]).unwrap();
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[0], NumericRow { line: 3, values: [1.0, 2.0] });
        assert_eq!(rows[1].line, 5);
    }
}
