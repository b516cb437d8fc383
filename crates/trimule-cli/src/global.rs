//! The options every command takes, parsed once and handed to each command.

use std::path::PathBuf;

/// Options shared by every command.
#[derive(Debug, clap::Args)]
pub(crate) struct Global {
    /// Robot configuration (TOML); the paper's TriMule when absent. See `trimule config init`.
    #[arg(long, global = true, value_name = "FILE")]
    pub(crate) robot: Option<PathBuf>,

    /// Threads for the work done in parallel (stretches of a CAM file, batches of poses);
    /// all the machine's cores by default.
    #[arg(long, global = true, value_name = "N")]
    pub(crate) threads: Option<usize>,

    /// No progress bars on standard error (they are also hidden when it is not a terminal).
    #[arg(long, short, global = true)]
    pub(crate) quiet: bool,

    /// Also print the paper's notation in CAM reports: the path parameter u, eps in rad,
    /// ^wR_0 and ^w d.
    #[arg(long, short, global = true)]
    pub(crate) verbose: bool,
}
