mod numeric_csv;

pub use numeric_csv::{NumericRow, read_numeric_csv};
