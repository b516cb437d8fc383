//! What `check`, `fix` and `plan` share: reading a CAM file, placing the part, the settings.

use std::path::PathBuf;

use miette::{Result, miette};
use trimule::cam::{
    CamError, CamOptions, PlacedProgram, Placement, PlacementError, PlacementSource, ProgramCheck,
    ReadError,
};
use trimule::formats::ClProgram;
use trimule::{CamJob, CamSettings, Machine};

use crate::global::Global;
use crate::io::{Input, read_input};
use crate::options;
use crate::outputs::Named;
#[cfg(doc)]
use crate::outputs::refuse_clashes;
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
    #[arg(
        long,
        value_delimiter = ',',
        num_args = 1,
        value_name = "X,Y,Z",
        allow_hyphen_values = true
    )]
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
    /// The cone half-angle [eps] of the singular test (Eq. 29), rad, in [1e-6, 0.5).
    #[arg(long, default_value_t = 1e-3, value_name = "RAD")]
    pub(crate) eps_threshold: f64,
    /// Samples of the path parameter per span between CAM points, at least (Eq. 28); 1 to
    /// 1000.
    #[arg(long, default_value_t = 2, value_name = "N")]
    pub(crate) samples_per_span: usize,
    /// Samples of the path parameter per millimetre of path, at least, in (0, 1000]. A
    /// singular domain between samples is found anyway (the detection bounds how fast eps can
    /// change); denser samples refine the figures. At least 10^4 per 174.5 mm (the paper's
    /// arc) in any case, 16 per move at the least.
    #[arg(long, default_value_t = 20.0, value_name = "N")]
    pub(crate) samples_per_mm: f64,
    /// Feed where the file gives none (or gives it per revolution), mm/s, in [0.01, 2000].
    #[arg(long, default_value_t = 20.0, value_name = "MM_PER_S")]
    pub(crate) default_feed: f64,
    /// Path acceleration of the feed profiles, mm/s^2, in [1, 1e5].
    #[arg(long, default_value_t = 200.0, value_name = "MM_PER_S2")]
    pub(crate) accel: f64,
    /// Control period of the joint commands, s, in [1e-4, 1].
    #[arg(long, default_value_t = 0.01, value_name = "S")]
    pub(crate) period: f64,
    /// Fraction of each joint limit a feed schedule plans for, in (0, 1].
    #[arg(long, default_value_t = 0.99, value_name = "FRACTION")]
    pub(crate) limit_fraction: f64,
    /// Chord tolerance, mm: how far the planned tool tip may stray from the programmed path
    /// (the CL data's straight lines and arcs) where the operation states no INTOL/OUTTOL;
    /// the fitted spline aims for half of it, leaving the rest to the motion between control
    /// samples; `check` and `plan` both judge against the whole.
    /// CIRCLE records are also expanded into points at it for analysis (and never rewritten).
    /// In [1e-6, 10].
    #[arg(long, default_value_t = 0.01, value_name = "MM")]
    pub(crate) chord_tolerance: f64,
    /// How far the planned tool axis may stray from the programmed axis (interpolated by
    /// slerp along each line, arc and curve), rad, in [1e-6, 0.5].
    #[arg(long, default_value_t = 1e-3, value_name = "RAD")]
    pub(crate) axis_tolerance: f64,
    /// A move is split at a CL point where consecutive chords turn by more than this, deg:
    /// each stretch is fitted on its own and passed from rest to rest. In [0.1, 180].
    #[arg(long, default_value_t = 20.0, value_name = "DEG")]
    pub(crate) corner_angle: f64,
    /// A move is split around two CL points between which the tool axis turns by more than
    /// this, deg, in [0.1, 180].
    #[arg(long, default_value_t = 10.0, value_name = "DEG")]
    pub(crate) axis_turn: f64,
    /// How far fix, plan and report turn the tool axis at each singular domain: only as far
    /// as it needs to clear [eps] (1 + 2 10^-3), or the paper's Eq. 26, [eps]/(1 + mu).
    #[arg(long, value_enum, default_value_t = Rotation::Minimal)]
    pub(crate) rotation: Rotation,
    /// The largest rotation of the tool axis a correction may make, rad, in (0, 3.14159]; a
    /// domain that needs more is left as it is and named (exit status 3). Ten times [eps] by
    /// default.
    #[arg(long, value_name = "RAD")]
    pub(crate) max_rotation: Option<f64>,
}

/// The rotation rule of the correction (Sec. 3.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum Rotation {
    /// The smallest rotation that clears the cone with its margin.
    Minimal,
    /// Eq. 26: eps_w = [eps]/(1 + mu), refined where the check finds it short.
    Paper,
}

impl From<Rotation> for trimule::options::Rotation {
    fn from(rotation: Rotation) -> Self {
        match rotation {
            Rotation::Minimal => Self::Minimal,
            Rotation::Paper => Self::Paper,
        }
    }
}

/// A CAM command's input and settings, on the machine.
pub(crate) struct Job {
    pub(crate) input: Input,
    pub(crate) machine: Machine,
    pub(crate) settings: CamSettings,
    /// The options the settings came from, for the placement they give.
    options: CamOptions,
}

/// The placement line and its notes, each on its own line, indented by `indent`.
pub(crate) fn placement_lines(placement: &Placement, indent: &str) -> String {
    let mut out = format!("{indent}placement {}\n", placement.describe());
    for n in &placement.notes {
        out.push_str(&format!("{indent}  note: {n}\n"));
    }
    out
}

impl CamArgs {
    /// The options by the library's names: [`CamOptions`].
    fn options(&self, global: &Global) -> CamOptions {
        CamOptions {
            eps_threshold: self.eps_threshold,
            samples_per_span: self.samples_per_span,
            samples_per_mm: self.samples_per_mm,
            default_feed: self.default_feed,
            accel: self.accel,
            period: self.period,
            limit_fraction: self.limit_fraction,
            chord_tolerance: self.chord_tolerance,
            axis_tolerance: self.axis_tolerance,
            corner_angle: self.corner_angle,
            axis_turn: self.axis_turn,
            rotation: self.rotation.into(),
            max_rotation: self.max_rotation,
            max_samples: global.max_samples,
            workpiece_offset: self.workpiece_offset.clone(),
            workpiece_rotation: self.workpiece_rotation.clone(),
        }
    }

    /// Checks every option's range ([`CamOptions::settings`]), then reads the input.
    pub(crate) fn job(&self, global: &Global, machine: Machine) -> Result<Job> {
        let options = self.options(global);
        let settings = options.settings().map_err(|e| options::report(&e))?;
        let input = read_input(Some(&self.input), global.max_input_bytes())?;
        Ok(Job { input, machine, settings, options })
    }

    /// The job's input parsed, with its program and placement: what every CAM command
    /// starts from. The placement is the library's choice ([`CamOptions::read`]): the
    /// options, else the file's, else the configuration's, else automatic.
    pub(crate) fn read<'j>(&self, job: &'j Job) -> Result<PlacedProgram<'j>> {
        let name = &job.input.name;
        let path_name = self.input.to_string_lossy();
        job.options.read(Some(&path_name), &job.input.bytes, &job.machine).map_err(|e| match e {
            ReadError::Option(e) => options::report(&e),
            ReadError::Placement(
                e @ PlacementError::Config { from: PlacementSource::Given, .. },
            ) => miette!("--workpiece-rotation: {e}"),
            ReadError::Placement(e @ PlacementError::Config { .. }) => miette!("{e}"),
            e => miette!("{name}: {e}"),
        })
    }

    /// The files the command reads, by what names them (the CAM file, `--robot`): what no
    /// output may name ([`refuse_clashes`]).
    pub(crate) fn inputs<'a>(&'a self, global: &'a Global) -> Vec<Named<'a>> {
        let mut inputs = vec![("the input", self.input.as_path())];
        inputs.extend(global.robot.as_deref().map(|robot| ("--robot", robot)));
        inputs
    }
}

/// A job's error naming the file, with a hint at the option that raises a cap.
pub(crate) fn cam_error(name: &str, e: &CamError) -> miette::Report {
    match e {
        CamError::TooMuchWork { .. } => miette!("{name}: {e} (--max-samples)"),
        _ => miette!("{name}: {e}"),
    }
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
        CamJob::new(&self.machine, program, &placement.frame, &self.settings)
            .with_progress(&bar)
            .check()
            .map_err(|e| cam_error(&self.input.name, &e))
    }
}
