//! Tables of numbers (`ik`, `fk`) streamed from their input to standard output in blocks.
//!
//! The input goes through one buffer of about [`BLOCK_BYTES`], a block of whole lines (CSV)
//! or whole records (`.npy`) at a time; each block is parsed, solved and formatted on every
//! thread while the block before is written. So a table of any length runs in the same
//! memory, and touches no new memory after its first blocks (page faults were most of the
//! system time of `ik` on a million `.npy` poses).
//!
//! When standard output is a file written at its end (`>`, `>>`), the results go out block by
//! block, and a failure part way cuts the file back to where it stood: nothing that looks like
//! a result is left; JSON too, as serde_json's pretty printer writes an array of objects.
//! Otherwise (a pipe, a terminal, `.npy` out of a CSV, whose length is known only at the end,
//! or a file written in place, `1<>`) the formatted blocks are spooled to an unnamed temporary
//! file, in the same memory as a stream, and copied out once every row has passed; a spooled
//! table's failed copy to a file is cut back too.

use std::fs;
use std::io::{self, IsTerminal as _, Read, Seek as _, Write as _};
use std::path::Path;

use miette::{IntoDiagnostic, Result, WrapErr, miette};
use trimule::formats::{
    ColumnReader, Columns, NpyLayout, npy_header, npy_header_len, push_csv_header, push_csv_rows,
    push_npy_rows,
};

use crate::io::{Format, UTF16, fill_pieces, json_end, looks_utf16, push_json_rows};
use crate::outputs::stdout_result;

/// Input bytes per block: large enough that the hand-over between threads is amortised, small
/// enough that two blocks' buffers stay a few tens of megabytes.
const BLOCK_BYTES: usize = 1 << 21;

/// The results of a block's rows: columns in the order of the output's header.
pub(crate) trait Results: Default + Send {
    /// The columns, each as long as the block.
    fn columns(&self) -> Vec<&[f64]>;
}

/// A row of a block (counted from 0 in the block) that has no result, and why.
pub(crate) struct RowError {
    pub(crate) row: usize,
    pub(crate) message: String,
}

/// A table job: where the rows come from, what they are called, what comes out.
pub(crate) struct TableJob<'a, const N: usize> {
    /// The input file, `None` or `-` for standard input.
    pub(crate) input: Option<&'a Path>,
    /// `--max-input-mib`, in bytes.
    pub(crate) max_bytes: u64,
    /// The input's columns, in the order `solve` gets them.
    pub(crate) columns: [&'static str; N],
    /// The output's header.
    pub(crate) output: &'a [&'static str],
    pub(crate) format: Format,
}

impl<const N: usize> TableJob<'_, N> {
    /// Reads the input block by block, `solve`s each block in input order and writes the
    /// results to standard output. An error names the input and the line (the row, for
    /// `.npy`); standard output is then as it was.
    pub(crate) fn run<R: Results>(
        &self,
        mut solve: impl FnMut(&mut Columns<N>, &mut R) -> std::result::Result<(), RowError> + Send,
    ) -> Result<()> {
        let mut source = Source::open(self.input, self.max_bytes)?;
        let mut reader = source.table_reader(self.columns)?;
        let name = source.name.clone();
        let mut sink = Sink::new(self.format, self.output, reader.rows())?;
        let mut next_block = |block: &mut Block<N, R>| -> Result<bool> {
            if !reader.read(&mut source, &mut block.rows)? {
                return Ok(false);
            }
            if !block.rows.is_empty() {
                solve(&mut block.rows, &mut block.results).map_err(|e| {
                    miette!("{name}: line {}: {}", block.rows.lines[e.row], e.message)
                })?;
            }
            Ok(true)
        };
        let result = sink.run(&mut next_block);
        if result.is_err() {
            sink.undo();
        }
        result
    }
}

/// One block in flight: its rows, their results, and the results' bytes.
struct Block<const N: usize, R> {
    rows: Columns<N>,
    results: R,
    pieces: Vec<Vec<u8>>,
}

impl<const N: usize, R: Default> Default for Block<N, R> {
    fn default() -> Self {
        Self { rows: Columns::default(), results: R::default(), pieces: Vec::new() }
    }
}

/// The input, read through a bounded buffer.
struct Source {
    name: String,
    reader: Box<dyn Read + Send>,
    buf: Vec<u8>,
    /// The bytes at the front of `buf` already handed out.
    used: usize,
    /// The bytes of the input before `buf`'s first.
    offset: u64,
    max_bytes: u64,
    eof: bool,
}

const NPY_MAGIC: &[u8] = b"\x93NUMPY";

impl Source {
    fn open(path: Option<&Path>, max_bytes: u64) -> Result<Self> {
        let (name, reader, input): (String, Box<dyn Read + Send>, _) = match path {
            Some(p) if p.as_os_str() != "-" => {
                let name = p.display().to_string();
                let file = fs::File::open(p)
                    .into_diagnostic()
                    .wrap_err_with(|| format!("cannot read {name}"))?;
                let input = file.metadata().ok();
                (name, Box::new(file), input)
            }
            _ => ("<stdin>".to_owned(), Box::new(io::stdin()), stdin_metadata()),
        };
        if input.is_some_and(|input| is_stdout(&input)) {
            return Err(miette!(
                "{name} is also standard output: the table would read back the rows it writes \
                 (or find its input emptied by the shell's >); write to another file"
            ));
        }
        Ok(Self { name, reader, buf: Vec::new(), used: 0, offset: 0, max_bytes, eof: false })
    }

    /// The bytes not yet handed out.
    fn rest(&self) -> &[u8] {
        &self.buf[self.used..]
    }

    /// Reads until at least `want` bytes are not yet handed out, or the input ends; `text`
    /// refuses a NUL byte in what is read, naming its line as `line` of the first byte not
    /// yet handed out.
    fn fill(&mut self, want: usize, text: Option<u64>) -> Result<()> {
        if self.used > 0 {
            self.buf.drain(..self.used);
            self.offset += self.used as u64;
            self.used = 0;
        }
        let before = self.buf.len();
        while self.buf.len() < want && !self.eof {
            let room = (want - self.buf.len()).max(1 << 16);
            // One byte past the cap tells an input over it from one that ends there.
            let cap = (self.max_bytes + 1).saturating_sub(self.offset + self.buf.len() as u64);
            let room = (room as u64).min(cap);
            self.buf.try_reserve(room as usize).map_err(|_| {
                miette!("{}: cannot hold {} MiB of it in memory", self.name, room >> 20)
            })?;
            let n = (&mut self.reader)
                .take(room)
                .read_to_end(&mut self.buf)
                .map_err(|e| miette!("{}: cannot read: {e}", self.name))?;
            if self.offset + self.buf.len() as u64 > self.max_bytes {
                return Err(miette!(
                    "{}: larger than {} MiB (--max-input-mib)",
                    self.name,
                    self.max_bytes >> 20
                ));
            }
            self.eof = (n as u64) < room;
        }
        match text {
            Some(line) => self.refuse_nul(before, line),
            None => Ok(()),
        }
    }

    /// An error at the first NUL byte from `buf[from]` on, naming its line from `line`, the
    /// line of the first byte not yet handed out.
    fn refuse_nul(&self, from: usize, line: u64) -> Result<()> {
        let Some(k) = memchr::memchr(0, &self.buf[from..]) else { return Ok(()) };
        if self.offset == 0 && from == 0 && looks_utf16(&self.buf) {
            return Err(miette!("{}: {UTF16}", self.name));
        }
        let at = from + k;
        let line = line + memchr::memchr_iter(b'\n', &self.buf[self.used..at]).count() as u64;
        Err(miette!(
            "{}: line {line}: a NUL byte (offset {}): not a text file",
            self.name,
            self.offset + at as u64
        ))
    }

    /// The reader of the table's rows: `.npy` when the input starts with NumPy's magic
    /// string, else CSV.
    fn table_reader<const N: usize>(&mut self, columns: [&'static str; N]) -> Result<Rows<N>> {
        self.fill(BLOCK_BYTES, None)?;
        if !self.rest().starts_with(NPY_MAGIC) {
            self.refuse_nul(0, 1)?;
            return Ok(Rows::Csv(ColumnReader::new(columns)));
        }
        let name = self.name.clone();
        let fail = |e: trimule::formats::ParseError| miette!("{name}: {e}");
        let header = npy_header_len(self.rest()).map_err(fail)?;
        self.fill(header, None)?;
        let layout = NpyLayout::read(self.rest(), columns).map_err(fail)?;
        self.used = layout.data_start();
        Ok(Rows::Npy { layout, next: 0 })
    }
}

/// How the rows are read from the input.
enum Rows<const N: usize> {
    Csv(ColumnReader<'static, N>),
    /// `next`: the row the next block starts on.
    Npy {
        layout: NpyLayout<'static, N>,
        next: usize,
    },
}

impl<const N: usize> Rows<N> {
    /// The number of rows, where the input's header tells it.
    fn rows(&self) -> Option<usize> {
        match self {
            Rows::Csv(_) => None,
            Rows::Npy { layout, .. } => Some(layout.rows()),
        }
    }

    /// Reads the next block of rows into `rows`; `false` at the end of the input.
    fn read(&mut self, source: &mut Source, rows: &mut Columns<N>) -> Result<bool> {
        let name = source.name.clone();
        let fail = |e: trimule::formats::ParseError| miette!("{name}: {e}");
        match self {
            Rows::Csv(reader) => {
                if source.rest().is_empty() && source.eof {
                    reader.finish().map_err(fail)?;
                    return Ok(false);
                }
                let mut want = BLOCK_BYTES;
                // Whole lines: up to the last line feed, or the end of the input.
                let end = loop {
                    source.fill(want, Some(reader.line()))?;
                    let rest = source.rest();
                    match memchr::memrchr(b'\n', rest) {
                        _ if source.eof => break rest.len(),
                        Some(k) => break k + 1,
                        // A line longer than a block.
                        None => want = rest.len() * 2,
                    }
                };
                let block = &source.buf[source.used..source.used + end];
                reader.read_block(block, rows).map_err(fail)?;
                source.used += end;
                Ok(true)
            }
            Rows::Npy { layout, next } => {
                let left = layout.rows() - *next;
                if left == 0 {
                    return Ok(false);
                }
                // Whole records, or for a Fortran-order array all the data at once.
                let (want, count) = match layout.record_bytes() {
                    Some(record) => {
                        let count = (BLOCK_BYTES / record).clamp(1, left);
                        (count * record, count)
                    }
                    None => (layout.data_bytes(), left),
                };
                source.fill(want, None)?;
                if source.rest().len() < want {
                    return Err(fail(layout.cut_short()));
                }
                let block = &source.buf[source.used..source.used + want];
                layout.read_rows(block, *next, rows).map_err(fail)?;
                source.used += want;
                *next += count;
                Ok(true)
            }
        }
    }
}

/// Where the results go.
enum Sink {
    /// Standard output is a file written at its end: each block is written as it is done.
    Stream { out: StdoutFile, format: Format, header: Vec<&'static str> },
    /// Spooled: each block's bytes go to an unnamed file of the system's temporary directory
    /// as it is done (memory stays a block's, whatever the table's length), copied to
    /// standard output after the head (which for `.npy` needs the row count) once every row
    /// has passed; `out`, when standard output is a file written at its end, is cut back if
    /// that copy fails.
    Spooled { spool: fs::File, format: Format, header: Vec<&'static str>, out: Option<StdoutFile> },
}

/// What opens a table of `rows` rows named `header` in `format`.
fn head(format: Format, header: &[&'static str], rows: usize) -> Vec<u8> {
    match format {
        Format::Npy => npy_header(header, rows),
        Format::Json => b"[".to_vec(),
        Format::Csv => {
            let mut text = Vec::new();
            push_csv_header(&mut text, header);
            text
        }
    }
}

/// What closes a table of `rows` rows in `format`: JSON's `]`, nothing for the others.
fn tail(format: Format, rows: usize) -> &'static [u8] {
    if format == Format::Json { json_end(rows) } else { b"" }
}

impl Sink {
    fn new(format: Format, header: &[&'static str], rows: Option<usize>) -> Result<Self> {
        let streams = match format {
            Format::Json | Format::Csv => true,
            Format::Npy => rows.is_some(),
        };
        let mut out = match StdoutFile::at_end()? {
            Some(out) if streams => out,
            out => {
                if format == Format::Npy && io::stdout().is_terminal() {
                    return Err(miette!(
                        "--format npy writes binary data: redirect it to a file (> joints.npy)"
                    ));
                }
                let spool = tempfile::tempfile()
                    .into_diagnostic()
                    .wrap_err("cannot make a temporary file to hold the table in")?;
                return Ok(Self::Spooled { spool, format, header: header.to_vec(), out });
            }
        };
        if let Err(e) = out.file.write_all(&head(format, header, rows.unwrap_or(0))) {
            out.undo();
            return Err(stdout_error(e));
        }
        Ok(Self::Stream { out, format, header: header.to_vec() })
    }

    /// Runs the blocks `next` fills to the end, each block's bytes written while the next is
    /// read, solved and formatted.
    fn run<const N: usize, R: Results>(
        &mut self,
        next: &mut (impl FnMut(&mut Block<N, R>) -> Result<bool> + Send),
    ) -> Result<()> {
        match self {
            Sink::Stream { out, format, header } => {
                let rows = write_blocks(&mut out.file, format, header, next, stdout_error)?;
                out.file.write_all(tail(*format, rows)).map_err(stdout_error)?;
                out.file.flush().map_err(stdout_error)
            }
            Sink::Spooled { spool, format, header, .. } => {
                let rows = write_blocks(spool, format, header, next, spool_error)?;
                spool.seek(io::SeekFrom::Start(0)).map_err(spool_error)?;
                let mut stdout = io::stdout().lock();
                let mut write = |bytes: &[u8]| stdout_result(stdout.write_all(bytes));
                write(&head(*format, header, rows))?;
                let mut buf = vec![0; BLOCK_BYTES];
                loop {
                    let n = spool.read(&mut buf).map_err(spool_error)?;
                    if n == 0 {
                        break;
                    }
                    write(&buf[..n])?;
                }
                write(tail(*format, rows))?;
                stdout_result(stdout.flush())
            }
        }
    }

    /// Cuts standard output back to where it stood before the table, where it is a file
    /// written at its end.
    fn undo(&self) {
        match self {
            Sink::Stream { out, .. } | Sink::Spooled { out: Some(out), .. } => out.undo(),
            Sink::Spooled { out: None, .. } => {}
        }
    }
}

/// Writes the blocks `next` fills to `file` as they are formatted, each block written while
/// the next is read, solved and formatted; returns the rows written. `fail` names a failed
/// write.
fn write_blocks<const N: usize, R: Results>(
    file: &mut fs::File,
    format: &Format,
    header: &[&'static str],
    next: &mut (impl FnMut(&mut Block<N, R>) -> Result<bool> + Send),
    fail: fn(io::Error) -> miette::Report,
) -> Result<usize> {
    let mut format = Formatting { format, header, rows: 0 };
    let (mut ready, mut spare) = (Block::<N, R>::default(), Block::<N, R>::default());
    let mut more = prepare(&mut ready, next, &mut format)?;
    while more {
        let (written, prepared) = rayon::join(
            || ready.pieces.iter().try_for_each(|p| file.write_all(p)),
            || prepare(&mut spare, next, &mut format),
        );
        written.map_err(fail)?;
        more = prepared?;
        std::mem::swap(&mut ready, &mut spare);
    }
    Ok(format.rows)
}

/// A failed read or write of the spooled table.
fn spool_error(e: io::Error) -> miette::Report {
    miette::Report::from_err(e).wrap_err("cannot hold the table in a temporary file")
}

/// Standard output as a regular file that this run's bytes go to the end of, and that end.
struct StdoutFile {
    file: fs::File,
    start: u64,
}

impl StdoutFile {
    /// Standard output if it is a regular file written at its end (`>`, `>>`): a failure can
    /// then cut it back to `start`. `None` for anything else, also for a file open for reading
    /// and writing at an offset inside it (`1<>`), whose bytes a write would replace: the table
    /// is then held, and nothing is written unless every row passes.
    fn at_end() -> Result<Option<Self>> {
        let Some(mut file) = stdout_file() else { return Ok(None) };
        let position = file.stream_position().into_diagnostic()?;
        let start = file.metadata().into_diagnostic()?.len();
        // A file opened to append is written at its end whatever its offset says.
        Ok((position == start || appends(&file)).then_some(Self { file, start }))
    }

    fn undo(&self) {
        let _ = self.file.set_len(self.start);
        let _ = (&self.file).seek(io::SeekFrom::Start(self.start));
    }
}

/// How a streamed table's blocks are formatted: the format, the output's header, and the
/// rows formatted so far (a JSON row is written after a comma unless it is the first).
struct Formatting<'a> {
    format: &'a Format,
    header: &'a [&'static str],
    rows: usize,
}

/// Fills the next block and formats its results; `false` at the end of the input.
fn prepare<const N: usize, R: Results>(
    block: &mut Block<N, R>,
    next: &mut impl FnMut(&mut Block<N, R>) -> Result<bool>,
    format: &mut Formatting<'_>,
) -> Result<bool> {
    if !next(block)? {
        return Ok(false);
    }
    format_pieces(block, format);
    format.rows += block.rows.len();
    Ok(true)
}

/// Formats a block's results into its pieces, side by side.
fn format_pieces<const N: usize, R: Results>(block: &mut Block<N, R>, format: &Formatting<'_>) {
    let rows = block.rows.len();
    let columns = block.results.columns();
    let columns: Vec<&[f64]> = columns.iter().map(|c| &c[..rows]).collect();
    let pieces = rayon::current_num_threads().max(1) * 4;
    let per_piece = rows.div_ceil(pieces).max(1);
    block.pieces.resize_with(pieces, Vec::new);
    let (header, before) = (format.header, format.rows);
    fill_pieces(&mut block.pieces, 0..rows, per_piece, &|piece, rows| match format.format {
        Format::Npy => push_npy_rows(piece, &columns, rows),
        Format::Json => push_json_rows(piece, header, &columns, rows, before),
        Format::Csv => push_csv_rows(piece, &columns, rows),
    });
}

/// Standard output as a file, when it is a regular file.
#[cfg(unix)]
fn stdout_file() -> Option<fs::File> {
    use std::os::fd::AsFd as _;
    let file = file_of(io::stdout().as_fd())?;
    file.metadata().ok()?.is_file().then_some(file)
}

/// A file of its own for the open file `fd` refers to.
#[cfg(unix)]
fn file_of(fd: std::os::fd::BorrowedFd<'_>) -> Option<fs::File> {
    fd.try_clone_to_owned().ok().map(fs::File::from)
}

#[cfg(not(unix))]
fn stdout_file() -> Option<fs::File> {
    None
}

/// The file standard input reads, if it is one.
#[cfg(unix)]
fn stdin_metadata() -> Option<fs::Metadata> {
    use std::os::fd::AsFd as _;
    file_of(io::stdin().as_fd())?.metadata().ok()
}

#[cfg(not(unix))]
fn stdin_metadata() -> Option<fs::Metadata> {
    None
}

/// Whether `input` is the regular file standard output goes to.
#[cfg(unix)]
fn is_stdout(input: &fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt as _;
    let output = stdout_file().and_then(|file| file.metadata().ok());
    input.is_file()
        && output.is_some_and(|out| (out.dev(), out.ino()) == (input.dev(), input.ino()))
}

#[cfg(not(unix))]
fn is_stdout(_: &fs::Metadata) -> bool {
    false
}

/// Whether `file` was opened to append (`>>`).
#[cfg(unix)]
fn appends(file: &fs::File) -> bool {
    rustix::fs::fcntl_getfl(file).is_ok_and(|flags| flags.contains(rustix::fs::OFlags::APPEND))
}

#[cfg(not(unix))]
fn appends(_: &fs::File) -> bool {
    false
}

fn stdout_error(e: io::Error) -> miette::Report {
    miette::Report::from_err(e).wrap_err("cannot write standard output")
}
