//! `trimule`: non-singular tool paths and joint programs for the TriMule hybrid robot.

mod commands;
mod io;
mod plots;
mod progress;
mod report;
#[cfg(test)]
mod test_fixture;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Non-singular tool paths and joint programs for hybrid machining robots with an A/C wrist
/// (the TriMule).
///
/// Units are millimetres and radians. The tool axis of a pose points from the spindle to the
/// tool tip, in the robot frame {R0}; CAM files, whose axes point the other way, are converted
/// on reading.
#[derive(Debug, Parser)]
#[command(name = "trimule", version, about, long_about, max_term_width = 100)]
struct Cli {
    /// Robot configuration (TOML); the paper's TriMule when absent. See `trimule config init`.
    #[arg(long, global = true, value_name = "FILE")]
    robot: Option<std::path::PathBuf>,

    /// Threads for the work done in parallel (stretches of a CAM file, batches of poses);
    /// all the machine's cores by default.
    #[arg(long, global = true, value_name = "N")]
    threads: Option<usize>,

    /// No progress bars on standard error (they are also hidden when it is not a terminal).
    #[arg(long, short, global = true)]
    quiet: bool,

    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    Paper(commands::paper::Args),
    Check(commands::check::Args),
    Fix(commands::fix::Args),
    Plan(commands::plan::Args),
    Report(commands::report::Args),
    Ik(commands::ik::Args),
    Fk(commands::fk::Args),
    #[command(subcommand)]
    Config(commands::config::Command),
}

fn main() -> ExitCode {
    // Messages name files and lines; wrapping would split them where people grep.
    miette::set_hook(Box::new(|_| {
        Box::new(miette::MietteHandlerOpts::new().wrap_lines(false).build())
    }))
    .expect("the report handler is set once");
    let cli = Cli::parse();
    if let Some(threads) = cli.threads
        && (threads == 0
            || rayon::ThreadPoolBuilder::new().num_threads(threads).build_global().is_err())
    {
        eprintln!("error: --threads must be at least 1");
        return ExitCode::from(io::EXIT_ERROR);
    }
    let result = match &cli.command {
        Command::Paper(args) => commands::paper::run(&cli, args),
        Command::Check(args) => commands::check::run(&cli, args),
        Command::Fix(args) => commands::fix::run(&cli, args),
        Command::Plan(args) => commands::plan::run(&cli, args),
        Command::Report(args) => commands::report::run(&cli, args),
        Command::Ik(args) => commands::ik::run(&cli, args),
        Command::Fk(args) => commands::fk::run(&cli, args),
        Command::Config(command) => commands::config::run(&cli, command),
    };
    match result {
        Ok(code) => code,
        Err(report) => {
            if io::is_broken_pipe(&report) {
                return ExitCode::SUCCESS;
            }
            eprintln!("{report:?}");
            ExitCode::from(io::EXIT_ERROR)
        }
    }
}
