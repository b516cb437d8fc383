//! `trimule report`: a CAM file's check, its correction and its motion as one HTML page.

use std::path::PathBuf;
use std::process::ExitCode;

use miette::{Result, miette};
use trimule::cam::{ProgramCheck, StretchStudy};
use trimule::formats::ClProgram;
use trimule::path::{CorrectionSettings, surface_error};
use trimule::robot::trimule::PassiveLimb;
use trimule::{CamJob, TriMule};

use super::cam::{CamArgs, Placement};
use crate::global::Global;
use crate::html::{Figure, Report, Summary, SummaryRow, render};
use crate::io::{robot_config, write_file};
use crate::plots::{ConeAngles, Pass, Run, fig7, fig8, fig9, fig10};
use crate::progress::Steps;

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

pub(crate) fn run(global: &Global, args: &Args) -> Result<ExitCode> {
    let config = robot_config(global)?;
    let job = args.cam.job(global, config.clone())?;
    let (_, program, placement) = args.cam.read(&job)?;
    let check = job.check(global.quiet, &program, &placement)?;
    let steps = Steps::new(global.quiet, 3);
    let study = steps
        .step("correcting and planning the featured stretch", || {
            CamJob::new(&job.robot, &program, &placement.frame, &job.settings).study()
        })
        .map_err(|e| miette!("{}: {e}", job.input.name))?;
    let html = steps.step("drawing", || {
        page(&job.robot, &job.input.name, &program, &placement, &check, study.as_ref(), &config)
    })?;
    steps.step("writing", || write_file(&args.output, &html))?;
    drop(steps);
    eprintln!("wrote {}", args.output.display());
    Ok(ExitCode::SUCCESS)
}

#[allow(clippy::too_many_arguments)]
fn page(
    robot: &TriMule,
    name: &str,
    program: &ClProgram,
    placement: &Placement,
    check: &ProgramCheck,
    study: Option<&StretchStudy<PassiveLimb>>,
    config: &trimule::RobotConfig,
) -> miette::Result<String> {
    let moves: Vec<_> = check.operations.iter().flat_map(|o| &o.moves).collect();
    let count =
        |f: &dyn Fn(&trimule::cam::MoveCheck) -> usize| moves.iter().map(|m| f(m)).sum::<usize>();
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
    for n in &placement.notes {
        row("placement note", n.clone(), "");
    }
    let curves: Vec<String> = program
        .operations
        .iter()
        .flat_map(|o| &o.moves)
        .flat_map(|m| &m.curves)
        .map(|c| format!("line {} ({} points)", c.line, c.points.len()))
        .collect();
    if !curves.is_empty() {
        row(
            "NURBS curves, sampled into points",
            format!("{}: {}", curves.len(), curves.join(", ")),
            "",
        );
    }
    let feeds = moves.iter().filter(|m| m.points > 1);
    let (lo, hi) = feeds.clone().fold((f64::INFINITY, 0.0f64), |(lo, hi), m| {
        (lo.min(m.lowest_feed_mm_s), hi.max(m.feed_mm_s))
    });
    if hi > 0.0 {
        let defaulted: usize = feeds.map(|m| m.default_feed_lines.len()).sum();
        row(
            "programmed feeds",
            format!(
                "{}{}",
                super::words::feed_range(lo, hi),
                if defaulted > 0 {
                    format!("; the default feed on {defaulted} lines without one")
                } else {
                    String::new()
                }
            ),
            "",
        );
    }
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
        moves.iter().filter(|m| m.over_limits_at_programmed_feed()).count().to_string(),
        "",
    );
    let fit_tip = moves.iter().map(|m| m.fit_deviation.tip_mm).fold(0.0, f64::max);
    let fit_axis = moves.iter().map(|m| m.fit_deviation.axis_rad).fold(0.0, f64::max);
    row(
        "fit deviation from the programmed path, largest, mm / rad",
        format!("{fit_tip:.4} / {fit_axis:.2e}"),
        "[3]",
    );
    row(
        "moves whose fit leaves the programmed path's tolerance",
        moves.iter().filter(|m| !m.fit_within_tolerance).count().to_string(),
        "",
    );
    let mut figures = Vec::new();
    let mut notes = vec![
        "Given by --workpiece-rotation and --workpiece-offset, the file's $$ trimule placement comment (written by fix), the robot configuration's [workpiece], or automatic: the mean CAM axis turned onto +z0, the bounding box centred on the task workspace, turned or tilted if need be to keep every point 5 degrees from the singular axis.".to_owned(),
        "Our reading of Table 2: a cylinder for the wrist centre P; outside it the legs are still within their stroke.".to_owned(),
        "The programmed path is the CL data: straight lines between GOTOs and CIRCLE arcs, the tool axis turned by slerp along each; the fit deviation is the fitted spline's distance from it, every deviation below is measured against it too.".to_owned(),
    ];
    if let Some(f) = study {
        notes.push(format!(
            "The figures show lines {}-{}: the first stretch with a singular domain, or the longest when there is none.",
            f.first_line, f.last_line
        ));
        row(
            "featured stretch",
            format!(
                "lines {}-{}, {:.1} mm programmed, feed {:.2} mm/s, fit deviation {:.4} mm / {:.2e} rad",
                f.first_line,
                f.last_line,
                f.path.programmed().length(),
                f.feed,
                f.fit_deviation.tip_mm,
                f.fit_deviation.axis_rad
            ),
            "[4]",
        );
        row(
            "its min eps before / after, rad",
            format!("{:.3e} / {:.3e}", f.with_mu.min_eps_before(), f.with_mu.min_eps_after()),
            "",
        );
        if let Some(first) = f.with_mu.rotations.first() {
            row(
                "mu at u_d, eps_w used, rad",
                format!("{:.4}, {:.4e}", first.mu, f.with_mu.max_axis_change()),
                "",
            );
            if let Some(r) = f.tool_radius {
                row(
                    "surface error (Eq. 36), with mu / mu = 0, um",
                    format!(
                        "{:.3} / {:.3} (r = {r} mm)",
                        1e3 * surface_error(r, f.with_mu.max_axis_change()),
                        1e3 * surface_error(r, f.without_mu.max_axis_change())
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
            push_motion_figures(&mut figures, f, Some(&pass))?;
        } else {
            push_motion_figures(&mut figures, f, None)?;
        }
        row(
            "its cycle time, programmed feed / scheduled, s",
            format!("{:.2} / {:.2}", f.after.cycle_time(), f.scheduled.cycle_time()),
            "",
        );
        row(
            "its samples over a joint limit, programmed feed / scheduled",
            format!(
                "{} / {}",
                f.after.limits.samples_in_violation, f.scheduled.limits.samples_in_violation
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
    let runs: Vec<Run<'_>> = study.map_or_else(Vec::new, runs);
    let (domains, rotations) =
        study.map_or((&[][..], &[][..]), |f| (&f.with_mu.domains[..], &f.with_mu.rotations[..]));
    let model = Report {
        title: format!("trimule report: {name}"),
        intro: vec![format!(
            "What the robot makes of {name}: the check of every move, then one stretch corrected and planned in detail."
        )],
        summary: Summary { reference: None, rows, notes },
        figures,
        eps_threshold: study
            .map_or(CorrectionSettings::default().eps_threshold, |f| f.eps_threshold),
        domains,
        rotations,
        motions: runs,
        robot_toml: config.to_toml_string(),
    };
    Ok(render(&model))
}

fn runs(m: &StretchStudy<PassiveLimb>) -> Vec<Run<'_>> {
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
    m: &StretchStudy<PassiveLimb>,
    pass: Option<&Pass>,
) -> Result<()> {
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
            "Fig. 9: distance from the simulated tool tip to the programmed path along the featured stretch."
                .into(),
        svg: fig9(&runs, pass)?,
    });
    Ok(())
}
