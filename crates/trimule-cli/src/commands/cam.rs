//! What `check`, `fix` and `plan` share: reading a CAM file, placing the part, the settings.

use std::path::PathBuf;

use miette::{Result, miette};
use nalgebra::Matrix3;
use trimule::cam::{ProgramCheck, auto_placement};
use trimule::formats::{ClProgram, ClsfFile, ProgramOptions, parse_clsf, read_cl_csv};
use trimule::motion::{Periods, ScheduleSettings};
use trimule::path::CorrectionSettings;
use trimule::robot::WorkpieceFrame;
use trimule::robot::trimule::WorkpieceConfig;
use trimule::{CamJob, CamSettings, RobotConfig, TriMule};

use crate::io::{Input, read_input};
use crate::progress::Stretches;

/// Output formats of the CAM commands' summaries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum OutputFormat {
    /// A report for people.
    Text,
    /// One JSON object.
    Json,
}

/// The input and the settings of the CAM commands.
#[derive(Debug, clap::Args)]
pub(crate) struct CamArgs {
    /// NX CLSF / APT cutter-location file, or CSV with the header `x,y,z,i,j,k` and an optional
    /// `feed` (mm/min), axes from tip to spindle; `-` reads standard input. A `.csv` name or a
    /// first line that starts with `x,` means CSV.
    #[arg(value_name = "FILE|-")]
    pub(crate) input: PathBuf,
    /// Position of B4 in the part frame, ^w d of Eq. 34, mm: "x,y,z". With
    /// --workpiece-rotation it places the part; else the robot configuration's [workpiece], else
    /// an automatic placement that centres the part in the task workspace.
    #[arg(long, value_delimiter = ',', num_args = 1, value_name = "X,Y,Z")]
    pub(crate) workpiece_offset: Option<Vec<f64>>,
    /// Orientation of the robot frame in the part frame, ^wR_0 of Eq. 34, row by row:
    /// "r11,r12,r13,r21,...,r33". The paper's is -1,0,0,0,1,0,0,0,-1.
    #[arg(
        long,
        value_delimiter = ',',
        num_args = 1,
        value_name = "R11,...,R33",
        allow_hyphen_values = true
    )]
    pub(crate) workpiece_rotation: Option<Vec<f64>>,
    /// The cone half-angle [eps] of the singular test (Eq. 29), rad.
    #[arg(long, default_value_t = 1e-3, value_name = "RAD")]
    pub(crate) eps_threshold: f64,
    /// Samples of the path parameter per span between CAM points, at least (Eq. 28).
    #[arg(long, default_value_t = 2, value_name = "N")]
    pub(crate) samples_per_span: usize,
    /// Samples of the path parameter per millimetre of path, at least: a singular domain
    /// shorter than their spacing can be missed. At least 10^4 per move in any case.
    #[arg(long, default_value_t = 20.0, value_name = "N")]
    pub(crate) samples_per_mm: f64,
    /// Feed where the file gives none (or gives it per revolution), mm/s.
    #[arg(long, default_value_t = 20.0, value_name = "MM_PER_S")]
    pub(crate) default_feed: f64,
    /// Path acceleration of the feed profiles, mm/s^2.
    #[arg(long, default_value_t = 200.0, value_name = "MM_PER_S2")]
    pub(crate) accel: f64,
    /// Control period of the joint commands, s.
    #[arg(long, default_value_t = 0.01, value_name = "S")]
    pub(crate) period: f64,
    /// Fraction of each joint limit a feed schedule plans for.
    #[arg(long, default_value_t = 0.99, value_name = "FRACTION")]
    pub(crate) limit_fraction: f64,
    /// Chord tolerance for expanding CIRCLE records into points for analysis, mm (the
    /// CIRCLE records themselves are never rewritten).
    #[arg(long, default_value_t = 0.01, value_name = "MM")]
    pub(crate) chord_tolerance: f64,
}

/// A CAM file read and placed.
pub(crate) struct Job {
    pub(crate) input: Input,
    pub(crate) is_csv: bool,
    pub(crate) robot: TriMule,
    pub(crate) config: RobotConfig,
    pub(crate) settings: CamSettings,
}

/// How the part was placed.
pub(crate) struct Placement {
    pub(crate) frame: WorkpieceFrame,
    pub(crate) source: &'static str,
}

impl Placement {
    pub(crate) fn describe(&self) -> String {
        let m = self.frame.rotation.matrix();
        let d = self.frame.offset;
        format!(
            "{}: ^wR_0 = [{}; {}; {}], ^w d = ({}, {}, {}) mm",
            self.source,
            row(m, 0),
            row(m, 1),
            row(m, 2),
            round(d.x),
            round(d.y),
            round(d.z)
        )
    }

    pub(crate) fn to_json(&self) -> serde_json::Value {
        let m = self.frame.rotation.matrix();
        serde_json::json!({
            "source": self.source,
            "rotation": (0..3).map(|r| (0..3).map(|c| m[(r, c)]).collect::<Vec<_>>()).collect::<Vec<_>>(),
            "offset_mm": [self.frame.offset.x, self.frame.offset.y, self.frame.offset.z],
        })
    }
}

fn round(v: f64) -> f64 {
    (v * 1e4).round() / 1e4 + 0.0
}

fn row(m: &Matrix3<f64>, r: usize) -> String {
    format!("{} {} {}", round(m[(r, 0)]), round(m[(r, 1)]), round(m[(r, 2)]))
}

impl CamArgs {
    /// Reads the input and settles the settings.
    pub(crate) fn job(&self, config: RobotConfig) -> Result<Job> {
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(miette!("--{name} must be a positive number"))
            }
        };
        positive("eps-threshold", self.eps_threshold)?;
        positive("default-feed", self.default_feed)?;
        positive("accel", self.accel)?;
        positive("period", self.period)?;
        positive("chord-tolerance", self.chord_tolerance)?;
        positive("samples-per-mm", self.samples_per_mm)?;
        if !(self.limit_fraction > 0.0 && self.limit_fraction <= 1.0) {
            return Err(miette!("--limit-fraction must lie in (0, 1]"));
        }
        if self.samples_per_span == 0 {
            return Err(miette!("--samples-per-span must be at least 1"));
        }
        let input = read_input(Some(&self.input))?;
        let is_csv = self.input.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv"))
            || input.bytes.trim_ascii_start().starts_with(b"x,");
        let settings = CamSettings {
            correction: CorrectionSettings {
                eps_threshold: self.eps_threshold,
                keep_samples: false,
                ..CorrectionSettings::default()
            },
            samples_per_span: self.samples_per_span,
            samples_per_mm: self.samples_per_mm,
            default_feed: self.default_feed,
            path_accel: self.accel,
            periods: Periods { control: self.period, ..Periods::default() },
            schedule: ScheduleSettings {
                limit_fraction: self.limit_fraction,
                ..ScheduleSettings::default()
            },
            ..CamSettings::default()
        };
        Ok(Job { input, is_csv, robot: TriMule::from_config(&config), config, settings })
    }

    /// The placement: the options, the configuration's `[workpiece]`, or automatic.
    pub(crate) fn placement(&self, job: &Job, program: &ClProgram) -> Result<Placement> {
        match (&self.workpiece_rotation, &self.workpiece_offset) {
            (Some(r), Some(d)) => {
                if r.len() != 9 || d.len() != 3 {
                    return Err(miette!(
                        "--workpiece-rotation takes 9 numbers and --workpiece-offset 3, comma-separated"
                    ));
                }
                let config = WorkpieceConfig {
                    rotation: [[r[0], r[1], r[2]], [r[3], r[4], r[5]], [r[6], r[7], r[8]]],
                    offset_mm: [d[0], d[1], d[2]],
                };
                let frame = config.to_frame().map_err(|e| miette!("--workpiece-rotation: {e}"))?;
                Ok(Placement { frame, source: "given" })
            }
            (None, None) => match &job.config.workpiece {
                Some(w) => Ok(Placement {
                    frame: w.to_frame().map_err(|e| miette!("{e}"))?,
                    source: "robot configuration",
                }),
                None => Ok(Placement {
                    frame: auto_placement(&job.robot, program),
                    source: "automatic",
                }),
            },
            _ => Err(miette!("--workpiece-rotation and --workpiece-offset go together")),
        }
    }
}

/// The parsed file: CLSF records (kept for writing back) or a CSV path.
pub(crate) enum Parsed<'a> {
    Clsf(ClsfFile<'a>),
    Csv,
}

impl Job {
    /// [`CamJob::check`] with a progress bar, naming the file in any error.
    pub(crate) fn check(
        &self,
        quiet: bool,
        program: &ClProgram,
        placement: &Placement,
    ) -> Result<ProgramCheck> {
        let bar = Stretches::new(quiet, "checking");
        CamJob::new(&self.robot, program, &placement.frame, &self.settings)
            .with_progress(&bar)
            .check()
            .map_err(|e| miette!("{}: {e}", self.input.name))
    }

    /// Parses the input into its program, naming the file in any error.
    pub(crate) fn parse(&self, chord_tolerance: f64) -> Result<(Parsed<'_>, ClProgram)> {
        let at = |e: trimule::formats::ParseError| miette!("{}: {e}", self.input.name);
        if self.is_csv {
            let program = read_cl_csv(&self.input.bytes).map_err(at)?;
            return Ok((Parsed::Csv, program));
        }
        let file = parse_clsf(&self.input.bytes).map_err(at)?;
        let options = ProgramOptions::with_chord_tolerance(chord_tolerance)
            .ok_or_else(|| miette!("--chord-tolerance must be a positive number"))?;
        let program = file.program(&options).map_err(at)?;
        Ok((Parsed::Clsf(file), program))
    }
}
