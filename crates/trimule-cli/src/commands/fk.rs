//! `trimule fk`: joints to poses.

use std::path::PathBuf;
use std::process::ExitCode;

use miette::{Result, miette};
use trimule::Robot;
use trimule::robot::Joints;

use crate::global::Global;
use crate::io::{Format, Table, read_input, read_table, robot};

/// Forward kinematics: joint values to tool poses, by Newton's method.
///
/// Reads CSV with the header `q1,q2,q3,theta4,theta5` (mm and rad), or a NumPy `.npy` array
/// with those fields (or columns, in that order). Each row is solved from
/// the previous row's passive limb, as along a path; the first from the home configuration
/// (wrist centre at the centre of the task workspace). Writes `x,y,z` (tool tip, mm),
/// `wx,wy,wz` (tool axis, spindle to tip), `theta1,theta2,q4` (passive limb) and the Newton
/// `iterations`. The tolerance and iteration limit come from the robot configuration's
/// `[forward_kinematics]` table; a row with a leg outside its stroke, or that does not
/// converge, is an error naming its line, and nothing is written then.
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
    let input = read_input(args.input.as_deref(), global.max_input_bytes())?;
    let joints = read_table(&input, ["q1", "q2", "q3", "theta4", "theta5"])?;
    let mut out: [Vec<f64>; 10] = std::array::from_fn(|_| Vec::with_capacity(joints.len()));
    let mut seed = robot.home();
    for k in 0..joints.len() {
        let q = Joints::from_array(std::array::from_fn(|c| joints.values[c][k]));
        let fk = robot
            .forward_within_stroke(&q, &seed)
            .map_err(|e| miette!("{}: line {}: {e}", input.name, joints.lines[k]))?;
        seed = fk.passive;
        let (r, w, p) = (fk.pose.tip(), fk.pose.axis(), fk.passive);
        #[allow(clippy::cast_precision_loss)]
        let iterations = fk.iterations as f64;
        let row = [r.x, r.y, r.z, w.x, w.y, w.z, p.theta1, p.theta2, p.q4, iterations];
        for (column, v) in out.iter_mut().zip(row) {
            column.push(v);
        }
    }
    let values = out.iter().map(Vec::as_slice).collect();
    Table { columns: COLUMNS, values }.write_stdout(args.format)?;
    Ok(ExitCode::SUCCESS)
}
