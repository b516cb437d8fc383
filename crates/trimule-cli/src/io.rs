//! Files, standard streams and the robot configuration: the command line's edge.

use std::fs;
use std::io::{self, Read, Seek as _, Write};
use std::path::{Path, PathBuf};

use miette::{IntoDiagnostic, Result, WrapErr, miette};
use rayon::prelude::*;
use trimule::formats::{
    Body, BodyError, JointProgram, LinuxcncRoute, LinuxcncSettings, MotionBodies, PLAYBACK_PROGRAM,
    ProgramSettings, STREAM_FILE, write_linuxcnc_config, write_playback_files, written_by,
};
use trimule::robot::Joints;
use trimule::{Machine, Robot as _};

use crate::global::Global;
use crate::options;
use crate::outputs::{
    ClosedPipe, Named, Outputs, dir_of, is_stdout, refuse_clashes, resolve_links, stdout_result,
    write_error,
};
use crate::stderr::say;

/// An input named on the command line: a file, or `-` for standard input.
pub(crate) struct Input {
    pub(crate) name: String,
    pub(crate) bytes: Vec<u8>,
}

/// Reads a whole input: `None` or `-` is standard input. It stops at the first line that
/// cannot be text (one holding a NUL byte: `/dev/zero`, an image, a zip) and at `max_bytes`,
/// before the rest is read.
pub(crate) fn read_input(path: Option<&Path>, max_bytes: u64) -> Result<Input> {
    match path {
        None => read_stdin(max_bytes),
        Some(p) if p.as_os_str() == "-" => read_stdin(max_bytes),
        Some(p) => {
            let name = p.display().to_string();
            let file = fs::File::open(p)
                .into_diagnostic()
                .wrap_err_with(|| format!("cannot read {name}"))?;
            let size = file.metadata().ok().filter(fs::Metadata::is_file).map(|m| m.len());
            let bytes = read_text(file, size, max_bytes).map_err(|e| miette!("{name}: {e}"))?;
            Ok(Input { name, bytes })
        }
    }
}

fn read_stdin(max_bytes: u64) -> Result<Input> {
    let name = "<stdin>".to_owned();
    // Standard input redirected from a file has its length, which sizes the buffer once.
    let size = fs::metadata("/dev/stdin").ok().filter(fs::Metadata::is_file).map(|m| m.len());
    let bytes =
        read_text(io::stdin().lock(), size, max_bytes).map_err(|e| miette!("{name}: {e}"))?;
    Ok(Input { name, bytes })
}

/// Reads `reader` to its end in blocks, refusing a NUL byte (naming its line) and more than
/// `max_bytes`; `size`, the length the reader is expected to have, is reserved up front (up to
/// `max_bytes`), so that a large input is not copied again each time the buffer grows.
fn read_text(
    mut reader: impl Read,
    size: Option<u64>,
    max_bytes: u64,
) -> std::result::Result<Vec<u8>, String> {
    let reserve = usize::try_from(size.map_or(0, |s| s.min(max_bytes))).unwrap_or(0);
    // A hint the memory cannot hold (a large --max-input-mib) is no reason to fail before a
    // byte is read: the buffer then grows as the input does, each step checked.
    let mut bytes = Vec::new();
    if bytes.try_reserve_exact(reserve).is_err() {
        bytes = Vec::new();
    }
    let mut block = vec![0u8; 1 << 16];
    loop {
        let n = match reader.read(&mut block) {
            Ok(0) => return Ok(bytes),
            Ok(n) => n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(format!("cannot read: {e}")),
        };
        if let Some(k) = memchr::memchr(0, &block[..n]) {
            if bytes.is_empty() && looks_utf16(&block[..n]) {
                return Err(UTF16.to_owned());
            }
            bytes.extend_from_slice(&block[..k]);
            let line = bytes.iter().filter(|&&b| b == b'\n').count() + 1;
            return Err(format!(
                "line {line}: a NUL byte (offset {}): not a text file",
                bytes.len()
            ));
        }
        if (bytes.len() + n) as u64 > max_bytes {
            return Err(format!("larger than {} MiB (--max-input-mib)", max_bytes >> 20));
        }
        bytes.try_reserve(n).map_err(|_| {
            format!("cannot hold more than {} MiB of it in memory", bytes.len() >> 20)
        })?;
        bytes.extend_from_slice(&block[..n]);
    }
}

/// What a UTF-16 file is told: what it is and how to convert it.
pub(crate) const UTF16: &str = "a UTF-16 text file: trimule reads UTF-8 (or Latin-1) text; convert it first, for example iconv -f UTF-16 -t UTF-8 FILE > FILE-utf8";

/// Whether `start`, the first bytes of an input that holds a NUL byte, is UTF-16 text: a
/// byte-order mark, or ASCII characters each with a zero byte before or after it.
pub(crate) fn looks_utf16(start: &[u8]) -> bool {
    let pairs = &start[..start.len().min(64) & !1];
    let ascii = |zero: usize| {
        pairs.len() >= 4 && pairs.chunks_exact(2).all(|p| p[zero] == 0 && p[1 - zero] != 0)
    };
    start.starts_with(b"\xff\xfe") || start.starts_with(b"\xfe\xff") || ascii(0) || ascii(1)
}

/// The machine: `--robot FILE` (of the kind it names), or the paper's robot.
pub(crate) fn machine(global: &Global) -> Result<Machine> {
    match &global.robot {
        None => Ok(Machine::default()),
        Some(path) => {
            let text = fs::read_to_string(path).into_diagnostic().wrap_err_with(|| {
                format!("cannot read the robot configuration {}", path.display())
            })?;
            Machine::from_toml_str(&text).map_err(|e| miette!("{}: {e}", path.display()))
        }
    }
}

/// A JSON summary as printed: pretty, with a final newline.
pub(crate) fn json_text(value: &impl serde::Serialize) -> Result<String> {
    let mut text = serde_json::to_string_pretty(value).into_diagnostic()?;
    text.push('\n');
    Ok(text)
}

/// Writes a command's whole output to standard output at once, so that a failure part way
/// leaves nothing behind that looks like a result. A closed pipe (`trimule ik | head`) comes
/// back as [`ClosedPipe`], which `main` ends on quietly.
pub(crate) fn write_stdout(text: impl AsRef<[u8]>) -> Result<()> {
    let mut out = io::stdout().lock();
    stdout_result(out.write_all(text.as_ref()).and_then(|()| out.flush()))
}

/// Says on standard error that `path` was written (not for `-`, standard output itself).
pub(crate) fn wrote(path: &Path) {
    if path.as_os_str() != "-" {
        say!("wrote {}", path.display());
    }
}

/// Where `plan` and `paper` write the joint motion.
#[derive(Debug, Clone, clap::Args)]
pub(crate) struct MotionArgs {
    /// Write the joint NC program here (`-` for standard output): RS274/NGC as LinuxCNC runs it, G93 inverse-time
    /// blocks of U V W (legs, mm) and C A (wrist, degrees, C unwrapped), F = 60 / block seconds.
    #[arg(long, value_name = "FILE")]
    pub(crate) program: Option<PathBuf>,
    /// Merge consecutive samples into one block of --program while every sample between lies
    /// within this of the block's time-linear interpolation: mm for the legs, degrees for the
    /// wrist, from 0 (one block per sample) to 1.
    #[arg(long, default_value_t = 0.001, value_name = "MM_OR_DEG")]
    pub(crate) program_tolerance: f64,
    /// Write the joint trajectory here as CSV (`-` for standard output): t,q1,q2,q3,theta4,theta5
    /// (s, mm, rad).
    #[arg(long, value_name = "FILE")]
    pub(crate) trajectory: Option<PathBuf>,
    /// Write a LinuxCNC 2.9 configuration for the motion into this directory: trimule.ini,
    /// trimule.hal, trimule.tbl and trimule-state (the HAL file's component of the program's
    /// state, which stops a playback), with homing that puts the joints where the motion starts; by
    /// the playback route also trimule.ngc (open it and Run), its M100 and M101 and
    /// trimule.stream (the motion at the servo period: plan with --period 0.001).
    #[arg(long, value_name = "DIR")]
    pub(crate) linuxcnc: Option<PathBuf>,
    /// How the --linuxcnc configuration runs the motion: `playback` plays the planned samples
    /// one per servo period through streamer.0 (every joint within its limits, in the
    /// planned time); `planner` runs --program through LinuxCNC's planner with its
    /// accelerations many times the joints' (its blends command up to several times the
    /// joints' accelerations for milliseconds at junctions).
    #[arg(long, value_enum, default_value_t = Route::Playback, value_name = "ROUTE")]
    pub(crate) linuxcnc_route: Route,
}

/// `--linuxcnc-route`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum Route {
    /// [`LinuxcncRoute::Playback`].
    Playback,
    /// [`LinuxcncRoute::PlannerScaled`].
    Planner,
}

impl MotionArgs {
    /// Checks, before any input is read, that a motion sampled every `period` seconds can run
    /// by the --linuxcnc route (--program-tolerance is checked by
    /// [`MotionArgs::program_settings`]).
    pub(crate) fn validate(&self, period: f64) -> Result<()> {
        if self.linuxcnc.is_some() {
            self.linuxcnc_settings(period, Vec::new()).check_period(period).map_err(|e| {
                miette!("--linuxcnc: {e} (--period 0.001, or --linuxcnc-route planner)")
            })?;
        }
        Ok(())
    }

    /// The --linuxcnc configuration's settings for blocks of at least `period` seconds, its
    /// INI's head `header`.
    fn linuxcnc_settings(&self, period: f64, header: Vec<String>) -> LinuxcncSettings {
        let route = match self.linuxcnc_route {
            Route::Playback => LinuxcncRoute::Playback,
            Route::Planner => LinuxcncRoute::PlannerScaled,
        };
        LinuxcncSettings { route, shortest_block: period, header, ..LinuxcncSettings::default() }
    }

    /// Whether --linuxcnc asks for the playback's stream.
    fn streams(&self) -> bool {
        self.linuxcnc.is_some() && self.linuxcnc_route == Route::Playback
    }

    /// How the joint program is written: merged within --program-tolerance
    /// ([`trimule::cam::program_settings`]), checked before any input is read.
    pub(crate) fn program_settings(&self) -> Result<ProgramSettings> {
        trimule::cam::program_settings(self.program_tolerance).map_err(|e| options::report(&e))
    }

    /// What [`MotionWriter`] writes, in order: the program, the trajectory, the LinuxCNC
    /// configuration's directory.
    pub(crate) fn written(&self) -> impl Iterator<Item = &PathBuf> {
        self.program.iter().chain(&self.trajectory).chain(&self.linuxcnc)
    }

    /// Whether the program or the trajectory goes to standard output (`-`, `/dev/stdout`): the
    /// summary then goes to standard error.
    pub(crate) fn to_stdout(&self) -> bool {
        self.program.iter().chain(&self.trajectory).any(|p| is_stdout(p))
    }

    /// Refuses, before any work, an output that names one of `inputs` or the file of another
    /// output (the LinuxCNC configuration's files too, the playback's with them, and the
    /// command's `others`): [`refuse_clashes`].
    pub(crate) fn refuse_clashes(&self, inputs: &[Named<'_>], others: &[Named<'_>]) -> Result<()> {
        let playback: &[&str] = if self.streams() { &PLAYBACK_FILES } else { &[] };
        let files: Vec<(String, PathBuf)> = self
            .linuxcnc
            .iter()
            .flat_map(|dir| {
                LINUXCNC_FILES
                    .iter()
                    .chain(playback)
                    .map(|f| (format!("--linuxcnc {}:", dir.display()), dir.join(f)))
            })
            .collect();
        let mut outputs: Vec<Named<'_>> = Vec::new();
        outputs.extend(self.program.as_deref().map(|p| ("--program", p)));
        outputs.extend(self.trajectory.as_deref().map(|p| ("--trajectory", p)));
        outputs.extend(files.iter().map(|(what, path)| (what.as_str(), path.as_path())));
        outputs.extend_from_slice(others);
        refuse_clashes(inputs, &outputs, None)
    }
}

/// The files `--linuxcnc DIR` writes into its directory.
const LINUXCNC_FILES: [&str; 4] = ["trimule.ini", "trimule.hal", "trimule.tbl", "trimule-state"];

/// The files the playback route writes there too.
const PLAYBACK_FILES: [&str; 4] = [PLAYBACK_PROGRAM, "M100", "M101", STREAM_FILE];

/// A joint motion written where asked as it comes, piece by piece, to unnamed temporary files
/// beside the targets ([`MotionBodies`]: the trajectory as CSV, the joint NC program's
/// blocks). Nothing reaches a target before [`MotionWriter::stage`] copies them into files
/// staged with [`Outputs`] for its commit (copying the generated 20,000-GOTO program's 332 MB
/// trajectory and 89 MB program takes about 0.2 s, against its 30 s of planning); dropped
/// before, or killed, the writer leaves no file behind.
pub(crate) struct MotionWriter<'a> {
    args: &'a MotionArgs,
    machine: &'a Machine,
    settings: &'a ProgramSettings,
    bodies: MotionBodies<'a, io::BufWriter<fs::File>>,
}

impl<'a> MotionWriter<'a> {
    /// Opens the temporary files `args` asks for: unnamed, beside their targets, so that a
    /// run killed while it plans leaves nothing behind.
    pub(crate) fn new(
        args: &'a MotionArgs,
        machine: &'a Machine,
        settings: &'a ProgramSettings,
    ) -> Result<Self> {
        let trajectory = args.trajectory.as_deref().map(body_file).transpose()?;
        let program = args.program.as_deref().map(body_file).transpose()?;
        let mut bodies =
            MotionBodies::new(JointProgram::new(machine.machine(), settings), trajectory, program)
                .map_err(|e| body_error(args, e))?;
        if let Some(dir) = args.linuxcnc.as_deref().filter(|_| args.streams()) {
            // Beside the directory, which is created at the end.
            bodies = bodies.with_stream(body_file(dir)?);
        }
        Ok(Self { args, machine, settings, bodies })
    }

    /// Writes the samples of a piece of the motion after its first `carried`, and the
    /// program's `blocks` of them (merged here when not given): [`MotionBodies::write`].
    pub(crate) fn write(
        &mut self,
        samples: &[(f64, Joints)],
        carried: usize,
        blocks: Option<&[(usize, usize)]>,
    ) -> Result<()> {
        self.bodies.write(samples, carried, blocks).map_err(|e| body_error(self.args, e))
    }

    /// Stages what was written: the trajectory, the joint NC program with its `header`
    /// ([`trimule::cam::PlanSummary::program_header`]), and a LinuxCNC configuration headed
    /// by `about`, homed at the first sample, for blocks of at least `period` seconds (its
    /// directory is created now, its files staged with the others).
    pub(crate) fn stage(
        mut self,
        outputs: &mut Outputs,
        about: &[String],
        header: &[String],
        period: f64,
    ) -> Result<()> {
        let start = self.bodies.start();
        let stream = self.bodies.take_stream();
        let (trajectory, program) = self.bodies.finish();
        if let (Some(out), Some(path)) = (trajectory, &self.args.trajectory) {
            let mut body = rewound(out, path)?;
            outputs
                .stage_with(path, |file| io::copy(&mut body, file).map_err(write_error(path)))?;
        }
        let writer = JointProgram::new(self.machine.machine(), self.settings);
        if let (Some(out), Some(path)) = (program, &self.args.program) {
            let mut body = rewound(out, path)?;
            outputs.stage_with(path, |file| {
                writer
                    .write_file(&mut io::BufWriter::new(file), header, &mut body)
                    .map_err(write_error(path))
            })?;
        }
        if let Some(dir) = &self.args.linuxcnc {
            let Some(start) = start else {
                return Err(miette!("no motion to write a LinuxCNC configuration for"));
            };
            let settings = self.args.linuxcnc_settings(period, written_by(about));
            let files = write_linuxcnc_config(self.machine, &start, &settings);
            outputs.create_dir_all(dir)?;
            let [ini, hal, tbl, state] = LINUXCNC_FILES;
            outputs.stage(&dir.join(ini), files.ini.as_bytes())?;
            outputs.stage(&dir.join(hal), files.hal.as_bytes())?;
            outputs.stage(&dir.join(tbl), files.tool_table.as_bytes())?;
            outputs.stage_executable(&dir.join(state), files.state_component.as_bytes())?;
            if let Some(out) = stream {
                let playback = write_playback_files(self.machine, &start, &written_by(about));
                outputs.stage(&dir.join(PLAYBACK_PROGRAM), playback.program.as_bytes())?;
                for (name, script) in &playback.m_codes {
                    outputs.stage_executable(&dir.join(name), script.as_bytes())?;
                }
                let path = dir.join(STREAM_FILE);
                let mut body = rewound(out, &path)?;
                outputs.stage_with(&path, |file| {
                    io::copy(&mut body, file).map_err(write_error(&path))
                })?;
            }
        }
        Ok(())
    }
}

/// A failed write of a body, as a report that names the file it is for.
fn body_error(args: &MotionArgs, e: BodyError) -> miette::Report {
    let path = match e.body {
        Body::Trajectory => args.trajectory.clone(),
        Body::Program => args.program.clone(),
        Body::Stream => args.linuxcnc.as_ref().map(|d| d.join(STREAM_FILE)),
    };
    write_error(path.as_deref().unwrap_or(Path::new("")))(e.source)
}

/// An unnamed temporary file beside the file `path` names (the file a symbolic link points
/// to), for a body written as it comes: the system removes it whenever the run ends. An
/// output that is no regular file (`-`, a device, a FIFO) has its body in the system's
/// temporary directory.
fn body_file(path: &Path) -> Result<io::BufWriter<fs::File>> {
    let special = path.as_os_str() == "-" || fs::metadata(path).is_ok_and(|m| !m.is_file());
    let file = if special {
        tempfile::tempfile()
    } else {
        let target = resolve_links(path).unwrap_or_else(|_| path.to_path_buf());
        tempfile::tempfile_in(dir_of(&target))
    };
    Ok(io::BufWriter::new(file.map_err(write_error(path))?))
}

/// A body written to its end and flushed, read again from its start.
fn rewound(out: io::BufWriter<fs::File>, path: &Path) -> Result<fs::File> {
    let fail = write_error(path);
    let mut body = out.into_inner().map_err(|e| fail(e.into_error()))?;
    body.seek(io::SeekFrom::Start(0)).map_err(fail)?;
    Ok(body)
}

/// Whether an error is a closed pipe on standard output (`trimule ... | head`): a normal end.
pub(crate) fn is_broken_pipe(report: &miette::Report) -> bool {
    report.downcast_ref::<ClosedPipe>().is_some()
}

/// A count with thousands separators: `999,990`.
pub(crate) fn thousands(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::with_capacity(digits.len() + digits.len() / 3);
    for (k, c) in digits.chars().enumerate() {
        if k > 0 && (digits.len() - k).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// Output formats of the table-producing commands (`ik`, `fk`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum Format {
    /// Comma-separated values with a header.
    Csv,
    /// A JSON array of objects.
    Json,
    /// NumPy `.npy`: a one-dimensional structured array with one `float64` field per column,
    /// named as the CSV header names them (`numpy.load(f)["q1"]`).
    Npy,
}

/// Appends rows `rows` of `columns` (named `names`) as serde_json's pretty printer writes the
/// elements of an array of objects, the row numbered `first_row` of the whole table at
/// `rows.start`: the table's first row opens with `"\n  {"`, every other with `",\n  {"`.
/// Between `[` and [`json_end`], the rows of every piece are the text of the whole table.
pub(crate) fn push_json_rows(
    buf: &mut Vec<u8>,
    names: &[&str],
    columns: &[&[f64]],
    rows: std::ops::Range<usize>,
    first_row: usize,
) {
    for r in rows {
        buf.extend_from_slice(if r + first_row == 0 { b"\n  {\n" } else { b",\n  {\n" });
        for (i, (name, column)) in names.iter().zip(columns).enumerate() {
            if i > 0 {
                buf.extend_from_slice(b",\n");
            }
            buf.extend_from_slice(b"    ");
            // Writing to a vector does not fail.
            let _ = serde_json::to_writer(&mut *buf, name);
            buf.extend_from_slice(b": ");
            let _ = serde_json::to_writer(&mut *buf, &column[r]);
        }
        buf.extend_from_slice(b"\n  }");
    }
}

/// What closes a JSON table of `rows` rows opened with `[`.
pub(crate) fn json_end(rows: usize) -> &'static [u8] {
    if rows == 0 { b"]\n" } else { b"\n]\n" }
}

/// Fills `pieces` side by side, piece `i` with `fill` of the rows from `rows.start + i
/// per_piece`, at most `per_piece` of them and none from `rows.end` on. Each piece is filled
/// through a vector of its thread's own: the pieces' headers share cache lines, and a length
/// written on every push from two cores made each push a cache miss (1.4x the CPU of `ik`'s
/// CSV output, by how it compiled).
pub(crate) fn fill_pieces(
    pieces: &mut [Vec<u8>],
    rows: std::ops::Range<usize>,
    per_piece: usize,
    fill: &(impl Fn(&mut Vec<u8>, std::ops::Range<usize>) + Sync),
) {
    pieces.par_iter_mut().enumerate().for_each(|(i, piece)| {
        let mut own = std::mem::take(piece);
        own.clear();
        let a = (rows.start + i * per_piece).min(rows.end);
        let b = (a + per_piece).min(rows.end);
        fill(&mut own, a..b);
        *piece = own;
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thousands_separators() {
        assert_eq!(thousands(0), "0");
        assert_eq!(thousands(999), "999");
        assert_eq!(thousands(999_990), "999,990");
        assert_eq!(thousands(1_234_567), "1,234,567");
    }

    #[test]
    fn text_stops_at_the_first_nul_and_at_the_cap() {
        let e = read_text(&b"GOTO/1,2,3\nGOTO/\0\0\0"[..], None, 1 << 20).unwrap_err();
        assert_eq!(e, "line 2: a NUL byte (offset 16): not a text file");
        let e = read_text(std::io::repeat(b'x'), None, 1 << 20).unwrap_err();
        assert!(e.contains("larger than 1 MiB"), "{e}");
        // A size that understates the stream is no cap: the cap is.
        let e = read_text(std::io::repeat(b'x'), Some(10), 1 << 20).unwrap_err();
        assert!(e.contains("larger than 1 MiB"), "{e}");
        assert_eq!(read_text(&b"a\nb\n"[..], None, 4).unwrap(), b"a\nb\n");
        // UTF-16 is said to be, with how to convert it.
        let utf16: Vec<u8> = "GOTO/1,2,3\n".encode_utf16().flat_map(u16::to_le_bytes).collect();
        assert_eq!(read_text(&utf16[..], None, 1 << 20).unwrap_err(), UTF16);
        let bom = [&b"\xfe\xff"[..], &[0u8, b'x', 0, b','][..]].concat();
        assert_eq!(read_text(&bom[..], None, 1 << 20).unwrap_err(), UTF16);
        assert!(!looks_utf16(b"GOTO/\0\0\0"));
        // Binary is binary, a NumPy file too (only `ik` and `fk` read those, as tables).
        let npy = b"\x93NUMPY\x01\x00v\x00{'descr'";
        assert!(read_text(&npy[..], None, 1 << 20).unwrap_err().contains("a NUL byte"));
    }

    /// A motion written in pieces reaches its files only when staged and committed: dropped
    /// before, it leaves the files already there as they were and nothing beside them;
    /// committed, the files are what the whole motion written at once gives.
    #[test]
    fn a_motion_written_in_pieces_reaches_its_files_only_at_the_commit() {
        use trimule::formats::write_trajectory_csv;
        let dir = tempfile::tempdir().unwrap();
        let args = MotionArgs {
            program: Some(dir.path().join("p.ngc")),
            program_tolerance: 0.001,
            trajectory: Some(dir.path().join("t.csv")),
            linuxcnc: None,
            linuxcnc_route: Route::Playback,
        };
        let j = |k: u32| {
            Joints([
                700.0 + 0.01 * f64::from(k * k),
                690.0,
                690.0 + 0.5 * f64::from(k),
                0.001 * f64::from(k),
                -0.1,
            ])
        };
        let samples: Vec<(f64, Joints)> = (0..40).map(|k| (0.01 * f64::from(k), j(k))).collect();
        let (machine, settings) = (Machine::default(), ProgramSettings::default());
        let write = |writer: &mut MotionWriter<'_>| {
            // Pieces that share their joining sample, as a streamed plan hands them on.
            for (first, end) in [(0, 13), (12, 30), (29, 40)] {
                writer.write(&samples[first..end], usize::from(first > 0), None).unwrap();
            }
        };
        for path in args.written() {
            fs::write(path, "old").unwrap();
        }
        let mut writer = MotionWriter::new(&args, &machine, &settings).unwrap();
        write(&mut writer);
        drop(writer);
        for path in args.written() {
            assert_eq!(fs::read_to_string(path).unwrap(), "old");
        }
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 2, "nothing left beside them");
        let mut writer = MotionWriter::new(&args, &machine, &settings).unwrap();
        write(&mut writer);
        let mut outputs = Outputs::default();
        let about = ["a test".to_owned()];
        let program = JointProgram::new(machine.machine(), &settings);
        let header = program.header(&about, Some("0.001"), &machine.config().to_toml_string());
        writer.stage(&mut outputs, &about, &header, 0.01).unwrap();
        outputs.commit().unwrap();
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 2);
        let trajectory = fs::read_to_string(dir.path().join("t.csv")).unwrap();
        assert_eq!(trajectory, write_trajectory_csv(machine.machine(), &samples));
        let program = fs::read_to_string(dir.path().join("p.ngc")).unwrap();
        assert!(program.starts_with("%\n(trimule ") && program.ends_with("G94\nM30\n%\n"));
        assert!(program.contains("samples merged within 0.001 mm or degrees)"), "{program}");
        // Merged piece by piece (a block ends where two pieces join), the program still ends
        // where the motion does, when it does.
        let writer = JointProgram::new(machine.machine(), &settings);
        let ends = writer.parse(&program).unwrap();
        let whole = writer.parse(&writer.write(&samples, &[])).unwrap();
        assert_eq!(ends.last().map(|e| e.1), whole.last().map(|e| e.1));
        assert!((ends.last().unwrap().0 - 0.39).abs() < 1e-6);
    }

    /// The size reserves the buffer, and a wrong one changes nothing that is read.
    #[test]
    fn a_size_hint_sizes_the_buffer_only() {
        let text: Vec<u8> = (0..200_000u32).flat_map(|k| format!("{k},1\n").into_bytes()).collect();
        for size in [None, Some(0), Some(10), Some(text.len() as u64), Some(1 << 40)] {
            let read = read_text(&text[..], size, 1 << 30).unwrap();
            assert_eq!(read, text, "{size:?}");
        }
        let exact = read_text(&text[..], Some(text.len() as u64), 1 << 30).unwrap();
        assert_eq!(exact.capacity(), text.len());
        // A hint no memory holds (a sparse file of exabytes under a cap lifted as far as it
        // goes) is not reserved: the input is read as it comes, not aborted on.
        let huge = read_text(&text[..], Some(1 << 62), u64::MAX).unwrap();
        assert_eq!(huge, text);
        assert!(huge.capacity() < 1 << 40);
    }
}

#[cfg(test)]
mod json_tests {
    use super::*;

    /// The rows written in pieces, block by block, are what serde_json writes of the whole.
    #[test]
    fn json_rows_in_pieces_are_the_pretty_printed_table() {
        let names = ["q1", "theta4"];
        let (a, b) = ([1.0, -0.0, 2.5e-300, 700.25], [4.0, 1e300, 0.1, -3.0]);
        let columns: [&[f64]; 2] = [&a, &b];
        let rows: Vec<serde_json::Value> =
            (0..4).map(|k| serde_json::json!({"q1": a[k], "theta4": b[k]})).collect();
        let whole = serde_json::to_string_pretty(&rows).unwrap() + "\n";
        let mut text = b"[".to_vec();
        push_json_rows(&mut text, &names, &columns, 0..1, 0);
        push_json_rows(&mut text, &names, &columns, 1..3, 0);
        // A block of its own, counted from 0, after the 3 rows before it.
        let last: [&[f64]; 2] = [&a[3..], &b[3..]];
        push_json_rows(&mut text, &names, &last, 0..1, 3);
        text.extend_from_slice(json_end(4));
        assert_eq!(String::from_utf8(text).unwrap(), whole);
        let mut empty = b"[".to_vec();
        empty.extend_from_slice(json_end(0));
        assert_eq!(
            empty,
            (serde_json::to_string_pretty(&Vec::<u8>::new()).unwrap() + "\n").as_bytes()
        );
    }
}
