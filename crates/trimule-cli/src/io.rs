//! Files, standard streams and the robot configuration: the command line's edge.

use std::fs;
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};

use miette::{IntoDiagnostic, Result, WrapErr, miette};
use trimule::formats::{ProgramSettings, write_joint_program, write_trajectory_csv};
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

/// Output formats of the table-producing commands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum Format {
    /// Comma-separated values with a header.
    Csv,
    /// A JSON array of objects.
    Json,
}

/// A table of named numeric columns, written as CSV or JSON.
pub(crate) struct Table {
    pub(crate) columns: &'static [&'static str],
    pub(crate) rows: Vec<Vec<f64>>,
}

impl Table {
    pub(crate) fn render(&self, format: Format) -> String {
        match format {
            Format::Csv => {
                let mut text = self.columns.join(",");
                text.push('\n');
                for row in &self.rows {
                    let fields: Vec<String> = row.iter().map(f64::to_string).collect();
                    text.push_str(&fields.join(","));
                    text.push('\n');
                }
                text
            }
            Format::Json => {
                let rows: Vec<serde_json::Map<String, serde_json::Value>> = self
                    .rows
                    .iter()
                    .map(|row| {
                        self.columns
                            .iter()
                            .zip(row)
                            .map(|(c, v)| ((*c).to_owned(), serde_json::json!(v)))
                            .collect()
                    })
                    .collect();
                let mut text =
                    serde_json::to_string_pretty(&rows).expect("finite numbers serialise");
                text.push('\n');
                text
            }
        }
    }
}
