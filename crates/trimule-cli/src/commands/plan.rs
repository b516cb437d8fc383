//! `trimule plan`: a CAM file as joint motion the robot can follow.

use std::fmt::Write as _;
use std::ops::ControlFlow;
use std::process::ExitCode;

use miette::{Result, miette};
use trimule::CamJob;
use trimule::Robot as _;
use trimule::cam::{
    ATTENTION_LISTED, BlockSummary, CamError, DomainFinding, Placement, PlanSummary, PlanWindow,
    PlannedMove, plan_json,
};
use trimule::formats::JointProgram;
use trimule::math::{Mm, Sig};

use super::cam::{CamArgs, OutputFormat, cam_error, placement_lines};
use super::words::{Words, count, feed_range, line_list, mm_min, programmed_mm};
use crate::exit;
use crate::global::Global;
use crate::io::{MotionArgs, MotionWriter, json_text, machine, thousands, write_stdout, wrote};
use crate::outputs::Outputs;
use crate::progress::Stretches;
use crate::stderr::{say, say_raw};

/// Plan the joint motion of a cutter-location file: every singular domain corrected (Sec. 3),
/// the feed of every move scheduled within every joint's speed and acceleration limits from
/// its programmed feed (TOPP-RA), the moves joined by joint-space rapids, sampled at the
/// control period.
///
/// Writes the joint NC program (--program) and the trajectory as CSV (--trajectory), and
/// prints a summary: per move its programmed length, cycle time, programmed and lowest feed,
/// corrections, the fit deviation from the programmed path and (--simulate) the simulated
/// tool's deviation from it; the peak of every joint against its limit. Every move keeps to the feed in force at each point
/// (a FEDRAT holds from the next GOTO on); the default feed only where the file gives none.
/// The "wrote ..." lines go to standard error. A singular domain the correction cannot clear
/// (it would need more than --max-rotation) is named and left, every other one corrected; a
/// stretch it makes impossible to move through is left out of the motion.
///
/// Every planned sample is checked before anything is written: legs within their stroke,
/// joints finite, every joint within its speed and acceleration limits (the model's C and A
/// axes turn freely, so they have no range to check). The outputs are written together,
/// each to a temporary file renamed into place once all are complete and every sample has
/// passed; a run that writes nothing leaves the files already there as they were.
///
/// The motion is planned and written a window at a time, 32 stretches side by side on every
/// thread (--threads), the same windows and so the same files for any number of threads:
/// while one window is planned, the one before is joined, checked and written to the
/// temporary files and dropped, so memory is bounded by two windows' samples, not by the
/// program's length. The joint program's blocks are merged window by window, each window
/// within --program-tolerance or less where one of its moves needs less to keep its
/// tolerance; no block spans two windows.
///
/// Exit status: 0 when the motion is safe to run, complete and written. 3 when the robot
/// cannot run the program as planned: (a) a singular domain left or a stretch left out, every
/// sample within reach and limits: the files are written, their header says what is missing,
/// and the summary names it; (b) a CAM point out of reach (found before anything is
/// sampled), a planned sample beyond the stroke or over a joint limit, or a stretch that
/// cannot be scheduled: nothing is written; (c) a move that leaves the tolerance of the
/// programmed path even slowed: the files are written, their header names it. 1 when the file cannot be read or written, an
/// option is out of its range, or the work would exceed --max-samples.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Example:\n  trimule plan part.cls --program part.nc --trajectory part-joints.csv --simulate"
)]
pub(crate) struct Args {
    #[command(flatten)]
    cam: CamArgs,
    #[command(flatten)]
    motion: MotionArgs,
    /// Run the full 1 ms machining-error simulation of every move (forward kinematics of the
    /// interpolated joints, the nearest point found along the spline) for the deviation from
    /// the programmed path, rather than its quicker upper bound.
    #[arg(long)]
    simulate: bool,
    /// Output of the summary.
    #[arg(long, value_enum, default_value_t = OutputFormat::Text)]
    format: OutputFormat,
}

pub(crate) fn run(global: &Global, args: &Args) -> Result<ExitCode> {
    // The joint program's blocks leave the samples by up to --program-tolerance per joint:
    // what that makes at the tip counts against each move's tolerance, window by window.
    let settings = args.motion.program_settings()?;
    args.motion.refuse_clashes(&args.cam.inputs(global), &[])?;
    args.motion.validate(args.cam.period)?;
    let job = args.cam.job(global, machine(global)?)?;
    let placed = args.cam.read(&job)?;
    let (name, placement) = (&job.input.name, &placed.placement);
    let blocks = args.motion.program.as_ref().map(|_| &settings);
    // Each window of the plan is written to the temporary files as it comes, and dropped.
    let mut writer = MotionWriter::new(&args.motion, &job.machine, &settings)?;
    let mut failed = None;
    let bar = Stretches::new(global.quiet, "planning");
    let planned = CamJob::new(&job.machine, &placed.program, &placement.frame, &job.settings)
        .with_progress(&bar)
        .plan_streamed(args.simulate, blocks, &mut |window: &PlanWindow<'_>| match writer.write(
            window.samples,
            window.carried,
            window.blocks,
        ) {
            Ok(()) => ControlFlow::Continue(()),
            Err(e) => {
                failed = Some(e);
                ControlFlow::Break(())
            }
        });
    drop(bar);
    if let Some(e) = failed {
        return Err(e);
    }
    let plan = match planned {
        Ok(plan) => plan,
        // A cap on the work is the run's settings, not the robot's reach.
        Err(e @ CamError::TooMuchWork { .. }) => return Err(cam_error(name, &e)),
        Err(e) => {
            // The file read well: what fails now is the robot, which cannot run it as planned.
            say!("{:?}", miette!("{name}: {e}; nothing written"));
            return Ok(ExitCode::from(exit::PROBLEMS));
        }
    };
    let words = Words::new(job.machine.machine());
    let text = match args.format {
        OutputFormat::Text => text_summary(name, placement, &plan, &words, global.verbose),
        OutputFormat::Json => json_text(&plan_json(name, placement, &plan, words.machine()))?,
    };
    // With the program or the trajectory on standard output, the summary goes to standard error.
    let summary = |text: &str| {
        if args.motion.to_stdout() {
            say_raw!("{text}");
            Ok(())
        } else {
            write_stdout(text)
        }
    };
    if !plan.is_safe() {
        // The temporary files go with the writer: nothing is written.
        drop(writer);
        summary(&text)?;
        say_raw!("{}", unsafe_report(name, &plan, &words));
        return Ok(ExitCode::from(exit::PROBLEMS));
    }
    if let Some(merged) = &plan.blocks {
        warn_lowered(name, merged);
    }
    let about = plan.program_about(name, placement, args.cam.period);
    let program = JointProgram::new(job.machine.machine(), &settings);
    let configuration = job.machine.config().to_toml_string();
    let header = plan.program_header(&program, name, placement, args.cam.period, &configuration);
    let mut outputs = Outputs::default();
    writer.stage(&mut outputs, &about, &header, args.cam.period)?;
    outputs.commit()?;
    args.motion.written().for_each(|path| wrote(path));
    summary(&text)?;
    if plan.is_clean() {
        Ok(ExitCode::SUCCESS)
    } else {
        for line in plan.shortfalls() {
            say!("{name}: {line}");
        }
        Ok(ExitCode::from(exit::PROBLEMS))
    }
}

/// Says on standard error when the joint program's blocks had to be merged within less than
/// --program-tolerance to hold the tip tolerance ([`BlockSummary::merged_within`]).
fn warn_lowered(name: &str, merged: &BlockSummary) {
    if merged.lowest < merged.asked {
        let lowered = if merged.lowest == merged.highest {
            Sig(merged.lowest).to_string()
        } else {
            format!("{} to {}", Sig(merged.lowest), Sig(merged.highest))
        };
        say!(
            "{name}: joint program blocks merged within {lowered} mm or degrees, not --program-tolerance {}: its blocks would take the tip beyond the tolerance",
            merged.asked
        );
    }
}

/// The lowest planned feed away from the ramps, and where and why the joint limits hold the
/// tool below the programmed feed: "lowest planned 38 mm/min at line 212 (C axis
/// acceleration)", or "comes to rest at line 212 (C axis acceleration)".
fn lowest_feed(m: &PlannedMove, words: &Words<'_>) -> String {
    let slowed = m.min_feed_mm_s < m.feeds.lowest() * m.feed_scale * (1.0 - 1e-9);
    match m.slowest.filter(|_| slowed) {
        None => format!("lowest planned {} mm/min", mm_min(m.min_feed_mm_s)),
        Some(at) if m.min_feed_mm_s == 0.0 => {
            format!("comes to rest at line {} ({})", at.line, words.limit_label(at.joint, at.kind))
        }
        Some(at) => format!(
            "lowest planned {} mm/min at line {} ({})",
            mm_min(m.min_feed_mm_s),
            at.line,
            words.limit_label(at.joint, at.kind)
        ),
    }
}

/// Why a plan is not safe to run, by time and lines: samples beyond the stroke, and the
/// joint limits.
fn unsafe_report(name: &str, plan: &PlanSummary, words: &Words<'_>) -> String {
    let mut out = String::new();
    if plan.samples_out_of_reach > 0 {
        let _ = writeln!(
            out,
            "{name}: {} out of the robot's reach:",
            count(plan.samples_out_of_reach, "planned sample is", "planned samples are")
        );
        for f in &plan.out_of_reach {
            let _ = writeln!(
                out,
                "  t = {} s (lines {}-{}): {}",
                Sig(f.t),
                f.lines.0,
                f.lines.1,
                f.problem
            );
        }
        if plan.samples_out_of_reach > plan.out_of_reach.len() {
            let _ = writeln!(
                out,
                "  and {} more",
                thousands(plan.samples_out_of_reach - plan.out_of_reach.len())
            );
        }
    }
    if plan.limits.samples_in_violation > 0 {
        let first = plan.limits.violations.first();
        let _ = writeln!(
            out,
            "{name}: {} over a joint limit{}",
            count(plan.limits.samples_in_violation, "planned sample is", "planned samples are"),
            first.map_or_else(String::new, |v| format!(
                " (first at t = {} s, {}: {})",
                Sig(v.t),
                where_in_program(plan, v.t),
                words.violation(v)
            ))
        );
    }
    let _ = writeln!(out, "{name}: not safe to run; nothing written");
    out
}

/// The lines of the stretch under way at `t`, or of the one the joint rapid under way leads to.
fn where_in_program(plan: &PlanSummary, t: f64) -> String {
    match plan.moves.iter().find(|m| t <= m.end_t) {
        Some(m) if t >= m.start_t => format!("lines {}-{}", m.first_line, m.last_line),
        Some(m) => format!("the joint rapid to lines {}-{}", m.first_line, m.last_line),
        None => "the last joint rapid".to_owned(),
    }
}

/// The summary's lines of planned stretch `k`: its length, time, feeds, corrections and
/// deviations, its notes and the singular domains it leaves.
fn move_summary(out: &mut String, plan: &PlanSummary, k: usize, words: &Words<'_>) {
    let m = &plan.moves[k];
    let blocks = plan.blocks.as_ref().map_or_else(String::new, |b| {
        format!(", {} mm more by the joint program's blocks", Mm(b.deviation[k]))
    });
    let deviation = format!(
        ", deviation from the programmed path {} mm (every {} ms){blocks}",
        Mm(m.max_deviation_mm),
        1e3 * m.deviation_period_s
    );
    let slowed = if m.feed_scale < 1.0 {
        // Below a thousandth (the slowest is 1e-4) three decimals would read as none.
        let scale = m.feed_scale;
        let scale = if scale >= 1e-3 { format!("{scale:.3}") } else { format!("{scale:.1e}") };
        format!(", slowed to {scale} of the feed to hold the tolerance")
    } else {
        String::new()
    };
    let off = if plan.move_within_tolerance(k) {
        String::new()
    } else {
        format!(", OUTSIDE the tolerance: {}", plan.tolerance_breaches(k).join("; "))
    };
    let corrected = if m.domains_corrected > 0 {
        format!(", {} corrected", count(m.domains_corrected, "singular domain", "singular domains"))
    } else {
        String::new()
    };
    let _ = writeln!(
        out,
        "  lines {}-{}: {} mm programmed in {:.2} s, programmed feed {}, {}{corrected}, fit deviation {} mm{deviation}{slowed}{off}",
        m.first_line,
        m.last_line,
        programmed_mm(m.length_mm),
        m.end_t - m.start_t,
        feed_range(m.feeds.lowest(), m.feeds.highest()),
        lowest_feed(m, words),
        Mm(m.fit_deviation.tip_mm)
    );
    if !m.default_feed_lines.is_empty() {
        let _ = writeln!(
            out,
            "    note: no feed per minute in the file for {}: planned at the default feed",
            line_list(&m.default_feed_lines)
        );
    }
    for d in &m.domains_left {
        let _ = writeln!(
            out,
            "    singular domain left uncorrected: lines {}-{}, min eps {} rad{}",
            d.first_line,
            d.last_line,
            Sig(d.eps_min),
            d.hole_note().map_or_else(String::new, |note| format!("; {note}"))
        );
    }
}

/// The plan in words: every stretch when `verbose` or when there are few, else those that
/// need attention ([`PlanSummary::attention`]); then the whole motion.
fn text_summary(
    name: &str,
    placement: &Placement,
    plan: &PlanSummary,
    words: &Words<'_>,
    verbose: bool,
) -> String {
    let mut out = String::new();
    let _ = write!(out, "{name}: {}", placement_lines(placement, ""));
    if plan.moves.len() > ATTENTION_LISTED && !verbose {
        // Only the stretches that need attention, the worst first, and a count of the rest.
        let list = plan.attention(None);
        if !list.is_empty() {
            out.push_str("  the stretches that need attention, the worst first:\n");
        }
        for a in list.iter().take(ATTENTION_LISTED) {
            move_summary(&mut out, plan, a.index, words);
        }
        let rest = list.len().saturating_sub(ATTENTION_LISTED);
        let _ = writeln!(
            out,
            "  ... {}{} as programmed; --verbose lists every stretch",
            if rest > 0 {
                format!("{} more need attention, ", thousands(rest))
            } else {
                String::new()
            },
            count(plan.moves.len() - list.len(), "stretch runs", "stretches run"),
        );
    } else {
        for k in 0..plan.moves.len() {
            move_summary(&mut out, plan, k, words);
        }
    }
    for n in &plan.not_planned {
        let _ = writeln!(
            out,
            "  lines {}-{}: NOT PLANNED: {} ({}); the rapids go around it{}",
            n.first_line,
            n.last_line,
            count(
                n.domains_left.len(),
                "singular domain could not be cleared",
                "singular domains could not be cleared"
            ),
            n.reason,
            n.domains_left
                .iter()
                .find_map(DomainFinding::hole_note)
                .map_or_else(String::new, |note| format!("; {note}"))
        );
    }
    for note in plan.spindle_notes() {
        let _ = writeln!(out, "  {note}");
    }
    let peaks: Vec<String> = plan
        .limits
        .peaks
        .iter()
        .map(|p| {
            let jerk = p.jerk_limit.map(|l| format!(", jerk {:.0} %", 100.0 * p.jerk / l));
            format!(
                "{} speed {:.0} %, acceleration {:.0} %{}",
                words.joint_label(p.joint),
                100.0 * p.speed / p.speed_limit,
                100.0 * p.accel / p.accel_limit,
                jerk.unwrap_or_default()
            )
        })
        .collect();
    // With jerk limits, the cycle time within the speed and acceleration limits alone beside.
    let accel_only = plan
        .accel_only_s
        .map(|t| format!(" (jerk-limited; {t:.2} s within speed and acceleration alone)"));
    let dwells = if plan.dwell_s > 0.0 {
        format!(" ({:.2} s of it standing still in dwells)", plan.dwell_s)
    } else {
        String::new()
    };
    let _ = writeln!(
        out,
        "{}, {}, {}, cycle time {:.2} s{}{dwells}; highest use of each joint's limits: {}; samples over a limit: {}; samples out of reach: {}",
        count(plan.moves.len(), "move", "moves"),
        count(plan.rapids, "joint rapid", "joint rapids"),
        count(plan.sample_count, "sample", "samples"),
        plan.duration_s,
        accel_only.unwrap_or_default(),
        peaks.join("; "),
        plan.limits.samples_in_violation,
        plan.samples_out_of_reach
    );
    out
}
