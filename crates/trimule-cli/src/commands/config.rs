//! `trimule config`: the robot configuration.

use std::path::PathBuf;
use std::process::ExitCode;

use miette::{Result, miette};
use trimule::robot::trimule::DEFAULT_ROBOT_TOML;

use crate::global::Global;
use crate::io::{robot_config, write_file, write_stdout};

/// Show or create a robot configuration (TOML).
#[derive(Debug, clap::Subcommand)]
pub(crate) enum Command {
    /// Print the effective configuration: `--robot FILE` if given, else the built-in TriMule.
    Show,
    /// Write the built-in TriMule configuration, with comments, to a file to edit.
    Init {
        /// Where to write it.
        #[arg(default_value = "trimule.toml")]
        path: PathBuf,
        /// Overwrite an existing file.
        #[arg(long)]
        force: bool,
    },
}

pub(crate) fn run(global: &Global, command: &Command) -> Result<ExitCode> {
    match command {
        Command::Show => {
            let config = robot_config(global)?;
            let source = global.robot.as_ref().map_or_else(
                || "built-in TriMule (the paper's Table 1, Section 4, Table 2)".to_owned(),
                |p| p.display().to_string(),
            );
            write_stdout(&format!(
                "# effective robot configuration: {source}\n{}",
                config.to_toml_string()
            ))?;
        }
        Command::Init { path, force } => {
            if path.exists() && !force {
                return Err(miette!("{} exists; pass --force to overwrite it", path.display()));
            }
            write_file(path, DEFAULT_ROBOT_TOML)?;
            eprintln!("wrote {}", path.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}
