mod joint_program;
mod numeric_csv;

pub use joint_program::{
    ProgramSettings, parse_joint_program, write_joint_program, write_trajectory_csv,
};
pub use numeric_csv::{NumericRow, read_numeric_csv};
