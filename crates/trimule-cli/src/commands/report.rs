//! `trimule report`: a CAM file's check, its correction and its motion as one HTML page.

use std::path::PathBuf;
use std::process::ExitCode;

use miette::{Result, miette};
use trimule::{
    ArcLength, CamSettings, ClProgram, Correction, CorrectionMethod, CorrectionSettings, MotionRun,
    PassiveLimb, Periods, ProgramCheck, ScheduleSettings, ToolPath, Trapezoid, TriMule,
    correct_path, find_singular_domains, path_segments, run_motion, schedule_feed, surface_error,
};

use super::cam::{CamArgs, Placement};
use crate::Cli;
use crate::io::{robot_config, write_file};
use crate::plots::{ConeAngles, Pass, Run, fig7, fig8, fig9, fig10};
use crate::progress::Steps;
use crate::report::{Figure, Report, Summary, SummaryRow, render};

/// Write an HTML report of a cutter-location file: what `check` finds, with the singular
/// domains and the points out of reach by line; the first stretch with a singular domain (or
/// the longest) corrected, with its cone angles before and after (Fig. 7), its joints against
/// time at the programmed feed before and after the correction and at the feed scheduled
/// within the joint limits (Fig. 8), the simulated tool-tip deviation (Fig. 9); mu over the
/// task workspace (Fig. 10); and the robot configuration. One self-contained page: no
/// network, scripts or fonts.
#[derive(Debug, clap::Args)]
#[command(after_help = "Example:\n  trimule report part.cls -o part.html")]
pub(crate) struct Args {
    #[command(flatten)]
    cam: CamArgs,
    /// Where to write the page.
    #[arg(short, long, value_name = "OUT.html")]
    output: PathBuf,
}

pub(crate) fn run(cli: &Cli, args: &Args) -> Result<ExitCode> {
    let config = robot_config(cli)?;
    let job = args.cam.job(config.clone())?;
    let (_, program) = job.parse(args.cam.chord_tolerance)?;
    let placement = args.cam.placement(&job, &program)?;
    let check = job.check(cli.quiet, &program, &placement)?;
    let steps = Steps::new(cli.quiet, 4);
    let featured = steps
        .step("correcting the featured stretch", || {
            featured(&job.robot, &program, &placement, &job.settings)
        })
        .map_err(|e| miette!("{}: {e}", job.input.name))?;
    let motions = steps
        .step("planning its motions", || {
            featured.as_ref().map(|f| motions(&job.robot, f, &job.settings)).transpose()
        })
        .map_err(|e| miette!("{}: {e}", job.input.name))?;
    let html = steps
        .step("drawing", || {
            page(
                &job.robot,
                &job.input.name,
                &program,
                &placement,
                &check,
                featured.as_ref(),
                motions.as_ref(),
                &config,
            )
        })
        .map_err(|e| miette!("{e}"))?;
    steps.step("writing", || write_file(&args.output, &html))?;
    drop(steps);
    eprintln!("wrote {}", args.output.display());
    Ok(ExitCode::SUCCESS)
}

/// The stretch the figures show.
struct Featured {
    first_line: u64,
    last_line: u64,
    path: ToolPath,
    feed: f64,
    tool_radius: Option<f64>,
    with_mu: Correction,
    without_mu: Correction,
    eps_threshold: f64,
}

/// The first stretch with a singular domain, else the longest, corrected both ways with its
/// samples kept.
fn featured(
    robot: &TriMule,
    program: &ClProgram,
    placement: &Placement,
    settings: &CamSettings,
) -> Result<Option<Featured>, Box<dyn std::error::Error>> {
    let segments = path_segments(program, &placement.frame)?;
    let mut longest: Option<(usize, usize)> = None;
    let mut chosen = None;
    for (k, segment) in segments.iter().enumerate() {
        let Ok(Some(path)) = segment.tool_path() else { continue };
        if longest.is_none_or(|(_, n)| segment.points.len() > n) {
            longest = Some((k, segment.points.len()));
        }
        let m = segment.samples(settings);
        if find_singular_domains(robot, &path, m, settings.correction.eps_threshold)
            .is_ok_and(|(domains, _)| !domains.is_empty())
        {
            chosen = Some(k);
            break;
        }
    }
    let Some(k) = chosen.or(longest.map(|(k, _)| k)) else { return Ok(None) };
    let segment = &segments[k];
    let path = segment.tool_path()?.expect("a stretch of two points or more");
    let correction = CorrectionSettings {
        samples: segment.samples(settings),
        keep_samples: true,
        ..settings.correction
    };
    let with_mu = correct_path(robot, &path, &correction)?;
    let without_mu = correct_path(
        robot,
        &path,
        &CorrectionSettings { method: CorrectionMethod::FixedSingularAxis, ..correction },
    )?;
    let feed = segment.feed(program, settings.default_feed);
    Ok(Some(Featured {
        first_line: segment.first_line,
        last_line: segment.last_line,
        path,
        feed,
        tool_radius: program.operations[segment.operation].tool_radius(),
        with_mu,
        without_mu,
        eps_threshold: settings.correction.eps_threshold,
    }))
}

/// The featured stretch's motions: before the correction at the programmed feed (when it can
/// be sampled at all), after it at the programmed feed, and after it at the scheduled feed.
struct Motions {
    before: Option<MotionRun<PassiveLimb>>,
    after: MotionRun<PassiveLimb>,
    scheduled: MotionRun<PassiveLimb>,
    cycle_constant: f64,
    cycle_scheduled: f64,
}

fn motions(
    robot: &TriMule,
    f: &Featured,
    settings: &CamSettings,
) -> Result<Motions, Box<dyn std::error::Error>> {
    let periods: Periods = settings.periods;
    let constant = |path: &ToolPath| -> Result<MotionRun<PassiveLimb>, Box<dyn std::error::Error>> {
        let arc = ArcLength::new(path.tip_spline())?;
        let profile = Trapezoid::try_new(arc.length(), f.feed, settings.path_accel)?;
        Ok(run_motion(robot, path, &arc, &profile, periods)?)
    };
    let before = constant(&f.path).ok();
    let after = constant(&f.with_mu.path)?;
    let arc = ArcLength::new(f.with_mu.path.tip_spline())?;
    let schedule_settings =
        ScheduleSettings { feed: f.feed, path_accel: settings.path_accel, ..settings.schedule };
    let (schedule, _) = schedule_feed(robot, &f.with_mu.path, &arc, &schedule_settings)?;
    let scheduled = run_motion(robot, &f.with_mu.path, &arc, &schedule, periods)?;
    let end = |m: &MotionRun<PassiveLimb>| m.trajectory.samples.last().map_or(0.0, |s| s.t);
    Ok(Motions {
        cycle_constant: end(&after),
        cycle_scheduled: end(&scheduled),
        before,
        after,
        scheduled,
    })
}

#[allow(clippy::too_many_arguments)]
fn page(
    robot: &TriMule,
    name: &str,
    program: &ClProgram,
    placement: &Placement,
    check: &ProgramCheck,
    featured: Option<&Featured>,
    motions: Option<&Motions>,
    config: &trimule::RobotConfig,
) -> Result<String, Box<dyn std::error::Error>> {
    let moves: Vec<_> = check.operations.iter().flat_map(|o| &o.moves).collect();
    let count =
        |f: &dyn Fn(&trimule::MoveCheck) -> usize| moves.iter().map(|m| f(m)).sum::<usize>();
    let mut rows = Vec::new();
    let mut row = |quantity: &str, value: String, note: &str| {
        rows.push(SummaryRow {
            quantity: quantity.into(),
            value,
            reference: String::new(),
            note: note.into(),
        });
    };
    row("file", name.into(), "");
    row(
        "CL points, operations, moves",
        format!("{}, {}, {}", program.points.len(), check.operations.len(), moves.len()),
        "",
    );
    row("placement", placement.describe(), "[1]");
    let domain_lines: Vec<String> = moves
        .iter()
        .flat_map(|m| &m.domains)
        .take(12)
        .map(|d| {
            if d.first_line == d.last_line {
                d.first_line.to_string()
            } else {
                format!("{}-{}", d.first_line, d.last_line)
            }
        })
        .collect();
    row(
        "singular domains (lines)",
        format!("{} ({})", count(&|m| m.domains.len()), domain_lines.join(", ")),
        "",
    );
    row("points out of reach", count(&|m| m.unreachable.len()).to_string(), "");
    row(
        "points outside the task workspace (warning)",
        count(&|m| m.outside_workspace.len()).to_string(),
        "[2]",
    );
    row("joint jumps at the programmed feed", count(&|m| m.jumps.len()).to_string(), "");
    row(
        "moves over joint limits at the programmed feed",
        moves
            .iter()
            .filter(|m| m.limits.as_ref().is_some_and(|l| l.samples_in_violation > 0))
            .count()
            .to_string(),
        "",
    );
    let mut figures = Vec::new();
    let mut notes = vec![
        "Given by --workpiece-rotation and --workpiece-offset, the robot configuration's [workpiece], or automatic: the mean CAM axis turned onto +z0 and the bounding box centred on the task workspace.".to_owned(),
        "Our reading of Table 2: a cylinder for the wrist centre P; outside it the legs are still within their stroke.".to_owned(),
    ];
    if let (Some(f), Some(m)) = (featured, motions) {
        notes.push(format!(
            "The figures show lines {}-{}: the first stretch with a singular domain, or the longest when there is none.",
            f.first_line, f.last_line
        ));
        row(
            "featured stretch",
            format!("lines {}-{}, feed {:.2} mm/s", f.first_line, f.last_line, f.feed),
            "[3]",
        );
        row(
            "its min eps before / after, rad",
            format!("{:.3e} / {:.3e}", f.with_mu.min_eps_before(), f.with_mu.min_eps_after()),
            "",
        );
        if let Some(first) = f.with_mu.rotations.first() {
            row(
                "mu at u_d, eps_w used, rad",
                format!("{:.4}, {:.4e}", first.mu, f.with_mu.rotation_used()),
                "",
            );
            if let Some(r) = f.tool_radius {
                row(
                    "surface error (Eq. 36), with mu / mu = 0, um",
                    format!(
                        "{:.3} / {:.3} (r = {r} mm)",
                        1e3 * surface_error(r, f.with_mu.rotation_used()),
                        1e3 * surface_error(r, f.without_mu.rotation_used())
                    ),
                    "",
                );
            }
            let pass =
                Pass { u_d: f.with_mu.domains[0].u_d, span: (first.span.u_a, first.span.u_b) };
            let d = &f.with_mu.domains[0];
            let margin = (d.u_g - d.u_f).max(0.002) * 4.0;
            figures.push(Figure {
                id: "fig7".into(),
                caption: "Fig. 7: the angle between the tool axis and the singular axis along the featured stretch, before and after the correction, with mu and with mu = 0.".into(),
                svg: fig7(
                    &ConeAngles {
                        before: &f.with_mu.samples_before,
                        with_mu: &f.with_mu.samples_after,
                        without_mu: &f.without_mu.samples_after,
                        threshold: f.eps_threshold,
                    },
                    ((d.u_f - margin).max(0.0), (d.u_g + margin).min(1.0)),
                )?,
            });
            push_motion_figures(&mut figures, m, Some(&pass))?;
        } else {
            push_motion_figures(&mut figures, m, None)?;
        }
        row(
            "its cycle time, programmed feed / scheduled, s",
            format!("{:.2} / {:.2}", m.cycle_constant, m.cycle_scheduled),
            "",
        );
        row(
            "its samples over a joint limit, programmed feed / scheduled",
            format!(
                "{} / {}",
                m.after.limits.samples_in_violation, m.scheduled.limits.samples_in_violation
            ),
            "",
        );
    }
    figures.push(Figure {
        id: "fig10".into(),
        caption:
            "Fig. 10: mu over the task workspace (our reading of Table 2), on its section x0 = 0."
                .into(),
        svg: fig10(robot)?,
    });
    let runs: Vec<Run<'_>> = motions.map_or_else(Vec::new, runs);
    let (domains, rotations) =
        featured.map_or((&[][..], &[][..]), |f| (&f.with_mu.domains[..], &f.with_mu.rotations[..]));
    let model = Report {
        title: format!("trimule report: {name}"),
        intro: vec![format!(
            "What the robot makes of {name}: the check of every move, then one stretch corrected and planned in detail."
        )],
        summary: Summary { reference: None, rows, notes },
        figures,
        eps_threshold: featured
            .map_or(CorrectionSettings::default().eps_threshold, |f| f.eps_threshold),
        domains,
        rotations,
        motions: runs,
        robot_toml: config.to_toml_string(),
    };
    Ok(render(&model))
}

fn runs(m: &Motions) -> Vec<Run<'_>> {
    let mut runs = Vec::new();
    if let Some(before) = &m.before {
        runs.push(Run { label: "before the correction, programmed feed".into(), motion: before });
    }
    runs.push(Run { label: "after the correction, programmed feed".into(), motion: &m.after });
    runs.push(Run {
        label: "after the correction, feed scheduled within the joint limits".into(),
        motion: &m.scheduled,
    });
    runs
}

fn push_motion_figures(
    figures: &mut Vec<Figure>,
    m: &Motions,
    pass: Option<&Pass>,
) -> Result<(), Box<dyn std::error::Error>> {
    let runs = runs(m);
    figures.push(Figure {
        id: "fig8".into(),
        caption: "Fig. 8: legs q1-q3 and the C axis against time along the featured stretch."
            .into(),
        svg: fig8(&runs, pass)?,
    });
    figures.push(Figure {
        id: "fig9".into(),
        caption:
            "Fig. 9: distance from the simulated tool tip to the path along the featured stretch."
                .into(),
        svg: fig9(&runs, pass)?,
    });
    Ok(())
}
