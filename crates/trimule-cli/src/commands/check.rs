//! `trimule check`: what a CAM file asks of the robot.

use std::fmt::Write as _;
use std::process::ExitCode;

use miette::{IntoDiagnostic, Result};
use serde_json::json;
use trimule::cam::{MoveCheck, ProgramCheck};

use super::cam::{CamArgs, OutputFormat, Placement};
use crate::exit;
use crate::global::Global;
use crate::io::{robot_config, write_stdout};

/// Check a cutter-location file against the robot, per operation and per continuous cutting
/// move (between RAPIDs): singular domains (Eq. 29: lines, u range, min eps), joint jumps and
/// joint-limit violations at the programmed feed, and points out of reach (beyond the leg
/// stroke, exactly singular); points whose wrist centre leaves the task workspace are listed as
/// warnings.
///
/// Exit status: 0 when nothing was found, 3 when problems were found, 1 when the file
/// cannot be read or parsed.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  trimule check part.cls\n  trimule check part.cls --format json\n  trimule check path.csv --workpiece-rotation -1,0,0,0,1,0,0,0,-1 --workpiece-offset 0,0,1350"
)]
pub(crate) struct Args {
    #[command(flatten)]
    cam: CamArgs,
    /// Output: a report for people or one JSON object.
    #[arg(long, value_enum, default_value_t = OutputFormat::Text)]
    format: OutputFormat,
}

pub(crate) fn run(global: &Global, args: &Args) -> Result<ExitCode> {
    let job = args.cam.job(robot_config(global)?)?;
    let (_, program) = job.parse(args.cam.chord_tolerance)?;
    let placement = args.cam.placement(&job, &program)?;
    let check = job.check(global.quiet, &program, &placement)?;
    let text = match args.format {
        OutputFormat::Text => {
            text_report(&job.input.name, program.points.len(), &placement, &check)
        }
        OutputFormat::Json => {
            let mut t =
                serde_json::to_string_pretty(&json_report(&job.input.name, &placement, &check))
                    .into_diagnostic()?;
            t.push('\n');
            t
        }
    };
    write_stdout(&text)?;
    Ok(if check.is_clean() { ExitCode::SUCCESS } else { ExitCode::from(exit::PROBLEMS) })
}

/// Counts over the whole program.
struct Totals {
    domains: usize,
    unreachable: usize,
    outside: usize,
    jumps: usize,
    over_limits: usize,
    unsampled: usize,
}

fn totals(check: &ProgramCheck) -> Totals {
    let moves = || check.operations.iter().flat_map(|o| &o.moves);
    Totals {
        domains: moves().map(|m| m.domains.len()).sum(),
        unreachable: moves().map(|m| m.unreachable.len()).sum(),
        outside: moves().map(|m| m.outside_workspace.len()).sum(),
        jumps: moves().map(|m| m.jumps.len()).sum(),
        over_limits: moves()
            .filter(|m| m.limits.as_ref().is_some_and(|l| l.samples_in_violation > 0))
            .count(),
        unsampled: moves().filter(|m| m.limits.is_none()).count(),
    }
}

/// At most this many findings of one kind are listed per move; the rest are counted.
const LISTED: usize = 10;

fn text_report(name: &str, points: usize, placement: &Placement, check: &ProgramCheck) -> String {
    let mut out = String::new();
    let moves: usize = check.operations.iter().map(|o| o.moves.len()).sum();
    let _ = writeln!(
        out,
        "{name}: {points} CL points, {} operations, {moves} moves",
        check.operations.len()
    );
    let _ = writeln!(out, "placement {}", placement.describe());
    for op in &check.operations {
        let radius = op
            .tool_radius
            .map_or_else(|| "no TLDATA".to_owned(), |r| format!("tool radius {r} mm"));
        let _ = writeln!(
            out,
            "\noperation {} (line {}), {radius}",
            op.name.as_deref().unwrap_or("(unnamed)"),
            op.line
        );
        for m in &op.moves {
            move_report(&mut out, m);
        }
    }
    let t = totals(check);
    let _ = writeln!(
        out,
        "\n{}: {} singular domains, {} points out of reach, {} joint jumps, {} moves over joint limits at the programmed feed{}; {} points outside the task workspace (a warning)",
        if check.is_clean() { "clean" } else { "problems found" },
        t.domains,
        t.unreachable,
        t.jumps,
        t.over_limits,
        if t.unsampled > 0 {
            format!(", {} moves not sampled", t.unsampled)
        } else {
            String::new()
        },
        t.outside
    );
    if t.domains > 0 {
        let _ = writeln!(
            out,
            "`trimule fix` corrects the singular domains; `trimule plan` schedules the feed within the joint limits."
        );
    }
    out
}

fn move_report(out: &mut String, m: &MoveCheck) {
    let verdict = if m.has_problems() { "" } else { ": ok" };
    let _ = writeln!(
        out,
        "  move {} lines {}-{} ({} points, {:.1} mm, feed {:.2} mm/s){verdict}",
        m.move_index + 1,
        m.first_line,
        m.last_line,
        m.points,
        m.length_mm,
        m.feed_mm_s
    );
    for d in m.domains.iter().take(LISTED) {
        let _ = writeln!(
            out,
            "    singular domain: lines {}-{}, u {:.5}-{:.5}, min eps {:.3e} rad",
            d.first_line, d.last_line, d.u_f, d.u_g, d.eps_min
        );
    }
    for u in m.unreachable.iter().take(LISTED) {
        let _ = writeln!(out, "    out of reach: line {}: {}", u.line, u.problem);
    }
    for u in m.outside_workspace.iter().take(LISTED.min(3)) {
        let _ = writeln!(out, "    warning: line {}: {}", u.line, u.problem);
    }
    if m.outside_workspace.len() > LISTED.min(3) {
        let _ = writeln!(
            out,
            "    ... {} more points outside the task workspace",
            m.outside_workspace.len() - LISTED.min(3)
        );
    }
    for j in m.jumps.iter().take(LISTED) {
        let _ = writeln!(
            out,
            "    joint jump: line {}: {} changes by {:.4} in one period",
            j.line, j.joint, j.delta
        );
    }
    for (kind, count) in [
        ("singular domains", m.domains.len()),
        ("points out of reach", m.unreachable.len()),
        ("joint jumps", m.jumps.len()),
    ] {
        if count > LISTED {
            let _ = writeln!(out, "    ... {} more {kind}", count - LISTED);
        }
    }
    match &m.limits {
        Some(l) if l.samples_in_violation > 0 => {
            let worst: Vec<String> = l
                .peaks
                .iter()
                .filter(|p| p.ratio() > 1.0)
                .map(|p| format!("{} {:.1}x", p.joint, p.ratio()))
                .collect();
            let _ = writeln!(
                out,
                "    joint limits at the programmed feed: {} of {} samples over (first near line {}); peak / limit: {}",
                l.samples_in_violation,
                l.samples,
                l.first_violation_line.map_or_else(|| "?".into(), |v| v.to_string()),
                worst.join(", ")
            );
        }
        _ => {}
    }
    for n in &m.notes {
        let _ = writeln!(out, "    note: {n}");
    }
}

fn json_report(name: &str, placement: &Placement, check: &ProgramCheck) -> serde_json::Value {
    let t = totals(check);
    json!({
        "file": name,
        "placement": placement.to_json(),
        "clean": check.is_clean(),
        "summary": {
            "singular_domains": t.domains,
            "unreachable_points": t.unreachable,
            "points_outside_workspace": t.outside,
            "joint_jumps": t.jumps,
            "moves_over_limits": t.over_limits,
            "moves_not_sampled": t.unsampled,
        },
        "operations": check.operations.iter().map(|op| json!({
            "name": op.name,
            "line": op.line,
            "tool_radius_mm": op.tool_radius,
            "moves": op.moves.iter().map(move_json).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    })
}

fn move_json(m: &MoveCheck) -> serde_json::Value {
    json!({
        "move": m.move_index + 1,
        "first_line": m.first_line,
        "last_line": m.last_line,
        "points": m.points,
        "length_mm": m.length_mm,
        "feed_mm_s": m.feed_mm_s,
        "singular_domains": m.domains.iter().map(|d| json!({
            "first_line": d.first_line, "last_line": d.last_line, "u_f": d.u_f, "u_g": d.u_g, "eps_min": d.eps_min,
        })).collect::<Vec<_>>(),
        "unreachable": m.unreachable.iter().map(|u| json!({ "line": u.line, "problem": u.problem.to_string() })).collect::<Vec<_>>(),
        "outside_workspace": m.outside_workspace.iter().map(|u| json!({ "line": u.line, "problem": u.problem.to_string() })).collect::<Vec<_>>(),
        "joint_jumps": m.jumps.iter().map(|j| json!({ "line": j.line, "t": j.t, "joint": j.joint.name(), "delta": j.delta })).collect::<Vec<_>>(),
        "joint_limits": m.limits.as_ref().map(|l| json!({
            "samples_in_violation": l.samples_in_violation,
            "samples": l.samples,
            "first_violation_line": l.first_violation_line,
            "peaks": l.peaks.iter().map(|p| (p.joint.name().to_owned(), json!({
                "speed": p.speed, "speed_limit": p.speed_limit, "accel": p.accel, "accel_limit": p.accel_limit,
            }))).collect::<serde_json::Map<_, _>>(),
        })),
        "notes": m.notes,
    })
}
