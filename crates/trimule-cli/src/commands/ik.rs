//! `trimule ik`: poses to joints.

use std::path::PathBuf;
use std::process::ExitCode;

use miette::{Result, miette};
use trimule::Robot;
use trimule::formats::read_numeric_csv;
use trimule::robot::Joints;
use trimule::robot::trimule::PoseSlices;

use crate::global::Global;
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

pub(crate) fn run(global: &Global, args: &Args) -> Result<ExitCode> {
    let robot = robot(global)?;
    let input = read_input(args.input.as_deref())?;
    let rows = read_numeric_csv(input.bytes.as_slice(), ["x", "y", "z", "wx", "wy", "wz"])
        .map_err(|e| miette!("{}: {e}", input.name))?;
    // One column per coordinate for the batch inverse, which runs on every thread.
    let column = |c: usize| rows.iter().map(|r| r.values[c]).collect::<Vec<f64>>();
    let cols: Vec<Vec<f64>> = (0..6).map(column).collect();
    let poses = PoseSlices::from_columns(std::array::from_fn(|c| cols[c].as_slice()));
    let at = |k: usize, e: &trimule::robot::KinematicsError| {
        miette!("{}: line {}: {e}", input.name, rows[k].line)
    };
    let b = robot.inverse_batch_parallel(poses).map_err(|e| at(e.index, &e.source))?;
    let mut table = Table { columns: COLUMNS, rows: Vec::with_capacity(rows.len()) };
    for k in 0..rows.len() {
        let joints = Joints {
            q1: b.q1[k],
            q2: b.q2[k],
            q3: b.q3[k],
            theta4: b.theta4[k],
            theta5: b.theta5[k],
        };
        robot.check_stroke(&joints).map_err(|e| at(k, &e))?;
        table.rows.push(vec![
            b.q1[k],
            b.q2[k],
            b.q3[k],
            b.q4[k],
            b.theta1[k],
            b.theta2[k],
            b.theta4[k],
            b.theta5[k],
            b.eps[k],
            b.mu[k],
        ]);
    }
    write_stdout(&table.render(args.format))?;
    Ok(ExitCode::SUCCESS)
}
