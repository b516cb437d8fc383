mod cl_csv;
mod cl_program;
mod clsf;
mod numeric_csv;

pub use cl_csv::read_cl_csv;
pub use cl_program::{AxisSource, ClPoint, ClProgram, Feed, Move, Operation, UnexpandedCurve};
pub use clsf::{
    AxisChange, Circle, ClsfFile, Cntrl, DEFAULT_CHORD_TOLERANCE_MM, FeedRate, FeedUnit, Frame,
    Goto, Msys, ProgramOptions, Record, RecordKind, Tldata, ToolPath, Units, WriteError,
    WriteSummary, parse_clsf,
};
pub use numeric_csv::{NumericRow, read_numeric_csv};
