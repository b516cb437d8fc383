//! `trimule check`: what a CAM file asks of the robot.

use std::fmt::Write as _;
use std::process::ExitCode;

use miette::Result;
use trimule::cam::{
    ATTENTION_LISTED, CheckTotals, LISTED_NOTES, MoveCheck, ProgramCheck, check_json,
};
use trimule::formats::{ClProgram, NurbsCurve, PointSource};

use trimule::Robot as _;
use trimule::cam::Placement;
use trimule::math::{Exact, Mm, Sig};

use super::cam::{CamArgs, OutputFormat, placement_lines};
use super::words::{Words, count, feed_range, joint_amount, line_list, line_span, programmed_mm};
use crate::exit;
use crate::global::Global;
use crate::io::{json_text, machine, thousands, write_stdout};

/// Check a cutter-location file against the robot, per operation and per continuous cutting
/// move (between RAPIDs): singular domains (lines where the tool axis comes within the cone of
/// the robot's singular direction, and how close; --verbose adds the paper's u range and eps),
/// joint jumps, points out of reach (beyond the leg stroke, exactly singular), and, as
/// warnings, joint speeds and accelerations over their limits at the programmed feeds and
/// points whose wrist centre leaves the task workspace.
///
/// Exit status: 0 when the robot can run the program as `plan` would plan it, 3 when it
/// cannot (a singular domain, a point out of reach, a joint jump), 1 when the file cannot be
/// read or parsed. Joint limits exceeded at the programmed feed are a warning (`plan` slows
/// the feed to keep them) unless --strict-feed makes them a problem.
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
    /// Exit with status 3 also when the programmed feed asks more than a joint's speed or
    /// acceleration limit allows (a warning otherwise).
    #[arg(long)]
    strict_feed: bool,
}

pub(crate) fn run(global: &Global, args: &Args) -> Result<ExitCode> {
    let job = args.cam.job(global, machine(global)?)?;
    let placed = args.cam.read(&job)?;
    let (program, placement) = (&placed.program, &placed.placement);
    let check = job.check(global.quiet, program, placement)?;
    let words = Words::new(job.machine.machine());
    let text = match args.format {
        OutputFormat::Text => {
            let view =
                View { verbose: global.verbose, strict_feed: args.strict_feed, words: &words };
            text_report(&job.input.name, program, placement, &check, view)
        }
        OutputFormat::Json => {
            json_text(&check_json(&job.input.name, program, placement, &check, words.machine()))?
        }
    };
    write_stdout(&text)?;
    let over = CheckTotals::of(&check).over_limits > 0;
    Ok(if check.is_clean() && !(args.strict_feed && over) {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(exit::PROBLEMS)
    })
}

/// How much of the report to show, and the machine's words.
#[derive(Clone, Copy)]
struct View<'w> {
    /// The paper's notation too.
    verbose: bool,
    /// Joint limits at the programmed feed count as problems.
    strict_feed: bool,
    words: &'w Words<'w>,
}

/// At most this many findings of one kind are listed per move; the rest are counted (as
/// many as the JSON lists notes).
const LISTED: usize = LISTED_NOTES;

fn text_report(
    name: &str,
    program: &ClProgram,
    placement: &Placement,
    check: &ProgramCheck,
    view: View<'_>,
) -> String {
    let mut out = String::new();
    let moves: usize = check.operations.iter().map(|o| o.moves.len()).sum();
    let curves: Vec<&NurbsCurve> =
        program.operations.iter().flat_map(|o| &o.moves).flat_map(|m| &m.curves).collect();
    let _ = writeln!(
        out,
        "{name}: {} analysed ({}), {}, {}{}",
        count(program.points.len(), "CL point", "CL points"),
        point_sources(program),
        count(check.operations.len(), "operation", "operations"),
        count(moves, "move", "moves"),
        if curves.is_empty() {
            String::new()
        } else {
            format!(", {}", count(curves.len(), "NURBS curve", "NURBS curves"))
        }
    );
    out.push_str(&placement_lines(placement, ""));
    if view.verbose {
        let m = placement.frame.rotation.matrix();
        let _ = writeln!(out, "  (^wR_0 = {m:?}, ^w d = {:?} mm)", placement.frame.offset);
    }
    reading_report(&mut out, program, check);
    if moves > ATTENTION_LISTED && !view.verbose {
        attention_report(&mut out, check, view);
    } else {
        every_move_report(&mut out, check, view);
    }
    // A long program's summary names a few curves and counts the rest, as it does its moves.
    let shown = if view.verbose { curves.len() } else { LISTED };
    for c in curves.iter().take(shown) {
        let _ = writeln!(
            out,
            "NURBS curve at line {}: {}, sampled into {}",
            c.line,
            count(c.control_points.len() + 1, "control point", "control points"),
            count(c.points.len(), "point", "points")
        );
    }
    if curves.len() > shown {
        let _ = writeln!(
            out,
            "... {}; --verbose lists every curve",
            count(curves.len() - shown, "more NURBS curve", "more NURBS curves")
        );
    }
    let t = CheckTotals::of(check);
    let over = t.over_limits > 0;
    let verdict = if !check.is_clean() || (view.strict_feed && over) {
        "problems found"
    } else if over {
        "runs as planned, with warnings"
    } else {
        "clean"
    };
    let _ = writeln!(
        out,
        "\n{verdict}: {}, {}, {}, {}{}; warnings: {}, {}",
        count(t.domains, "singular domain", "singular domains"),
        count(t.unreachable, "point out of reach", "points out of reach"),
        count(t.jumps, "joint jump", "joint jumps"),
        count(
            t.off_path,
            "move whose fit leaves the programmed path's tolerance",
            "moves whose fit leaves the programmed path's tolerance"
        ),
        if t.unsampled > 0 {
            format!(", {}", count(t.unsampled, "move not sampled", "moves not sampled"))
        } else {
            String::new()
        },
        count(
            t.over_limits,
            "move over a joint limit at the programmed feed",
            "moves over a joint limit at the programmed feed"
        ),
        count(t.outside, "point outside the task workspace", "points outside the task workspace")
    );
    if t.holes > 0 {
        let _ = writeln!(
            out,
            "{} over a hole: fix and plan leave the hole's axis as it is, so only another placement of the part clears {}.",
            count(t.holes, "singular domain lies", "singular domains lie"),
            if t.holes == 1 { "it" } else { "them" }
        );
    }
    if t.domains > t.holes {
        let _ = writeln!(
            out,
            "`trimule fix` corrects the singular domains; `trimule plan` corrects them too and slows the feed where a joint limit asks."
        );
    } else if over {
        let _ = writeln!(
            out,
            "`trimule plan` slows the feed where a joint limit asks (--strict-feed makes this a problem)."
        );
    }
    out
}

/// Every move of every operation, with all its findings.
fn every_move_report(out: &mut String, check: &ProgramCheck, view: View<'_>) {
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
            move_report(out, m, view);
        }
    }
}

/// The moves that need attention, the worst first ([`ProgramCheck::attention`]), one line
/// each, at most [`ATTENTION_LISTED`] of them, and a count of the rest.
fn attention_report(out: &mut String, check: &ProgramCheck, view: View<'_>) {
    let moves: Vec<&MoveCheck> = check.operations.iter().flat_map(|o| &o.moves).collect();
    let list = check.attention();
    if list.is_empty() {
        let _ = writeln!(
            out,
            "\nevery one of the {} is ok; --verbose lists every move with its findings",
            count(moves.len(), "move", "moves")
        );
        return;
    }
    let _ = writeln!(out, "\nmoves that need attention, the worst first:");
    for a in list.iter().take(ATTENTION_LISTED) {
        let _ = writeln!(out, "  {}", move_line(moves[a.index], view));
    }
    let rest = list.len().saturating_sub(ATTENTION_LISTED);
    let _ = writeln!(
        out,
        "  ... {}{} ok; --verbose lists every move with its findings",
        if rest > 0 { format!("{} more need attention, ", thousands(rest)) } else { String::new() },
        count(moves.len() - list.len(), "move is", "moves are"),
    );
}

/// A move's findings on one line.
fn move_line(m: &MoveCheck, view: View<'_>) -> String {
    let mut parts = Vec::new();
    if let Some(first) = m.unreachable.first() {
        parts.push(format!(
            "{}, the first at line {}",
            count(m.unreachable.len(), "point out of reach", "points out of reach"),
            first.line
        ));
    }
    if !m.fit_within_tolerance {
        parts.push(format!(
            "the fit leaves the programmed path by {} mm (tolerance {} mm)",
            Mm(m.fit_deviation.tip_mm),
            Exact(m.tolerance.tip_mm)
        ));
    }
    if let Some(d) = m.domains.iter().min_by(|a, b| a.eps_min.total_cmp(&b.eps_min)) {
        parts.push(format!(
            "{}, the tool axis within {:.5} degrees of the singular direction near line {}",
            count(m.domains.len(), "singular domain", "singular domains"),
            d.eps_min.to_degrees(),
            d.first_line
        ));
    }
    if let Some(j) = m.jumps.first() {
        parts.push(format!(
            "{} near line {}",
            count(m.jumps.len(), "joint jump", "joint jumps"),
            j.line
        ));
    }
    match &m.limits {
        Some(l) if l.samples_in_violation > 0 => {
            parts.push(format!("at the programmed feed {}", view.words.over_limits(&l.peaks)));
        }
        None => parts.push("not sampled".to_owned()),
        Some(_) => {}
    }
    format!(
        "move {} lines {}-{}: {}",
        m.move_index + 1,
        m.first_line,
        m.last_line,
        parts.join("; ")
    )
}

/// What the points were made by: "12 written, 40 on arcs and curves", with the points of
/// canned cycles, `GOHOME` and `GODLTA` where there are any.
fn point_sources(program: &ClProgram) -> String {
    let of = |sources: &[PointSource]| {
        program.points.iter().filter(|p| sources.contains(&p.source)).count()
    };
    let mut parts = vec![
        format!("{} written", of(&[PointSource::Record])),
        format!("{} on arcs and curves", of(&[PointSource::Arc, PointSource::Curve])),
    ];
    for (source, what) in [
        (PointSource::Cycle, "of canned cycles"),
        (PointSource::Gohome, "by GOHOME"),
        (PointSource::Godlta, "by GODLTA"),
    ] {
        let n = of(&[source]);
        if n > 0 {
            parts.push(format!("{n} {what}"));
        }
    }
    parts.join(", ")
}

/// What the reading of the file found besides the points: the records passed through, its
/// warnings, its dwells and its spindle cycles, a line each.
fn reading_report(out: &mut String, program: &ClProgram, check: &ProgramCheck) {
    if !program.passed_through.is_empty() {
        let records: Vec<String> =
            program.passed_through.iter().map(|r| format!("{} {}", r.count, r.name)).collect();
        let _ = writeln!(out, "passed through (not interpreted): {}", records.join(", "));
    }
    for w in &program.warnings {
        let _ = writeln!(out, "warning: {w}");
    }
    if !program.dwells.is_empty() {
        let lines: Vec<u64> = program.dwells.iter().map(|d| d.line).collect();
        let _ = writeln!(
            out,
            "{} at {}, {} s in all: time the tool stands still, which plan holds in the cycle time",
            count(program.dwells.len(), "dwell", "dwells"),
            line_list(&lines),
            Sig(program.dwell_seconds())
        );
    }
    for note in check.spindle_notes() {
        let _ = writeln!(out, "{note}");
    }
}

/// A move's findings, at most [`LISTED`] of each kind: its singular domains, points out of
/// reach or outside the task workspace, and joint jumps.
fn findings_report(out: &mut String, m: &MoveCheck, view: View<'_>) {
    for d in m.domains.iter().take(LISTED) {
        let lines = line_span(d.first_line, d.last_line);
        let _ = write!(
            out,
            "    singular: near {lines} the tool axis comes within {:.5} degrees of the robot's singular direction",
            d.eps_min.to_degrees()
        );
        if view.verbose {
            let _ = write!(out, " (u {:.5}-{:.5}, min eps {:.3e} rad)", d.u_f, d.u_g, d.eps_min);
        }
        if let Some(note) = d.hole_note() {
            let _ = write!(out, "; {note}");
        }
        out.push('\n');
    }
    for u in m.unreachable.iter().take(LISTED) {
        let problem = u.problem.to_string();
        let why = problem.strip_prefix("out of reach: ").unwrap_or(&problem);
        let _ = writeln!(out, "    out of reach: line {}: {why}", u.line);
    }
    for u in m.outside_workspace.iter().take(LISTED.min(3)) {
        let _ = writeln!(out, "    warning: line {}: {}", u.line, u.problem);
    }
    if m.outside_workspace.len() > LISTED.min(3) {
        let _ = writeln!(
            out,
            "    ... {}",
            count(
                m.outside_workspace.len() - LISTED.min(3),
                "more point outside the task workspace",
                "more points outside the task workspace"
            )
        );
    }
    for j in m.jumps.iter().take(LISTED) {
        let _ = writeln!(
            out,
            "    joint jump near line {}: {} moves {} in one control period",
            j.line,
            view.words.joint_label(j.joint),
            joint_amount(j.joint, j.delta)
        );
    }
    for (one, many, n) in [
        ("more singular domain", "more singular domains", m.domains.len()),
        ("more point out of reach", "more points out of reach", m.unreachable.len()),
        ("more joint jump", "more joint jumps", m.jumps.len()),
    ] {
        if n > LISTED {
            let _ = writeln!(out, "    ... {}", count(n - LISTED, one, many));
        }
    }
}

fn move_report(out: &mut String, m: &MoveCheck, view: View<'_>) {
    let verdict = if m.has_problems() || m.over_limits_at_programmed_feed() { "" } else { ": ok" };
    let feed = if m.points > 1 {
        format!(", feed {}", feed_range(m.lowest_feed_mm_s, m.feed_mm_s))
    } else {
        String::new()
    };
    let points = count(m.points, "point", "points");
    let extent = if m.points > 1 && m.length_mm == 0.0 && !m.unreachable.is_empty() {
        // Its stretches are not sampled, so not measured either.
        format!("{points}, not measured: points out of reach{feed}")
    } else if m.points > 1 {
        format!("{points}, {} mm programmed{feed}", programmed_mm(m.length_mm))
    } else {
        "1 point, no path to follow".to_owned()
    };
    let _ = writeln!(
        out,
        "  move {} lines {}-{} ({extent}){verdict}",
        m.move_index + 1,
        m.first_line,
        m.last_line,
    );
    // A move of one point has no path to fit.
    if m.points > 1 {
        let _ = writeln!(
            out,
            "    fit deviation from the programmed path: {} mm, {:.2e} rad (tolerance {} mm, {:.1e} rad; the fit aims for half)",
            Mm(m.fit_deviation.tip_mm),
            m.fit_deviation.axis_rad,
            Exact(m.tolerance.tip_mm),
            m.tolerance.axis_rad
        );
    }
    if !m.default_feed_lines.is_empty() && m.points > 1 {
        let _ = writeln!(
            out,
            "    note: no feed per minute in the file for {}: checked at the default feed",
            line_list(&m.default_feed_lines)
        );
    }
    findings_report(out, m, view);
    match &m.limits {
        Some(l) if l.samples_in_violation > 0 => {
            let _ = writeln!(
                out,
                "    {}: at the programmed feed {}; {} of {} control periods over, the first near line {}",
                if view.strict_feed { "joint limits" } else { "warning: joint limits" },
                view.words.over_limits(&l.peaks),
                l.samples_in_violation,
                l.samples,
                l.first_violation_line.map_or_else(|| "?".into(), |v| v.to_string()),
            );
        }
        _ => {}
    }
    for n in m.notes.iter().take(LISTED) {
        let _ = writeln!(out, "    note: {n}");
    }
    if m.notes.len() > LISTED {
        let more = m.notes.len() - LISTED;
        let _ = writeln!(
            out,
            "    ... and {} more {}",
            thousands(more),
            if more == 1 { "note" } else { "notes" }
        );
    }
}
