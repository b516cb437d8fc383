//! `trimule ik`: poses to joints.

use std::path::PathBuf;
use std::process::ExitCode;

use miette::Result;
use nalgebra::Vector3;
use trimule::Robot;
use trimule::math::normalise;
use trimule::robot::Joints;
use trimule::robot::trimule::{InverseBatch, PoseSlices};

use crate::global::Global;
use crate::io::{Format, robot};
use crate::tables::{Results, RowError, TableJob};

/// Inverse kinematics: tool poses to joint values (Eqs. 4-15).
///
/// Reads CSV with the header `x,y,z,wx,wy,wz`: the tool tip (mm) and the tool axis from
/// spindle to tip, in the robot frame {R0}; the axis is normalised, whatever its magnitude.
/// A NumPy `.npy` input is recognised by its first bytes: a structured array with those
/// fields, or an `N x 6` `float64` array in that column order. Writes one row per pose:
/// `q1,q2,q3` (legs, mm), `q4` (passive limb, mm), `theta1,theta2` (passive limb, rad),
/// `theta4` (C), `theta5` (A), `eps` (angle to the singular axis, rad) and
/// `mu = d_w/|r_Q|`.
///
/// A pose on the singular axis, out of reach or with a leg beyond its stroke is an error that
/// names its line; standard output is then as it was. The table streams: to a file (`>` or
/// `>>`), rows are written block by block, and a failure, also of the write itself, cuts the
/// file back to where it stood; to a pipe, once every pose has passed. A run that is killed
/// can leave part of a table in a file.
///
/// The wrist's branch is Eq. 6's (the wrist centre nearer B4): `theta4` comes out in
/// (-pi, pi] and `theta5` with `sin theta5 > -d_v / |r_P|`; over `theta5` in [0, pi],
/// `trimule fk` and `trimule ik` undo each other.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  printf 'x,y,z,wx,wy,wz\\n0,10,1350,0,0,1\\n' | trimule ik\n  trimule ik poses.npy --format npy > joints.npy"
)]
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
    let job = TableJob {
        input: args.input.as_deref(),
        max_bytes: global.max_input_bytes(),
        columns: ["x", "y", "z", "wx", "wy", "wz"],
        output: COLUMNS,
        format: args.format,
    };
    // Each block's batch inverse runs on every thread; its poses are checked before any of
    // its rows is written.
    job.run(|poses, joints: &mut InverseBatch| {
        normalise_extreme_axes(&mut poses.values);
        let columns = PoseSlices::from_columns(std::array::from_fn(|c| poses.values[c].as_slice()));
        robot
            .inverse_batch_parallel_into(columns, joints)
            .map_err(|e| RowError { row: e.index, message: e.source.to_string() })?;
        let b = &*joints;
        for row in 0..poses.len() {
            let q = Joints {
                q1: b.q1[row],
                q2: b.q2[row],
                q3: b.q3[row],
                theta4: b.theta4[row],
                theta5: b.theta5[row],
            };
            robot.check_stroke(&q).map_err(|e| RowError { row, message: e.to_string() })?;
        }
        Ok(())
    })?;
    Ok(ExitCode::SUCCESS)
}

impl Results for InverseBatch {
    fn columns(&self) -> Vec<&[f64]> {
        InverseBatch::columns(self).to_vec()
    }
}

/// Normalises, without overflow or underflow, the axes whose squared length the batch
/// inverse could not form: (1e155, 1e155, 1e155) is then (1, 1, 1) and (0, 0, 1e-300) a
/// direction. Every other axis is left to the batch, bit for bit.
fn normalise_extreme_axes(values: &mut [Vec<f64>; 6]) {
    let [.., wx, wy, wz] = values;
    for ((x, y), z) in wx.iter_mut().zip(wy.iter_mut()).zip(wz.iter_mut()) {
        let squared = *x * *x + *y * *y + *z * *z;
        if squared.is_finite() && squared >= f64::MIN_POSITIVE {
            continue;
        }
        if let Some(u) = normalise(&Vector3::new(*x, *y, *z)) {
            (*x, *y, *z) = (u.x, u.y, u.z);
        }
    }
}
