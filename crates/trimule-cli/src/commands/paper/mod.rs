//! `trimule paper`: the paper's Section 4 case, end to end, beside the paper's numbers.

mod json;
mod report;
mod sweep;
mod table;

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use miette::{IntoDiagnostic, Result, miette};
use nalgebra::Vector3;
use trimule::{
    ArcLength, Correction, CorrectionMethod, CorrectionSettings, JointPeak, MotionRun,
    PAPER_FIGURES, PaperCase, PassiveLimb, PathError, Periods, ScheduleSettings, TaskWorkspace,
    ToolPath, Trapezoid, TriMule, correct_path, run_motion, schedule_feed,
};

use crate::Cli;
use crate::io::{robot_config, write_file, write_motion, write_stdout};
use crate::progress::Steps;

/// Reproduce the paper's Section 4 simulation and print our numbers beside the paper's.
///
/// The case: a circular arc of radius 1000 mm and central angle 10 degrees, given as 101 CAM
/// points, placed by Eq. 34 so that it passes the singular pose at theta = 0; cubic B-splines
/// through the points (Eqs. 19-21), m + 1 samples (Eq. 28), the singular domain at
/// eps <= [eps] (Eq. 29), and the correction of Eq. 31 with the paper's eps_w = [eps]/(1 + mu)
/// and, for comparison, reference [8]'s eps_w = [eps] (mu = 0). Where our number differs from
/// the paper's, a note says why.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  trimule paper\n  trimule paper --format json\n  trimule paper --csv fig7.csv\n  trimule paper --report report.html"
)]
pub(crate) struct Args {
    /// Output: a table for people or one JSON object for programs.
    #[arg(long, value_enum, default_value_t = PaperFormat::Table)]
    format: PaperFormat,
    /// The cone half-angle [eps], rad.
    #[arg(long, default_value_t = 1e-3, value_name = "RAD")]
    eps_threshold: f64,
    /// m: segments of the path parameter sampled (Eq. 28).
    #[arg(long, default_value_t = 10_000, value_name = "M")]
    samples: usize,
    /// End-mill radius r for the surface error e = r sin(eps_w) of Eq. 36, mm. The paper
    /// gives none; 10 mm is our assumption.
    #[arg(long, default_value_t = 10.0, value_name = "MM")]
    tool_radius: f64,
    /// Write the sampled path before and after the correction (Fig. 7's data) as CSV:
    /// u,x,y,z,wx,wy,wz,eps,wx_new,wy_new,wz_new,eps_new.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Write a self-contained HTML report: the comparison with its notes, plots of Figs. 4
    /// and 7-10, the singular domains, the correction, the motions and their joint-limit
    /// violations, and the robot configuration.
    #[arg(long, value_name = "FILE", conflicts_with = "sweep_threshold")]
    report: Option<PathBuf>,
    /// Programmed feed F of the trapezoidal profile, mm/s.
    #[arg(long, default_value_t = 20.0, value_name = "MM_PER_S")]
    feed: f64,
    /// Path acceleration A of the trapezoidal profile, mm/s^2.
    #[arg(long, default_value_t = 200.0, value_name = "MM_PER_S2")]
    accel: f64,
    /// Interpolation period of the joint commands, s.
    #[arg(long, default_value_t = 0.01, value_name = "S")]
    period: f64,
    /// Period of the machining-error simulation (joints interpolated linearly, FK), s.
    #[arg(long, default_value_t = 0.001, value_name = "S")]
    sim_period: f64,
    /// Write the corrected path's joint trajectory as CSV: t,q1,q2,q3,theta4,theta5 (s, mm, rad).
    #[arg(long, value_name = "FILE")]
    trajectory: Option<PathBuf>,
    /// Write the corrected path's joint NC program (G01 blocks, legs in mm, C and A in degrees).
    #[arg(long, value_name = "FILE")]
    program: Option<PathBuf>,
    /// Which motion --trajectory and --program write: the feed scheduled within the joint
    /// limits (which the machine can follow) or the paper's constant feed.
    #[arg(long, value_enum, default_value_t = FeedMode::Scheduled)]
    feed_mode: FeedMode,
    /// Fraction of each joint limit the feed schedule plans for; the rest covers the
    /// discretisation of the schedule.
    #[arg(long, default_value_t = 0.99, value_name = "FRACTION")]
    limit_fraction: f64,
    /// Instead of the comparison with the paper, print the trade-off of the threshold [eps]:
    /// surface error (Eq. 36), cycle time under the joint limits, lowest feed, deviation.
    #[arg(long)]
    sweep_threshold: bool,
    /// The thresholds [eps] of --sweep-threshold, rad.
    #[arg(
        long,
        value_delimiter = ',',
        value_name = "RAD,...",
        default_value = "0.0001,0.0002,0.0005,0.001,0.002,0.005,0.01"
    )]
    sweep_values: Vec<f64>,
}

/// Which feed the written motion follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum FeedMode {
    /// The fastest feed within every joint limit (TOPP-RA).
    Scheduled,
    /// The paper's trapezoid at --feed and --accel.
    Constant,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum PaperFormat {
    /// A table: quantity, ours, the paper's, and notes.
    Table,
    /// One JSON object.
    Json,
}

/// A feed schedule within the joint limits and the motion it gives.
pub(super) struct Scheduled {
    pub(super) motion: MotionRun<PassiveLimb>,
    pub(super) min_feed: f64,
    pub(super) grid_points: usize,
}

impl Scheduled {
    /// The largest joint peak as a fraction of its limit.
    pub(super) fn peak_ratio(&self) -> f64 {
        self.motion.limits.peaks.iter().map(JointPeak::ratio).fold(0.0, f64::max)
    }

    pub(super) fn cycle_time(&self) -> f64 {
        cycle_time(&self.motion)
    }
}

/// The time of a motion's last sample, s.
pub(super) fn cycle_time(motion: &MotionRun<PassiveLimb>) -> f64 {
    motion.trajectory.samples.last().map_or(0.0, |s| s.t)
}

/// The feed schedule of a path within the joint limits and its motion.
pub(super) fn scheduled_motion(
    robot: &TriMule,
    path: &ToolPath,
    args: &Args,
) -> Result<Scheduled, Box<dyn std::error::Error>> {
    let arc = ArcLength::new(path.tip_spline())?;
    let settings = ScheduleSettings {
        feed: args.feed,
        path_accel: args.accel,
        limit_fraction: args.limit_fraction,
        ..ScheduleSettings::default()
    };
    let (schedule, grid) = schedule_feed(robot, path, &arc, &settings)?;
    let motion = run_motion(robot, path, &arc, &schedule, periods(args))?;
    // The lowest feed outside the start and stop ramps of the plain trapezoid.
    let ramp = args.feed * args.feed / (2.0 * args.accel);
    let min_feed = schedule.min_feed_between(ramp, arc.length() - ramp);
    Ok(Scheduled { motion, min_feed, grid_points: grid.len() })
}

fn periods(args: &Args) -> Periods {
    Periods { control: args.period, simulation: args.sim_period }
}

/// Everything the command computes.
pub(super) struct Results {
    pub(super) case: PaperCase,
    pub(super) settings: CorrectionSettings,
    pub(super) with_mu: Correction,
    pub(super) without_mu: Correction,
    /// eps_new left by Eq. 26 alone, before the check's refinement.
    pub(super) min_eps_eq26_only: f64,
    pub(super) mu_max_paper_point: f64,
    pub(super) mu_min_paper_point: f64,
    pub(super) mu_nearest: (Vector3<f64>, f64),
    pub(super) mu_farthest: (Vector3<f64>, f64),
    /// The robot's d_w, mm.
    pub(super) d_w: f64,
    pub(super) workspace: TaskWorkspace,
    /// Constant-feed motion of the original and the corrected path (Figs. 8-9).
    pub(super) motion_before: MotionRun<PassiveLimb>,
    pub(super) motion_after: MotionRun<PassiveLimb>,
    /// The corrected path at the feed scheduled within the joint limits.
    pub(super) scheduled: Scheduled,
    /// Fraction of each limit the schedule planned for.
    pub(super) limit_fraction: f64,
}

pub(crate) fn run(cli: &Cli, args: &Args) -> Result<ExitCode> {
    if !(args.tool_radius.is_finite() && args.tool_radius > 0.0) {
        return Err(miette!("--tool-radius must be a positive number of millimetres"));
    }
    if !(args.limit_fraction > 0.0 && args.limit_fraction <= 1.0) {
        return Err(miette!("--limit-fraction must lie in (0, 1]"));
    }
    let config = robot_config(cli)?;
    let robot = TriMule::from_config(&config);
    if args.sweep_threshold {
        let steps = Steps::new(cli.quiet, args.sweep_values.len() as u64);
        let rows = sweep::sweep(&robot, args, &steps).map_err(|e| miette!("{e}"))?;
        drop(steps);
        let text = match args.format {
            PaperFormat::Table => sweep::table(&rows, args),
            PaperFormat::Json => {
                let mut t =
                    serde_json::to_string_pretty(&sweep::to_json(&rows, args)).into_diagnostic()?;
                t.push('\n');
                t
            }
        };
        write_stdout(&text)?;
        return Ok(ExitCode::SUCCESS);
    }
    let steps = Steps::new(cli.quiet, COMPUTE_STEPS + if args.report.is_some() { 2 } else { 0 });
    let results = compute(&robot, args, &steps).map_err(|e| miette!("{e}"))?;
    if let Some(path) = &args.report {
        let html = steps
            .step("drawing the figures", || report::report(&robot, &results, args, &config))
            .map_err(|e| miette!("{e}"))?;
        steps.step("writing the report", || write_file(path, &html))?;
    }
    drop(steps);
    if let Some(path) = &args.csv {
        write_file(path, &fig7_csv(&results))?;
    }
    let written = match args.feed_mode {
        FeedMode::Scheduled => &results.scheduled.motion,
        FeedMode::Constant => &results.motion_after,
    };
    let samples: Vec<(f64, trimule::Joints)> =
        written.trajectory.samples.iter().map(|s| (s.t, s.solution.joints)).collect();
    let feed = match args.feed_mode {
        FeedMode::Scheduled => {
            format!("feed scheduled within the joint limits from {} mm/s", args.feed)
        }
        FeedMode::Constant => format!("constant feed {} mm/s", args.feed),
    };
    let about = vec![
        "joint program of the paper's Section 4 arc, corrected".to_owned(),
        format!("one block every {} s; {feed}, acceleration {} mm/s^2", args.period, args.accel),
    ];
    write_motion(args.trajectory.as_ref(), args.program.as_ref(), &samples, about, &config)?;
    let text = match args.format {
        PaperFormat::Table => table::table(&results, args.tool_radius),
        PaperFormat::Json => {
            let mut t = serde_json::to_string_pretty(&json::to_json(&results, args.tool_radius))
                .into_diagnostic()?;
            t.push('\n');
            t
        }
    };
    write_stdout(&text)?;
    Ok(ExitCode::SUCCESS)
}

/// The library calls of [`compute`], one progress step each.
const COMPUTE_STEPS: u64 = 6;

fn compute(
    robot: &TriMule,
    args: &Args,
    steps: &Steps,
) -> Result<Results, Box<dyn std::error::Error>> {
    let case = PaperCase::default();
    let path = case.tool_path()?;
    let settings = CorrectionSettings {
        eps_threshold: args.eps_threshold,
        samples: args.samples,
        ..CorrectionSettings::default()
    };
    let with_mu = steps.step("sampling the path and correcting it (Eqs. 28-33)", || {
        correct_path(robot, &path, &settings)
    })?;
    let fixed = CorrectionSettings { method: CorrectionMethod::FixedSingularAxis, ..settings };
    let without_mu = steps
        .step("correcting it with mu = 0 (ref. [8])", || correct_path(robot, &path, &fixed))?;
    // One pass only: what Eq. 26 leaves before the check refines it.
    let single = CorrectionSettings { max_passes: 1, ..settings };
    let min_eps_eq26_only = match steps.step("Eq. 26 alone", || correct_path(robot, &path, &single))
    {
        Ok(c) => c.min_eps_after(),
        Err(PathError::NotResolved { eps_min, .. }) => eps_min,
        Err(e) => return Err(e.into()),
    };
    let periods = periods(args);
    let constant_feed =
        |p: &ToolPath| -> Result<MotionRun<PassiveLimb>, Box<dyn std::error::Error>> {
            let arc = ArcLength::new(p.tip_spline())?;
            let profile = Trapezoid::try_new(arc.length(), args.feed, args.accel)?;
            Ok(run_motion(robot, p, &arc, &profile, periods)?)
        };
    let motion_before =
        steps.step("joint motion and simulation before the correction", || constant_feed(&path))?;
    let motion_after = steps.step("joint motion and simulation after the correction", || {
        constant_feed(&with_mu.path)
    })?;
    let scheduled = steps
        .step("scheduling the feed within the joint limits, simulation", || {
            scheduled_motion(robot, &with_mu.path, args)
        })?;
    let at = |p: [f64; 3]| robot.mu_at_wrist_centre(&Vector3::from(p));
    let ws = robot.workspace();
    let (near, far) = (ws.nearest_to_base(), ws.farthest_from_base());
    Ok(Results {
        case,
        settings,
        mu_max_paper_point: at(PAPER_FIGURES.mu_max_at),
        mu_min_paper_point: at(PAPER_FIGURES.mu_min_at),
        mu_nearest: (near, robot.mu_at_wrist_centre(&near)),
        mu_farthest: (far, robot.mu_at_wrist_centre(&far)),
        d_w: robot.geometry().d_w,
        workspace: *ws,
        motion_before,
        motion_after,
        scheduled,
        limit_fraction: args.limit_fraction,
        with_mu,
        without_mu,
        min_eps_eq26_only,
    })
}

/// Theta (deg) of the arc at sample `k` of the original path.
pub(super) fn theta_deg(r: &Results, k: usize) -> f64 {
    r.case.theta_of_tip(&r.with_mu.samples_before[k].pose.tip()).to_degrees()
}

fn fig7_csv(r: &Results) -> String {
    let mut out = String::from("u,x,y,z,wx,wy,wz,eps,wx_new,wy_new,wz_new,eps_new\n");
    for (b, a) in r.with_mu.samples_before.iter().zip(&r.with_mu.samples_after) {
        let (t, w, wn) = (b.pose.tip(), b.pose.axis(), a.pose.axis());
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{}",
            b.u, t.x, t.y, t.z, w.x, w.y, w.z, b.eps, wn.x, wn.y, wn.z, a.eps
        );
    }
    out
}
