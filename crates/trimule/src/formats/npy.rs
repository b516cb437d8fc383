//! NumPy's `.npy` format for batches of poses and joints, where text is the cost: a short
//! header and raw little-endian `float64`.
//!
//! Written by hand: the format is a magic string, a version, and a Python-literal header
//! dict (`descr`, `fortran_order`, `shape`) padded to a multiple of 64 bytes, then the data.
//! trimule writes a one-dimensional structured array whose field names are the CSV header's
//! columns (`numpy.load(f)["q1"]`), and reads either such an array (fields in any order,
//! extra fields ignored) or a two-dimensional `float64` array whose columns are in the CSV
//! header's order, in C or Fortran order.

use crate::formats::{Columns, ParseError};

const MAGIC: &[u8] = b"\x93NUMPY";

/// The `.npy` bytes of a structured array with one `<f8` field per column, row after row.
///
/// ```
/// let bytes = trimule::formats::write_npy(&["a", "b"], &[&[1.0, 2.0], &[3.0, 4.0]]);
/// assert_eq!(&bytes[..6], b"\x93NUMPY");
/// assert_eq!(bytes.len() % 16, 0); // 64-byte header plus 32 bytes of data
/// let t = trimule::formats::read_npy(&bytes, ["b", "a"])?;
/// assert_eq!(t.values, [vec![3.0, 4.0], vec![1.0, 2.0]]);
/// # Ok::<(), trimule::formats::ParseError>(())
/// ```
#[must_use]
pub fn write_npy(names: &[&str], values: &[&[f64]]) -> Vec<u8> {
    let rows = values.first().map_or(0, |c| c.len());
    let mut out = npy_header(names, rows);
    out.reserve(rows * names.len() * 8);
    push_npy_rows(&mut out, values, 0..rows);
    out
}

/// The header of a structured `.npy` array of `rows` records with one `<f8` field per name;
/// the records follow as [`push_npy_rows`] writes them.
///
/// ```
/// let header = trimule::formats::npy_header(&["x"], 3);
/// assert_eq!(header.len() % 64, 0); // the data starts aligned
/// assert!(String::from_utf8_lossy(&header).contains("'shape': (3,)"));
/// ```
#[must_use]
pub fn npy_header(names: &[&str], rows: usize) -> Vec<u8> {
    let fields: Vec<String> = names.iter().map(|n| format!("('{n}', '<f8')")).collect();
    let mut dict = format!(
        "{{'descr': [{}], 'fortran_order': False, 'shape': ({rows},), }}",
        fields.join(", ")
    );
    // Magic (6), version (2), length (2), the dict, spaces and '\n': a multiple of 64.
    let total = (10 + dict.len() + 1).div_ceil(64) * 64;
    dict.extend(std::iter::repeat_n(' ', total - 10 - dict.len() - 1));
    dict.push('\n');
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&[1, 0]);
    out.extend_from_slice(&u16::try_from(dict.len()).expect("a short header").to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    out
}

/// Appends records `rows` of the columns `values` as little-endian `f64`, field after field.
///
/// ```
/// let mut out = Vec::new();
/// trimule::formats::push_npy_rows(&mut out, &[&[1.0], &[2.0]], 0..1);
/// assert_eq!(out, [1f64.to_le_bytes(), 2f64.to_le_bytes()].concat());
/// ```
pub fn push_npy_rows(out: &mut Vec<u8>, values: &[&[f64]], rows: std::ops::Range<usize>) {
    for k in rows {
        for column in values {
            out.extend_from_slice(&column[k].to_le_bytes());
        }
    }
}

/// Reads the columns `columns` from `.npy` bytes: a structured array with those fields (as
/// trimule writes it), or a two-dimensional `float64` array with exactly those columns in
/// that order. Every value must be finite. Rows are numbered from 1 in [`Columns::lines`].
///
/// # Errors
/// [`ParseError`] (line 1 for the header, the row number for a value) for bytes that are not
/// `.npy`, a dtype other than little-endian `float64`, missing fields, a wrong column count,
/// truncated data, or a value that is NaN or infinite (the first such row, and in it the first
/// column asked for).
///
/// ```
/// let bytes = trimule::formats::write_npy(&["x"], &[&[f64::NAN]]);
/// let err = trimule::formats::read_npy(&bytes, ["x"]).unwrap_err();
/// assert_eq!(err.to_string(), "line 1, column x: NaN is not a finite number");
/// ```
pub fn read_npy<const N: usize>(
    bytes: &[u8],
    columns: [&str; N],
) -> Result<Columns<N>, ParseError> {
    let layout = NpyLayout::read(bytes, columns)?;
    let data = &bytes[layout.data_start()..];
    if data.len() < layout.data_bytes() {
        return Err(layout.cut_short());
    }
    let mut table = Columns::default();
    layout.read_rows(&data[..layout.data_bytes()], 0, &mut table)?;
    Ok(table)
}

/// Where the columns asked for stand in a `.npy` file, read from its header: the data then
/// streams in blocks of whole records ([`NpyLayout::record_bytes`]), or, for a Fortran-order
/// array, in one block.
#[derive(Debug, Clone, PartialEq)]
pub struct NpyLayout<'a, const N: usize> {
    columns: [&'a str; N],
    /// The byte offset of the data.
    data_start: usize,
    rows: usize,
    /// For each column asked for: the element's offset within a record and the step between
    /// records, in f64 units.
    place: [(usize, usize); N],
}

impl<'a, const N: usize> NpyLayout<'a, N> {
    /// Reads the header at the start of `bytes`, which must hold all of it (its length is in
    /// the first 12 bytes: [`npy_header_len`]).
    ///
    /// # Errors
    /// As [`read_npy`], for the header.
    ///
    /// ```
    /// use trimule::formats::{NpyLayout, write_npy};
    /// let bytes = write_npy(&["a", "b"], &[&[1.0, 2.0], &[3.0, 4.0]]);
    /// let layout = NpyLayout::read(&bytes, ["b"])?;
    /// assert_eq!((layout.rows(), layout.record_bytes()), (2, Some(16)));
    /// assert_eq!(layout.data_start() % 64, 0); // the header is padded to 64 bytes
    /// # Ok::<(), trimule::formats::ParseError>(())
    /// ```
    pub fn read(bytes: &[u8], columns: [&'a str; N]) -> Result<Self, ParseError> {
        let (start, length) = header_span(bytes)?;
        let header = bytes
            .get(start..start + length)
            .and_then(|h| std::str::from_utf8(h).ok())
            .ok_or_else(|| header_error("the header is cut short or not text"))?;
        let fortran = dict_value(header, "fortran_order")
            .ok_or_else(|| header_error("no 'fortran_order'"))?
            .starts_with("True");
        let shape =
            parse_shape(dict_value(header, "shape").ok_or_else(|| header_error("no 'shape'"))?)
                .ok_or_else(|| header_error("the shape is not a tuple of integers"))?;
        let descr = dict_value(header, "descr").ok_or_else(|| header_error("no 'descr'"))?;
        let (rows, place): (usize, [(usize, usize); N]) = if descr.starts_with('[') {
            let fields = parse_fields(descr).map_err(header_error)?;
            if let Some((name, dtype)) = fields.iter().find(|(_, t)| t != "<f8") {
                return Err(header_error(&format!("field '{name}' is '{dtype}', not '<f8'")));
            }
            let [rows] = shape[..] else {
                return Err(header_error("a structured array must be one-dimensional"));
            };
            let stride = fields.len();
            let mut place = [(0, stride); N];
            for (k, c) in columns.iter().enumerate() {
                let offset = fields.iter().position(|(n, _)| n == c).ok_or_else(|| {
                    header_error(&format!("no field '{c}': it needs {}", columns.join(",")))
                })?;
                place[k] = (offset, stride);
            }
            (rows, place)
        } else {
            let dtype = quoted(descr).map_or(descr, |(dtype, _)| dtype);
            if dtype != "<f8" {
                return Err(header_error(&format!("the dtype is '{dtype}', not '<f8'")));
            }
            let [rows, cols] = shape[..] else {
                return Err(header_error(&format!(
                    "a plain array must be two-dimensional, rows by the {N} columns {}",
                    columns.join(",")
                )));
            };
            if cols != N {
                return Err(header_error(&format!(
                    "{cols} columns, expected {N} ({})",
                    columns.join(",")
                )));
            }
            // C order: element (k, c) at k N + c; Fortran order: at c rows + k (saturated: a
            // shape that large is refused just below).
            (
                rows,
                std::array::from_fn(|c| if fortran { (c.saturating_mul(rows), 1) } else { (c, N) }),
            )
        };
        let layout = Self { columns, data_start: start + length, rows, place };
        if rows.checked_mul(N.max(place[0].1)).and_then(|n| n.checked_mul(8)).is_none() {
            return Err(layout.cut_short());
        }
        Ok(layout)
    }

    /// The byte offset of the data.
    #[must_use]
    pub fn data_start(&self) -> usize {
        self.data_start
    }

    /// The number of rows the header declares.
    #[must_use]
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The length of the data the header declares, in bytes.
    #[must_use]
    pub fn data_bytes(&self) -> usize {
        8 * self.rows * N.max(self.place[0].1)
    }

    /// The bytes of one record when records lie one after the other (a structured or a
    /// C-order array), so that whole records can be read block by block; `None` for a
    /// Fortran-order array, whose data is read in one block.
    #[must_use]
    pub fn record_bytes(&self) -> Option<usize> {
        let stride = self.place[0].1;
        (stride > 1 && self.place.iter().all(|&(_, step)| step == stride)).then_some(8 * stride)
    }

    /// The error for data shorter than the header declares.
    #[must_use]
    pub fn cut_short(&self) -> ParseError {
        header_error(&format!("the data is shorter than {} rows", self.rows))
    }

    /// Reads whole records `data`, the first of them row `first_row` (counted from 0), into
    /// `table`, whose rows it replaces, keeping its memory; for a Fortran-order array `data`
    /// is the whole data and `first_row` 0.
    ///
    /// # Errors
    /// The first row holding a value that is NaN or infinite, and in it the first column
    /// asked for.
    ///
    /// ```
    /// use trimule::formats::{Columns, NpyLayout, write_npy};
    /// let bytes = write_npy(&["a", "b"], &[&[1.0, 2.0], &[3.0, f64::INFINITY]]);
    /// let layout = NpyLayout::read(&bytes, ["b", "a"])?;
    /// let mut table = Columns::default();
    /// let data = &bytes[layout.data_start()..];
    /// layout.read_rows(&data[..16], 0, &mut table)?;
    /// assert_eq!(table.values, [vec![3.0], vec![1.0]]);
    /// let err = layout.read_rows(&data[16..], 1, &mut table).unwrap_err();
    /// assert_eq!(err.to_string(), "line 2, column b: inf is not a finite number");
    /// # Ok::<(), trimule::formats::ParseError>(())
    /// ```
    pub fn read_rows(
        &self,
        data: &[u8],
        first_row: usize,
        table: &mut Columns<N>,
    ) -> Result<(), ParseError> {
        let value = |b: &[u8]| f64::from_le_bytes(b.try_into().expect("eight bytes"));
        let record = self.record_bytes();
        let rows = record.map_or(self.rows, |record| data.len() / record);
        table.lines.clear();
        table.lines.extend(first_row as u64 + 1..=(first_row + rows) as u64);
        for column in &mut table.values {
            column.clear();
            column.reserve(rows);
        }
        if let Some(record) = record {
            // One pass over the records, each record's fields to their columns.
            for record in data[..rows * record].chunks_exact(record) {
                for (column, &(offset, _)) in table.values.iter_mut().zip(&self.place) {
                    column.push(value(&record[8 * offset..8 * offset + 8]));
                }
            }
        } else {
            for (column, &(offset, step)) in table.values.iter_mut().zip(&self.place) {
                column.extend((0..rows).map(|k| {
                    let at = 8 * (offset + k * step);
                    value(&data[at..at + 8])
                }));
            }
        }
        let bad = |k: usize| table.values.iter().position(|column| !column[k].is_finite());
        if let Some((k, c)) = (0..rows).find_map(|k| bad(k).map(|c| (k, c))) {
            return Err(ParseError::at(
                table.lines[k],
                self.columns[c],
                format!("{} is not a finite number", table.values[c][k]),
            ));
        }
        Ok(())
    }
}

/// How many bytes a `.npy` header takes, from the first 12 bytes of the file (fewer when
/// they already tell): what [`NpyLayout::read`] needs to be given.
///
/// # Errors
/// As [`read_npy`], for bytes that are not `.npy`.
///
/// ```
/// use trimule::formats::{npy_header, npy_header_len};
/// let header = npy_header(&["a"], 1);
/// assert_eq!(npy_header_len(&header[..12])?, header.len());
/// # Ok::<(), trimule::formats::ParseError>(())
/// ```
pub fn npy_header_len(first: &[u8]) -> Result<usize, ParseError> {
    header_span(first).map(|(start, length)| start + length)
}

fn header_error(m: &str) -> ParseError {
    ParseError::at_line(1, format!("not a readable .npy file: {m}"))
}

/// Where the header dict starts and how long it is, from the file's first bytes.
fn header_span(bytes: &[u8]) -> Result<(usize, usize), ParseError> {
    if !bytes.starts_with(MAGIC) {
        return Err(header_error("it does not start with \\x93NUMPY"));
    }
    let cut = || header_error("the file ends inside its header");
    match bytes.get(6).copied().ok_or_else(cut)? {
        1 if bytes.len() >= 10 => Ok((10, usize::from(u16::from_le_bytes([bytes[8], bytes[9]])))),
        2 | 3 if bytes.len() >= 12 => {
            let n = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
            Ok((12, usize::try_from(n).map_err(|_| header_error("header too long"))?))
        }
        1..=3 => Err(cut()),
        v => Err(header_error(&format!("version {v} is not 1, 2 or 3"))),
    }
}

/// The text after `'key':` in a header dict, up to the end of the dict.
fn dict_value<'a>(header: &'a str, key: &str) -> Option<&'a str> {
    // The first `'key'` followed by a colon: a field of that name inside 'descr' is not it.
    let quoted = format!("'{key}'");
    header.match_indices(&quoted).find_map(|(at, _)| {
        header[at + quoted.len()..].trim_start().strip_prefix(':').map(str::trim_start)
    })
}

/// `(3,)`, `(10, 6)`, `()`.
fn parse_shape(text: &str) -> Option<Vec<usize>> {
    let inner = text.strip_prefix('(')?.split(')').next()?;
    inner.split(',').map(str::trim).filter(|s| !s.is_empty()).map(|s| s.parse().ok()).collect()
}

/// `[('q1', '<f8'), ('q2', '<f8')]...`, the header from its 'descr' on, into names and
/// dtypes. Only flat fields of a name and a dtype: a field with a shape of its own
/// (`('p', '<f8', (3,))`) or with fields inside it would change the record's layout, and is
/// refused, not misread.
fn parse_fields(text: &str) -> Result<Vec<(String, String)>, &'static str> {
    const UNREAD: &str = "cannot read 'descr'";
    let mut rest = text.strip_prefix('[').ok_or(UNREAD)?;
    let mut fields = Vec::new();
    loop {
        rest = rest.trim_start_matches([' ', ',']);
        // The rest of the header follows the list.
        if rest.starts_with(']') {
            return Ok(fields);
        }
        rest = rest.strip_prefix('(').ok_or(UNREAD)?;
        let (name, after) = quoted(rest).ok_or(UNREAD)?;
        rest = after.trim_start().strip_prefix(',').ok_or(UNREAD)?.trim_start();
        if rest.starts_with('[') {
            return Err("a field with fields inside it is not supported");
        }
        let (dtype, after) = quoted(rest).ok_or(UNREAD)?;
        rest = after.trim_start();
        if rest.starts_with(',') {
            return Err("a field with a shape of its own is not supported");
        }
        rest = rest.strip_prefix(')').ok_or(UNREAD)?;
        fields.push((name.to_owned(), dtype.to_owned()));
    }
}

/// A string in single or double quotes at the start of `text`, and what follows it.
fn quoted(text: &str) -> Option<(&str, &str)> {
    let quote = text.chars().next().filter(|q| matches!(q, '\'' | '"'))?;
    let end = text[1..].find(quote)? + 1;
    Some((&text[1..end], &text[end + 1..]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plain two-dimensional array as NumPy writes one.
    fn plain(rows: usize, cols: usize, fortran: bool, data: &[f64]) -> Vec<u8> {
        let order = if fortran { "True" } else { "False" };
        file(
            &format!("{{'descr': '<f8', 'fortran_order': {order}, 'shape': ({rows}, {cols}), }}"),
            data,
        )
    }

    /// A one-dimensional structured array of `descr` with `rows` records of `data`.
    fn structured(descr: &str, rows: usize, data: &[f64]) -> Vec<u8> {
        file(&format!("{{'descr': {descr}, 'fortran_order': False, 'shape': ({rows},), }}"), data)
    }

    /// A version 1 file of the header `dict` (padded as NumPy pads it) and `data`.
    fn file(dict: &str, data: &[f64]) -> Vec<u8> {
        let mut dict = dict.to_owned();
        while !(10 + dict.len() + 1).is_multiple_of(64) {
            dict.push(' ');
        }
        dict.push('\n');
        let mut out = MAGIC.to_vec();
        out.extend_from_slice(&[1, 0]);
        out.extend_from_slice(&(dict.len() as u16).to_le_bytes());
        out.extend_from_slice(dict.as_bytes());
        for v in data {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out
    }

    /// Fields whose layout is not one `<f8` each are refused, not read with the wrong stride;
    /// a field named after a header key is only a field.
    #[test]
    fn fields_are_read_as_numpy_lays_them_out() {
        let err = |b: &[u8]| read_npy(b, ["a", "b"]).unwrap_err().to_string();
        let data = [1.0, 7.0, 7.0, 7.0, 2.0];
        let shaped = structured("[('a', '<f8'), ('note', '<f8', (3,)), ('b', '<f8')]", 1, &data);
        assert!(err(&shaped).contains("a field with a shape of its own"), "{}", err(&shaped));
        let nested = structured("[('a', '<f8'), ('p', [('x', '<f8')]), ('b', '<f8')]", 1, &data);
        assert!(err(&nested).contains("a field with fields inside it"), "{}", err(&nested));
        let named = structured(
            "[('shape', '<f8'), ('a', '<f8'), (\"b\", '<f8')]",
            2,
            &[9.0, 1.0, 2.0, 9.0, 3.0, 4.0],
        );
        let table = read_npy(&named, ["a", "b"]).unwrap();
        assert_eq!(table.values, [vec![1.0, 3.0], vec![2.0, 4.0]]);
    }

    #[test]
    fn plain_arrays_in_c_and_fortran_order() {
        let c = plain(2, 3, false, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        let t = read_npy(&c, ["a", "b", "c"]).unwrap();
        assert_eq!(t.values, [vec![1.0, 4.0], vec![2.0, 5.0], vec![3.0, 6.0]]);
        let f = plain(2, 3, true, &[1.0, 4.0, 2.0, 5.0, 3.0, 6.0]);
        assert_eq!(read_npy(&f, ["a", "b", "c"]).unwrap(), t);
    }

    #[test]
    fn bad_files_are_errors_that_say_why() {
        let err = |b: &[u8]| read_npy(b, ["a", "b"]).unwrap_err().to_string();
        assert!(err(b"x,y\n1,2\n").contains("does not start with"));
        let whole = plain(1, 2, false, &[1.0, 2.0]);
        assert!(
            err(&whole[..8]).contains("the file ends inside its header"),
            "{}",
            err(&whole[..8])
        );
        let mut v2 = whole[..11].to_vec();
        v2[6] = 2;
        assert!(err(&v2).contains("the file ends inside its header"), "{}", err(&v2));
        assert!(err(&plain(2, 3, false, &[0.0; 6])).contains("3 columns, expected 2"));
        assert!(err(&plain(2, 2, false, &[0.0; 3])).contains("shorter than 2 rows"));
        let written = write_npy(&["a", "c"], &[&[1.0], &[2.0]]);
        assert!(err(&written).contains("no field 'b'"));
        let mut f4 = write_npy(&["a", "b"], &[&[1.0], &[2.0]]);
        let at = f4.windows(3).position(|w| w == b"<f8").unwrap();
        f4[at + 2] = b'4';
        assert!(err(&f4).contains("'<f4', not '<f8'"));
    }

    /// The first value that is not finite is named column by column as they are asked for,
    /// however the array lays its values out.
    #[test]
    fn the_first_non_finite_value_is_named_by_row_then_column() {
        let data = [1.0, 2.0, 3.0, f64::INFINITY, f64::NAN, 6.0];
        let structured =
            write_npy(&["a", "b"], &[&[1.0, 3.0, f64::NAN], &[2.0, f64::INFINITY, 6.0]]);
        for bytes in [
            plain(3, 2, false, &data),
            plain(3, 2, true, &[1.0, 3.0, f64::NAN, 2.0, f64::INFINITY, 6.0]),
            structured.clone(),
        ] {
            let e = read_npy(&bytes, ["a", "b"]).unwrap_err().to_string();
            assert!(e.contains("line 2, column b: inf is not a finite number"), "{e}");
        }
        // In one row, the columns in the order asked for.
        let both = write_npy(&["a", "b"], &[&[1.0, f64::NAN], &[2.0, f64::INFINITY]]);
        let e = read_npy(&both, ["b", "a"]).unwrap_err().to_string();
        assert!(e.contains("line 2, column b: inf is not a finite number"), "{e}");
        let e = read_npy(&both, ["a", "b"]).unwrap_err().to_string();
        assert!(e.contains("line 2, column a: NaN is not a finite number"), "{e}");
    }

    #[test]
    fn records_read_in_blocks_are_the_records_read_whole() {
        let a: Vec<f64> = (0..1000).map(|k| f64::from(k) * 0.5).collect();
        let b: Vec<f64> = (0..1000).map(|k| -f64::from(k)).collect();
        let bytes = write_npy(&["a", "b", "c"], &[&a, &b, &a]);
        let whole = read_npy(&bytes, ["b", "a"]).unwrap();
        let layout = NpyLayout::read(&bytes, ["b", "a"]).unwrap();
        let record = layout.record_bytes().unwrap();
        let data = &bytes[layout.data_start()..];
        let mut joined = Columns::<2>::default();
        let mut part = Columns::default();
        for (i, block) in data.chunks(37 * record).enumerate() {
            layout.read_rows(block, 37 * i, &mut part).unwrap();
            joined.append(&part);
        }
        assert_eq!(joined, whole);
    }

    #[test]
    fn written_arrays_read_back_bit_for_bit() {
        let a: Vec<f64> = (0..1000).map(|k| f64::from(k).sin() * 1e3).collect();
        let b: Vec<f64> = a.iter().map(|x| -x / 7.0).collect();
        let bytes = write_npy(&["a", "b"], &[&a, &b]);
        let t = read_npy(&bytes, ["a", "b"]).unwrap();
        assert_eq!(t.values, [a, b]);
        assert_eq!(t.lines.last(), Some(&1000));
    }
}
