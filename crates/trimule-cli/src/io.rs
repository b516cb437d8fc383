//! Files, standard streams and the robot configuration: the command line's edge.

use std::fs;
use std::io::{self, IsTerminal as _, Read, Write};
use std::path::{Path, PathBuf};

use miette::{IntoDiagnostic, Result, WrapErr, miette};
use rayon::prelude::*;
use trimule::formats::{
    Columns, ProgramSettings, npy_header, push_csv_header, push_csv_rows, push_npy_rows,
    read_columns, read_npy, write_joint_program, write_trajectory_csv,
};
use trimule::robot::Joints;
use trimule::{RobotConfig, TriMule};

use crate::global::Global;

/// An input named on the command line: a file, or `-` for standard input.
pub(crate) struct Input {
    pub(crate) name: String,
    pub(crate) bytes: Vec<u8>,
}

/// Reads a whole input: `None` or `-` is standard input.
pub(crate) fn read_input(path: Option<&Path>) -> Result<Input> {
    match path {
        None => read_stdin(),
        Some(p) if p.as_os_str() == "-" => read_stdin(),
        Some(p) => {
            let bytes = fs::read(p)
                .into_diagnostic()
                .wrap_err_with(|| format!("cannot read {}", p.display()))?;
            Ok(Input { name: p.display().to_string(), bytes })
        }
    }
}

fn read_stdin() -> Result<Input> {
    let mut bytes = Vec::new();
    io::stdin().read_to_end(&mut bytes).into_diagnostic().wrap_err("cannot read standard input")?;
    Ok(Input { name: "<stdin>".into(), bytes })
}

/// The robot configuration: `--robot FILE`, or the paper's TriMule.
pub(crate) fn robot_config(global: &Global) -> Result<RobotConfig> {
    match &global.robot {
        None => Ok(RobotConfig::default()),
        Some(path) => {
            let text = fs::read_to_string(path).into_diagnostic().wrap_err_with(|| {
                format!("cannot read the robot configuration {}", path.display())
            })?;
            RobotConfig::from_toml_str(&text).map_err(|e| miette!("{}: {e}", path.display()))
        }
    }
}

/// The robot: `--robot FILE`, or the paper's TriMule.
pub(crate) fn robot(global: &Global) -> Result<TriMule> {
    Ok(TriMule::from_config(&robot_config(global)?))
}

/// Writes a command's whole output to standard output at once, so that a failure part way
/// leaves nothing behind that looks like a result.
pub(crate) fn write_stdout(text: &str) -> Result<()> {
    let mut out = io::stdout().lock();
    out.write_all(text.as_bytes()).and_then(|()| out.flush()).into_diagnostic()
}

/// Writes a file, naming it in any error.
pub(crate) fn write_file(path: &PathBuf, text: &str) -> Result<()> {
    fs::write(path, text)
        .into_diagnostic()
        .wrap_err_with(|| format!("cannot write {}", path.display()))
}

/// Writes a joint motion where asked: the trajectory as CSV and the joint NC program, whose
/// header comments carry `about` (what the program is), how to read its address words, and the
/// robot configuration.
pub(crate) fn write_motion(
    trajectory: Option<&PathBuf>,
    program: Option<&PathBuf>,
    samples: &[(f64, Joints)],
    about: Vec<String>,
    config: &RobotConfig,
) -> Result<()> {
    if let Some(path) = trajectory {
        write_file(path, &write_trajectory_csv(samples))?;
    }
    if let Some(path) = program {
        let mut about = about.into_iter();
        let title = about.next().unwrap_or_default();
        let mut header = vec![format!("trimule {}: {title}", env!("CARGO_PKG_VERSION"))];
        header.extend(about);
        header.push("U V W: legs q1 q2 q3 in mm; C: theta4, A: theta5 in degrees".to_owned());
        header.push("robot configuration:".to_owned());
        header.extend(
            config.to_toml_string().lines().filter(|l| !l.is_empty()).map(|l| format!("  {l}")),
        );
        let joints: Vec<Joints> = samples.iter().map(|(_, j)| *j).collect();
        write_file(
            path,
            &write_joint_program(
                &joints,
                &ProgramSettings { header, ..ProgramSettings::default() },
            ),
        )?;
    }
    Ok(())
}

/// Whether an error is a closed pipe on standard output (`trimule ... | head`): a normal end.
pub(crate) fn is_broken_pipe(report: &miette::Report) -> bool {
    report.chain().any(|e| {
        e.downcast_ref::<io::Error>().is_some_and(|e| e.kind() == io::ErrorKind::BrokenPipe)
    })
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

/// A table of named numeric columns, written as CSV, JSON or `.npy`.
pub(crate) struct Table<'a> {
    pub(crate) columns: &'static [&'static str],
    /// One slice per column, all of one length.
    pub(crate) values: Vec<&'a [f64]>,
}

/// Rows formatted per piece of work: large enough to amortise the hand-over between threads,
/// small enough that a batch of them stays in the cache.
const ROWS_PER_PIECE: usize = 16_384;

impl Table<'_> {
    fn rows(&self) -> usize {
        self.values.first().map_or(0, |c| c.len())
    }

    /// Writes the table to standard output. CSV and `.npy` are formatted in pieces on every
    /// thread and written in order as each batch is done, so the whole text is never held;
    /// `.npy` is refused on a terminal.
    pub(crate) fn write_stdout(&self, format: Format) -> Result<()> {
        let stdout = io::stdout();
        if format == Format::Npy && stdout.is_terminal() {
            return Err(miette!(
                "--format npy writes binary data: redirect it to a file (> joints.npy)"
            ));
        }
        let mut out = stdout.lock();
        match format {
            Format::Json => out.write_all(self.json().as_bytes()).into_diagnostic()?,
            Format::Csv => {
                let mut header = Vec::new();
                push_csv_header(&mut header, self.columns);
                out.write_all(&header).into_diagnostic()?;
                self.write_pieces(&mut out, |buf, rows| push_csv_rows(buf, &self.values, rows))?;
            }
            Format::Npy => {
                out.write_all(&npy_header(self.columns, self.rows())).into_diagnostic()?;
                self.write_pieces(&mut out, |buf, rows| push_npy_rows(buf, &self.values, rows))?;
            }
        }
        out.flush().into_diagnostic()
    }

    /// Formats the rows piece by piece, a batch of pieces side by side, and writes each
    /// batch in order; the buffers are reused from batch to batch.
    fn write_pieces(
        &self,
        out: &mut impl Write,
        fill: impl Fn(&mut Vec<u8>, std::ops::Range<usize>) + Sync,
    ) -> Result<()> {
        let rows = self.rows();
        let batch = rayon::current_num_threads().max(1) * 2;
        let mut buffers: Vec<Vec<u8>> = vec![Vec::new(); batch];
        let mut start = 0;
        while start < rows {
            buffers.par_iter_mut().enumerate().for_each(|(i, buf)| {
                buf.clear();
                let a = (start + i * ROWS_PER_PIECE).min(rows);
                let b = (a + ROWS_PER_PIECE).min(rows);
                fill(buf, a..b);
            });
            for buf in &buffers {
                out.write_all(buf).into_diagnostic()?;
            }
            start += batch * ROWS_PER_PIECE;
        }
        Ok(())
    }

    fn json(&self) -> String {
        let rows: Vec<serde_json::Map<String, serde_json::Value>> = (0..self.rows())
            .map(|k| {
                self.columns
                    .iter()
                    .zip(&self.values)
                    .map(|(c, v)| ((*c).to_owned(), serde_json::json!(v[k])))
                    .collect()
            })
            .collect();
        let mut text = serde_json::to_string_pretty(&rows).expect("finite numbers serialise");
        text.push('\n');
        text
    }
}

/// Reads a numeric table: `.npy` when the bytes start with NumPy's magic string, else CSV with
/// the header `columns`. Errors name the input and the line (the row, for `.npy`).
pub(crate) fn read_table<const N: usize>(input: &Input, columns: [&str; N]) -> Result<Columns<N>> {
    let table = if input.bytes.starts_with(b"\x93NUMPY") {
        read_npy(&input.bytes, columns)
    } else {
        read_columns(&input.bytes, columns)
    };
    table.map_err(|e| miette!("{}: {e}", input.name))
}
