//! Splits CLSF/APT text into records: physical lines joined by a trailing `$`, `$$` comments
//! cut off, and a map from the joined text back to lines and columns.

use std::borrow::Cow;
use std::ops::Range;

use crate::formats::ParseError;

use super::number::shown;

/// A stretch of one physical line that belongs to a record's joined content.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Piece {
    /// Where the stretch starts in the joined content.
    pub logical_start: usize,
    /// Where it starts in the lexed text, in bytes.
    pub start: usize,
    /// Its length in bytes.
    pub len: usize,
    /// Its 1-based physical line.
    pub line: u64,
    /// Where that physical line starts in the lexed text (columns count from there).
    pub line_start: usize,
}

/// One record as the lexer sees it, before its fields are interpreted.
#[derive(Debug, Clone)]
pub(crate) struct Lexed<'a> {
    /// The exact bytes of the record, line endings included.
    pub raw: &'a str,
    /// 1-based line of its first physical line.
    pub line: u64,
    /// The content: the lines with comments, continuation marks and line endings removed.
    pub content: Cow<'a, str>,
    /// Where the first stretch of `content` came from.
    first: Piece,
    /// Where the stretches of continuation lines came from: empty, and so never allocated,
    /// for the one-line records that make up nearly every file.
    more: Vec<Piece>,
    /// The text after `$$` when the whole record is a comment.
    pub comment: Option<&'a str>,
    text: &'a str,
}

impl Lexed<'_> {
    /// Where each stretch of `content` came from, in order.
    pub(crate) fn pieces(&self) -> impl DoubleEndedIterator<Item = &Piece> {
        std::iter::once(&self.first).chain(&self.more)
    }

    /// The physical line and the 1-based character column of a byte offset in `content`.
    pub(crate) fn position(&self, offset: usize) -> (u64, String) {
        let Some(piece) = self.pieces().rev().find(|p| p.logical_start <= offset) else {
            return (self.line, "1".to_owned());
        };
        let abs = (piece.start + (offset - piece.logical_start)).min(self.text.len());
        let column = self.text.get(piece.line_start..abs).map_or(0, |s| s.chars().count()) + 1;
        (piece.line, column.to_string())
    }

    /// A parse error at a byte offset of `content`.
    pub(crate) fn error_at(&self, offset: usize, message: impl Into<String>) -> ParseError {
        let (line, column) = self.position(offset);
        ParseError::at(line, column, message)
    }

    /// The byte ranges of the lexed text that hold `range` of `content`, in order. A range
    /// that crosses a continuation comes back in several parts.
    pub(crate) fn source_ranges(&self, range: Range<usize>) -> Vec<Range<usize>> {
        self.pieces()
            .filter_map(|p| {
                let lo = range.start.max(p.logical_start);
                let hi = range.end.min(p.logical_start + p.len);
                (lo < hi)
                    .then(|| p.start + (lo - p.logical_start)..p.start + (hi - p.logical_start))
            })
            .collect()
    }

    /// The byte offset in the lexed text just after `offset` bytes of `content`: where text
    /// inserted there goes (before a continuation mark, not after it).
    pub(crate) fn source_offset(&self, offset: usize) -> usize {
        self.pieces()
            .find(|p| p.logical_start <= offset && offset <= p.logical_start + p.len)
            .map_or(self.raw.len(), |p| p.start + (offset - p.logical_start))
    }
}

/// Iterates over the records of a text. After an error it yields nothing more.
pub(crate) struct Lexer<'a> {
    text: &'a str,
    pos: usize,
    line: u64,
    failed: bool,
    /// Whether `text` starts the file, where a byte-order mark may stand.
    at_file_start: bool,
}

impl<'a> Lexer<'a> {
    /// Lexes `text`, whose first line is line `first_line` of the file.
    pub(crate) fn new(text: &'a str, first_line: u64) -> Self {
        Self { text, pos: 0, line: first_line, failed: false, at_file_start: first_line == 1 }
    }

    fn next_record(&mut self) -> Result<Lexed<'a>, ParseError> {
        let text = self.text;
        let start = self.pos;
        let first_line = self.line;
        let mut first: Option<Piece> = None;
        let mut more: Vec<Piece> = Vec::new();
        let mut logical = 0;
        let mut comment = None;
        loop {
            let line_start = self.pos;
            let rest = &text[line_start..];
            let (body_len, next, had_newline) = match memchr::memchr(b'\n', rest.as_bytes()) {
                Some(nl) => (nl, line_start + nl + 1, true),
                None => (rest.len(), text.len(), false),
            };
            let mut body = &rest[..body_len];
            if had_newline && body.ends_with('\r') {
                body = &body[..body.len() - 1];
            }
            check_text(body, self.line)?;
            // A byte-order mark is part of the first record's bytes but not of its content.
            let skip = if self.at_file_start && line_start == 0 && body.starts_with('\u{feff}') {
                3
            } else {
                0
            };
            let body = &body[skip..];
            let code_len = comment_start(body).unwrap_or(body.len());
            let code = &body[..code_len];
            if code_len < body.len() && first.is_none() && code.trim().is_empty() {
                comment = Some(&body[code_len + 2..]);
            }
            let trimmed = code.trim_end();
            let continued = trimmed.ends_with('$');
            let len = if continued { trimmed.len() - 1 } else { code_len };
            let piece = Piece {
                logical_start: logical,
                start: line_start + skip,
                len,
                line: self.line,
                line_start,
            };
            if first.is_none() {
                first = Some(piece);
            } else {
                more.push(piece);
            }
            logical += len;
            self.pos = next;
            if had_newline {
                self.line += 1;
            }
            if !continued {
                break;
            }
            if self.pos >= text.len() {
                let (line, col) = (
                    self.line - u64::from(had_newline),
                    text[line_start..line_start + skip + trimmed.len()].chars().count(),
                );
                return Err(ParseError::at(
                    line,
                    col.to_string(),
                    "the record continues with \"$\" but the file ends: expected a continuation line",
                ));
            }
        }
        let first = first.expect("every record has a first line");
        let content = if more.is_empty() {
            Cow::Borrowed(&text[first.start..first.start + first.len])
        } else {
            Cow::Owned(
                std::iter::once(&first)
                    .chain(&more)
                    .map(|p| &text[p.start..p.start + p.len])
                    .collect(),
            )
        };
        Ok(Lexed {
            raw: &text[start..self.pos],
            line: first_line,
            content,
            first,
            more,
            comment,
            text,
        })
    }
}

impl<'a> Iterator for Lexer<'a> {
    type Item = Result<Lexed<'a>, ParseError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.failed || self.pos >= self.text.len() {
            return None;
        }
        let r = self.next_record();
        self.failed = r.is_err();
        Some(r)
    }
}

/// Where the first `$$` of a line starts: `body.find("$$")`, by `memchr` of the rare `$`.
fn comment_start(body: &str) -> Option<usize> {
    let bytes = body.as_bytes();
    let mut from = 0;
    while let Some(k) = memchr::memchr(b'$', &bytes[from..]) {
        let at = from + k;
        if bytes.get(at + 1) == Some(&b'$') {
            return Some(at);
        }
        from = at + 1;
    }
    None
}

/// Rejects control characters: a CLSF file is text, and a NUL or a lone carriage return
/// means binary data or a damaged file rather than a record to pass through.
fn check_text(body: &str, line: u64) -> Result<(), ParseError> {
    let control = |b: u8| (b < 0x20 && b != b'\t') || b == 0x7f;
    // A line is nearly always clean: one pass without an early exit, which the compiler
    // vectorises, and the search for the first bad byte only when there is one.
    if !body.bytes().fold(false, |bad, b| bad | control(b)) {
        return Ok(());
    }
    let Some(bad) = body.bytes().position(control) else { return Ok(()) };
    let column = (body[..bad].chars().count() + 1).to_string();
    let b = body.as_bytes()[bad];
    let message = if b == b'\r' {
        "carriage return not followed by a line feed: expected LF or CRLF line endings".to_owned()
    } else {
        format!("control character U+{b:04X}: expected text, not binary data")
    };
    Err(ParseError::at(line, column, message))
}

/// Checks that `bytes` is UTF-8 text, naming the line and column of the first bad byte.
pub(crate) fn check_utf8(bytes: &[u8]) -> Result<&str, ParseError> {
    std::str::from_utf8(bytes).map_err(|e| {
        let good = &bytes[..e.valid_up_to()];
        let line = 1 + good.iter().filter(|&&b| b == b'\n').count() as u64;
        let line_start = good.iter().rposition(|&b| b == b'\n').map_or(0, |p| p + 1);
        // The prefix is valid UTF-8, so this never falls back.
        let column = std::str::from_utf8(&good[line_start..]).map_or(0, |s| s.chars().count()) + 1;
        let byte = bytes.get(e.valid_up_to()).copied().unwrap_or(0);
        ParseError::at(
            line,
            column.to_string(),
            format!("invalid UTF-8 (byte 0x{byte:02X}): expected text, not binary data"),
        )
    })
}

/// A record's content split into its major word and its comma-separated fields.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Statement<'c> {
    /// The major word, trimmed (`GOTO`, `TOOL PATH`, `END-OF-PATH`, ...).
    pub word: &'c str,
    /// Where the major word starts in the content.
    pub word_start: usize,
    /// Whether a `/` follows the major word.
    pub slash: bool,
    params: &'c str,
    params_start: usize,
}

/// One field: its trimmed text and its byte range in the content.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Field<'c> {
    pub text: &'c str,
    pub start: usize,
}

impl Field<'_> {
    pub(crate) fn end(&self) -> usize {
        self.start + self.text.len()
    }
}

impl<'c> Statement<'c> {
    pub(crate) fn new(content: &'c str) -> Self {
        let (head, slash) = match content.find('/') {
            Some(slash) => (&content[..slash], Some(slash)),
            None => (content, None),
        };
        let word_start = head.len() - head.trim_start().len();
        let params_start = slash.map_or(content.len(), |s| s + 1);
        Self {
            word: head.trim(),
            word_start,
            slash: slash.is_some(),
            params: &content[params_start..],
            params_start,
        }
    }

    /// The fields after the `/`, trimmed. A `/` with nothing after it has no fields.
    pub(crate) fn fields(&self) -> impl Iterator<Item = Field<'c>> + 'c {
        let params = self.params;
        let base = self.params_start;
        let empty = params.trim().is_empty();
        params
            .split(',')
            .scan(0usize, move |offset, raw| {
                let start = *offset;
                *offset += raw.len() + 1;
                let lead = raw.len() - raw.trim_start().len();
                Some(Field { text: raw.trim(), start: base + start + lead })
            })
            .filter(move |_| !empty)
    }

    /// Where the content ends, for "expected more" errors.
    pub(crate) fn end(&self) -> usize {
        self.params_start + self.params.trim_end().len()
    }
}

/// Describes a field for a message.
pub(crate) fn quoted(field: &str) -> String {
    format!("\"{}\"", shown(field))
}

/// Whether the line that ends at byte `newline` of `text` (a `\n`) is continued by a `$`.
pub(crate) fn continues(text: &str, newline: usize) -> bool {
    let start = text[..newline].rfind('\n').map_or(0, |p| p + 1);
    let body = text[start..newline].trim_end_matches('\r');
    let code = body.find("$$").map_or(body, |c| &body[..c]);
    code.trim_end().ends_with('$')
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lex(text: &str) -> Vec<Lexed<'_>> {
        Lexer::new(text, 1).collect::<Result<_, _>>().unwrap()
    }

    #[test]
    fn records_keep_their_bytes_and_lines() {
        let text = "GOTO/1,2,3\r\n$$ note\nKNOT/1,$\n  2,3  \nRAPID";
        let r = lex(text);
        assert_eq!(r.len(), 4);
        assert_eq!(r.iter().map(|r| r.raw).collect::<String>(), text);
        assert_eq!(r[0].content, "GOTO/1,2,3");
        assert_eq!(r[1].comment, Some(" note"));
        assert_eq!(r[2].line, 3);
        assert_eq!(r[2].content, "KNOT/1,  2,3  ");
        assert_eq!(r[2].raw, "KNOT/1,$\n  2,3  \n");
        assert_eq!(r[2].position(9), (4, "3".to_owned()));
        assert_eq!(r[3].line, 5);
    }

    #[test]
    fn fields_are_trimmed_with_offsets() {
        let s = Statement::new("GOTO / 1, 2 ,3");
        assert_eq!(s.word, "GOTO");
        let f: Vec<_> = s.fields().collect();
        assert_eq!(f[1], Field { text: "2", start: 10 });
        assert_eq!(Statement::new("GOTO/").fields().count(), 0);
        assert_eq!(Statement::new("RAPID").fields().count(), 0);
    }

    #[test]
    fn source_ranges_cross_continuations() {
        let r = &lex("A/12$\n34\n")[0];
        assert_eq!(r.content, "A/1234");
        assert_eq!(r.source_ranges(2..6), vec![2..4, 6..8]);
        assert_eq!(r.source_offset(6), 8);
        assert_eq!(r.source_offset(4), 4);
    }

    #[test]
    fn errors_name_line_and_column() {
        let e = Lexer::new("GOTO/1,$", 1).next().unwrap().unwrap_err();
        assert_eq!(e, ParseError::at(1, "8", e.message.clone()));
        let e = Lexer::new("A\nB\0", 1).nth(1).unwrap().unwrap_err();
        assert_eq!((e.line, e.column.as_deref()), (2, Some("2")));
        let e = check_utf8(b"ok\nab\xff").unwrap_err();
        assert_eq!((e.line, e.column.as_deref()), (2, Some("3")));
    }
}
