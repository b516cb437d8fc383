//! Files in and out: CLSF / APT cutter-location text as NX, CATIA V5, Creo and Pro/E,
//! CAMWorks and SolidWorks CAM write it (parsed, viewed as a program, and rewritten byte for
//! byte), CSV tool paths and bare `x y z i j k` tables, numeric tables (and NumPy `.npy` for
//! batches), joint programs and trajectories, and LinuxCNC configurations. Parsing and
//! formatting only: no file system access.
//!
//! Uses [`crate::robot`] (joints, their names and limits, the part's placement) and
//! [`crate::math`].

mod cl_csv;
mod cl_file;
mod cl_program;
mod cl_table;
mod clsf;
mod error;
mod joint_program;
mod linuxcnc;
mod motion_bodies;
mod npy;
mod numeric_csv;
mod nurbs;

pub use cl_csv::{read_cl_csv, rewrite_cl_csv, written_cl_csv_axes};
pub use cl_file::{ClFile, ClFormat, RewriteError, WriteBack, read_cl_file};
pub use cl_program::{
    AxisSource, CircleArc, ClPoint, ClProgram, ClWarning, Dwell, Feed, HoleMotion, Move,
    NurbsCurve, Operation, PassedThrough, PointSource, ToolStart,
};
pub(crate) use cl_program::{FARTHEST_POINT_MM, along_axis};
pub use cl_table::{is_bare_table, read_cl_table};
pub use clsf::{
    ArcDirection, AxisChange, Circle, ClsfFile, ClsfText, Cntrl, CycleRecord,
    DEFAULT_CHORD_TOLERANCE_MM, Delay, Delta, FeedRate, FeedUnit, Frame, Goto, Msys,
    ProgramOptions, Record, RecordKind, StoredPlacement, Tldata, ToolPathHeader, Units, WriteError,
    WriteSummary, parse_clsf, placement_comment, read_clsf,
};
pub use error::ParseError;
pub use joint_program::{
    JointProgram, PROGRAM_END, ProgramSettings, push_trajectory_rows, trajectory_header,
    write_trajectory_csv,
};
pub use linuxcnc::{
    LinuxcncConfig, LinuxcncError, LinuxcncRoute, LinuxcncSettings, PLAYBACK_PROGRAM,
    PlaybackFiles, STREAM_FILE, planner_accel_factor, push_stream_rows, write_linuxcnc_config,
    write_playback_files,
};
pub use motion_bodies::{Body, BodyError, MotionBodies, written_by};
pub use npy::{NpyLayout, npy_header, npy_header_len, push_npy_rows, read_npy, write_npy};
pub use numeric_csv::{
    ColumnReader, Columns, NumericRow, push_csv_header, push_csv_rows, push_number, read_columns,
    read_numeric_csv,
};
pub use nurbs::{NURBS_DEGREE, Nurbs, NurbsError};
