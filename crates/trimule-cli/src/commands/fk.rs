//! `trimule fk`: joints to poses.

use std::path::PathBuf;
use std::process::ExitCode;

use miette::Result;
use trimule::Robot;
use trimule::robot::Joints;

use crate::global::Global;
use crate::io::{Format, robot};
use crate::tables::{Results, RowError, TableJob};

/// Forward kinematics: joint values to tool poses, by Newton's method.
///
/// Reads CSV with the header `q1,q2,q3,theta4,theta5` (mm and rad), or a NumPy `.npy` array
/// with those fields (or columns, in that order). Each row is solved from
/// the previous row's passive limb, as along a path; the first from the home configuration
/// (wrist centre at the centre of the task workspace). Writes `x,y,z` (tool tip, mm),
/// `wx,wy,wz` (tool axis, spindle to tip), `theta1,theta2,q4` (passive limb) and the Newton
/// `iterations`. The tolerance and iteration limit come from the robot configuration's
/// `[forward_kinematics]` table; a row with a leg outside its stroke, or that does not
/// converge, is an error naming its line, and standard output is then as it was (see
/// `trimule ik`).
///
/// Inverse kinematics gives back the same joints for `theta4` in (-pi, pi] and `theta5` in
/// [0, pi]; other wrist angles are the other branch's (see `trimule ik`).
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// Input CSV, or `-` for standard input (the default).
    #[arg(value_name = "FILE|-")]
    input: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    format: Format,
}

const COLUMNS: &[&str] = &["x", "y", "z", "wx", "wy", "wz", "theta1", "theta2", "q4", "iterations"];

pub(crate) fn run(global: &Global, args: &Args) -> Result<ExitCode> {
    let robot = robot(global)?;
    let job = TableJob {
        input: args.input.as_deref(),
        max_bytes: global.max_input_bytes(),
        columns: ["q1", "q2", "q3", "theta4", "theta5"],
        output: COLUMNS,
        format: args.format,
    };
    // Each row is seeded with the passive joints of the row before, across blocks too.
    let mut seed = robot.home();
    job.run(|joints, out: &mut Poses| {
        out.0.iter_mut().for_each(Vec::clear);
        for row in 0..joints.len() {
            let q = Joints::from_array(std::array::from_fn(|c| joints.values[c][row]));
            let fk = robot
                .forward_within_stroke(&q, &seed)
                .map_err(|e| RowError { row, message: e.to_string() })?;
            seed = fk.passive;
            let (r, w, p) = (fk.pose.tip(), fk.pose.axis(), fk.passive);
            #[allow(clippy::cast_precision_loss)]
            let iterations = fk.iterations as f64;
            let values = [r.x, r.y, r.z, w.x, w.y, w.z, p.theta1, p.theta2, p.q4, iterations];
            for (column, v) in out.0.iter_mut().zip(values) {
                column.push(v);
            }
        }
        Ok(())
    })?;
    Ok(ExitCode::SUCCESS)
}

/// A block's poses and passive joints, in the columns of [`COLUMNS`].
#[derive(Default)]
struct Poses([Vec<f64>; 10]);

impl Results for Poses {
    fn columns(&self) -> Vec<&[f64]> {
        self.0.iter().map(Vec::as_slice).collect()
    }
}
