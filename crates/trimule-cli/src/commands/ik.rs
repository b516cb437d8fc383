//! `trimule ik`: poses to joints.

use std::path::PathBuf;
use std::process::ExitCode;

use miette::{Result, miette};
use nalgebra::Vector3;
use trimule::{Pose, Robot, read_numeric_csv};

use crate::Cli;
use crate::io::{Format, Table, read_input, robot, write_stdout};

/// Inverse kinematics: tool poses to joint values (Eqs. 4-15).
///
/// Reads CSV with the header `x,y,z,wx,wy,wz`: the tool tip (mm) and the tool axis from
/// spindle to tip, in the robot frame {R0}; the axis is normalised. Writes one row per pose:
/// `q1,q2,q3` (legs, mm), `q4` (passive limb, mm), `theta1,theta2` (passive limb, rad),
/// `theta4` (C), `theta5` (A), `eps` (angle to the singular axis, rad) and
/// `mu = d_w/|r_Q|`.
///
/// A pose on the singular axis, out of reach or with a leg beyond its stroke is an error that
/// names its line; nothing is written then.
#[derive(Debug, clap::Args)]
#[command(after_help = "Example:\n  printf 'x,y,z,wx,wy,wz\\n0,10,1350,0,0,1\\n' | trimule ik")]
pub(crate) struct Args {
    /// Input CSV, or `-` for standard input (the default).
    #[arg(value_name = "FILE|-")]
    input: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    format: Format,
}

pub(crate) const COLUMNS: &[&str] =
    &["q1", "q2", "q3", "q4", "theta1", "theta2", "theta4", "theta5", "eps", "mu"];

pub(crate) fn run(cli: &Cli, args: &Args) -> Result<ExitCode> {
    let robot = robot(cli)?;
    let input = read_input(args.input.as_deref())?;
    let rows = read_numeric_csv(input.bytes.as_slice(), ["x", "y", "z", "wx", "wy", "wz"])
        .map_err(|e| miette!("{}: {e}", input.name))?;
    let mut table = Table { columns: COLUMNS, rows: Vec::with_capacity(rows.len()) };
    for row in rows {
        let [x, y, z, wx, wy, wz] = row.values;
        let at = |e: trimule::KinematicsError| miette!("{}: line {}: {e}", input.name, row.line);
        let pose = Pose::try_new(Vector3::new(x, y, z), Vector3::new(wx, wy, wz)).map_err(at)?;
        let s = robot.inverse_within_stroke(&pose).map_err(at)?;
        let j = s.joints;
        let p = s.passive;
        table.rows.push(vec![
            j.q1, j.q2, j.q3, p.q4, p.theta1, p.theta2, j.theta4, j.theta5, s.eps, s.mu,
        ]);
    }
    write_stdout(&table.render(args.format))?;
    Ok(ExitCode::SUCCESS)
}
