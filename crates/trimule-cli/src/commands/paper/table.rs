//! `trimule paper`'s table: ours beside the paper's, with notes.

use std::fmt::Write as _;

use trimule::motion::MotionRun;
use trimule::paper::PAPER_FIGURES;
use trimule::robot::trimule::PassiveLimb;

use trimule::path::surface_error;

use super::theta_deg;
use trimule::paper::Reproduction;

/// Ours beside the paper's: the heading line, one row per quantity (quantity, trimule, paper,
/// note mark) and the notes the marks refer to. The text table and the HTML report show it.
pub(super) struct Comparison {
    pub(super) heading: String,
    pub(super) rows: Vec<[String; 4]>,
    pub(super) notes: Vec<String>,
}

/// The comparison as the text table of `trimule paper`.
pub(super) fn table(r: &Reproduction, tool_radius: f64) -> String {
    let comparison = comparison(r, tool_radius);
    let mut out = comparison.heading;
    if comparison.rows.is_empty() {
        out.push('\n');
        return out;
    }
    out.push_str("\n\n");
    render_table(&mut out, &["quantity", "trimule", "paper", "note"], &comparison.rows);
    out.push_str("\nNotes\n");
    for (k, note) in comparison.notes.iter().enumerate() {
        let _ = writeln!(out, "[{}] {note}", k + 1);
    }
    out
}

pub(super) fn comparison(r: &Reproduction, tool_radius: f64) -> Comparison {
    let c = &r.with_mu;
    let p = &PAPER_FIGURES;
    let thr = r.settings.correction.eps_threshold;
    let mut heading = format!(
        "The paper's Section 4 case: arc R_c = {} mm, {} deg, {} CAM points; [eps] = {thr:e} rad, m = {}.",
        r.case.arc_radius,
        r.case.central_angle.to_degrees(),
        r.case.segments + 1,
        r.settings.correction.samples
    );
    let Some(domain) = c.domains.first() else {
        let _ = write!(
            heading,
            "\n\nNo singular domain: min eps = {:.4e} rad > [eps].",
            c.min_eps_before()
        );
        return Comparison { heading, rows: Vec::new(), notes: Vec::new() };
    };
    let first = &c.rotations[0];
    let cps = c.modified_control_points();
    let mut rows: Vec<[String; 4]> = Vec::new();
    let mut row = |q: &str, ours: String, paper: String, note: &str| {
        rows.push([q.to_owned(), ours, paper, note.to_owned()]);
    };
    row("singular domains found", c.domains.len().to_string(), "1".into(), "");
    row("f, g (Eq. 29)", format!("{}, {}", domain.f, domain.g), format!("{}, {}", p.f, p.g), "[1]");
    row(
        "u_f*, u_g*",
        format!("{:.4}, {:.4}", domain.u_f, domain.u_g),
        format!("{}, {}", p.u_f, p.u_g),
        "[1]",
    );
    row(
        "theta range, deg",
        format!("{:+.4} .. {:+.4}", theta_deg(r, domain.f), theta_deg(r, domain.g)),
        format!("-{0} .. +{0}", p.theta_max_deg),
        "[1]",
    );
    row("most singular sample d, u_d*", format!("{}, {:.4}", domain.d, domain.u_d), "-".into(), "");
    row("a, b", format!("{}, {}", first.span.a, first.span.b), format!("{}, {}", p.a, p.b), "");
    row(
        "u_a, u_b",
        format!("{:.4}, {:.4}", first.span.u_a, first.span.u_b),
        format!("{}, {}", p.u_a, p.u_b),
        "",
    );
    row(
        "control points modified (Eq. 31)",
        format!("{}..={} ({})", cps[0], cps[cps.len() - 1], cps.len()),
        format!("a-p..b = {}..={}", p.a - 3, p.b),
        "",
    );
    row("mu at u_d (Eq. 32)", format!("{:.4}", first.mu), "-".into(), "[2]");
    row("s rule", format!("{:?}", first.rule), "Eq. 33".into(), "[3]");
    row(
        "eps_w = [eps]/(1+mu) (Eq. 26), rad",
        format!("{:.4e}", thr / (1.0 + first.mu)),
        "-".into(),
        "[1]",
    );
    row(
        &format!("first rotation, rule {:?}, rad", r.settings.correction.method),
        format!("{:.4e}", first.angle),
        "-".into(),
        "[4]",
    );
    row("min eps before, rad", format!("{:.3e}", c.min_eps_before()), "~0".into(), "");
    row(
        "min eps after Eq. 26 alone, rad",
        format!("{:.9e}", r.min_eps_eq26_only),
        "> [eps]".into(),
        "[4]",
    );
    row(
        "largest axis change on the path, rad",
        format!("{:.4e}", c.max_axis_change()),
        "-".into(),
        "[4]",
    );
    row(
        "  same, Eq. 26 and the check",
        format!("{:.4e}", r.paper_rule.max_axis_change()),
        "-".into(),
        "[4]",
    );
    row("min eps after, with mu, rad", format!("{:.6e}", c.min_eps_after()), "> [eps]".into(), "");
    row(
        "min eps after, mu = 0 (ref. [8]), rad",
        format!("{:.6e}", r.without_mu.min_eps_after()),
        "> [eps]".into(),
        "[5]",
    );
    row(
        &format!("surface error e = r sin eps_w (Eq. 36), r = {tool_radius} mm, um"),
        format!("{:.3}", 1e3 * surface_error(tool_radius, c.max_axis_change())),
        "-".into(),
        "[6]",
    );
    row(
        "  same with mu = 0, um",
        format!("{:.3}", 1e3 * surface_error(tool_radius, r.without_mu.max_axis_change())),
        "-".into(),
        "[6]",
    );
    row(
        "mu_max at r_P = (0, 0, 1000) (Fig. 10)",
        format!("{:.4}", r.mu_max_paper_point),
        format!("{}", p.mu_max),
        "",
    );
    row(
        "mu_min at r_P = (0, -790, 1400) (Fig. 10)",
        format!("{:.4}", r.mu_min_paper_point),
        format!("{}", p.mu_min),
        "",
    );
    for (which, (at, mu), paper) in
        [("nearest", r.mu_nearest, p.mu_max), ("farthest", r.mu_farthest, p.mu_min)]
    {
        row(
            &format!("mu at our workspace's {which} r_P"),
            format!("{mu:.4} at ({}, {}, {})", at.x, at.y, at.z),
            format!("{paper}"),
            "[7]",
        );
    }
    let (mb, ma) = (&r.motion_before, &r.motion_after);
    let steps = |m: &MotionRun<PassiveLimb>| {
        let s = m.trajectory.largest_steps();
        format!("{:.2}, {:.2}, {:.2} mm; {:.4} rad", s[0], s[1], s[2], s[3])
    };
    let ratios = |m: &MotionRun<PassiveLimb>| {
        m.limits.peaks.iter().map(|p| format!("{:.1}", p.ratio())).collect::<Vec<_>>().join(", ")
    };
    let jb = &p.jump_before;
    row(
        "largest step q1, q2, q3; theta4, before",
        steps(mb),
        format!("{}, {}, {} mm; pi", jb[0], jb[1], jb[2]),
        "[8]",
    );
    row("largest step q1, q2, q3; theta4, after", steps(ma), "smooth".into(), "[10]");
    row(
        "jumps detected before / after",
        format!("{} / {}", mb.trajectory.jumps.len(), ma.trajectory.jumps.len()),
        "yes / none".into(),
        "",
    );
    row("peak / limit, q1 q2 q3 theta4 theta5, before", ratios(mb), "-".into(), "");
    row("peak / limit, q1 q2 q3 theta4 theta5, after", ratios(ma), "-".into(), "[10]");
    row(
        "samples over a joint limit before / after",
        format!(
            "{} / {} of {}",
            mb.limits.samples_in_violation,
            ma.limits.samples_in_violation,
            ma.trajectory.samples.len()
        ),
        "-".into(),
        "",
    );
    row(
        "fit deviation from the programmed arc, mm / rad",
        format!("{:.1e} / {:.1e}", r.fit_deviation.tip_mm, r.fit_deviation.axis_rad),
        "-".into(),
        "",
    );
    row(
        "max tip deviation before, mm (Fig. 9)",
        format!("{:.2}", mb.simulation.max_tip_deviation().tip_mm),
        format!("{}", p.max_deviation_before_mm),
        "[9]",
    );
    row(
        "max tip deviation after, mm (Fig. 9)",
        format!("{:.4}", ma.simulation.max_tip_deviation().tip_mm),
        format!("{}", p.max_deviation_after_mm),
        "[10]",
    );
    row(
        "max tool-axis deviation before / after, rad",
        format!(
            "{:.3e} / {:.3e}",
            mb.simulation.max_axis_deviation(),
            ma.simulation.max_axis_deviation()
        ),
        "-".into(),
        "",
    );
    let sc = &r.scheduled;
    row(
        "cycle time, constant feed / scheduled, s",
        format!("{:.3} / {:.3}", ma.cycle_time(), sc.motion.cycle_time()),
        "-".into(),
        "[11]",
    );
    row("lowest feed, scheduled, mm/s", format!("{:.4}", sc.min_feed), "-".into(), "[11]");
    row(
        "peak / limit, q1 q2 q3 theta4 theta5, scheduled",
        ratios(&sc.motion),
        "<= 1".into(),
        "[11]",
    );
    row(
        "samples over a joint limit, scheduled",
        format!(
            "{} of {}",
            sc.motion.limits.samples_in_violation,
            sc.motion.trajectory.samples.len()
        ),
        "0".into(),
        "",
    );
    row(
        "max tip deviation, scheduled, mm",
        format!("{:.4}", sc.motion.simulation.max_tip_deviation().tip_mm),
        format!("{}", p.max_deviation_after_mm),
        "[11]",
    );
    let notes = notes(r, tool_radius);
    Comparison { heading, rows, notes }
}

/// The notes of the comparison, `[1]` first; continuation lines are indented for the terminal.
fn notes(r: &Reproduction, tool_radius: f64) -> Vec<String> {
    let c = &r.with_mu;
    let (domain, first) = (&c.domains[0], &c.rotations[0]);
    let thr = r.settings.correction.eps_threshold;
    let (mb, ma, sc) = (&r.motion_before, &r.motion_after, &r.scheduled);
    // To first order n turns by k theta, k = (R_c + d_w)/|r_Q| with |r_Q| = d_w/mu.
    let k = (r.case.arc_radius + r.d_w) * first.mu / r.d_w;
    let bound = thr / (1.0 + k);
    let half_u = bound / r.case.central_angle;
    vec![
        format!(
            "To first order the tool axis turns by theta and the singular axis by (R_c + d_w) theta / |r_Q|
    = {k:.3} theta the other way, so eps = {:.3} |theta| and the domain is |theta| <= {:.4} deg,
    u in [{:.5}, {:.5}]. The paper prints two figures that cannot both hold
    (NOTES.md): +-0.042 deg, which equals eps_w = [eps]/(1 + mu) = {:.4} deg, and u_f* = 0.4978,
    u_g* = 0.5022, which mean +-0.022 deg. The knot span a..b is the same either way.",
            1.0 + k,
            bound.to_degrees(),
            0.5 - half_u,
            0.5 + half_u,
            (thr / (1.0 + first.mu)).to_degrees(),
        ),
        format!(
            "d_w / |r_Q| with |r_Q| = {:.1} mm at the most singular sample. Fig. 10's 0.3525 is for
    r_P = (0, 0, 1000), a different point (|r_Q| = sqrt(|r_P|^2 - d_v^2) = {:.1} mm).",
            r.d_w / first.mu,
            r.d_w / r.mu_max_paper_point,
        ),
        format!(
            "The minimum of eps located between samples is {:.1e} rad <= [eps] 10^-2, so s comes from
    Eq. 33 for a moving singular axis: along the motion of w relative to n (with n fixed, Eq. 33
    itself), which moves the axis sideways past the singular axis instead of along its own track
    (Eq. 32's s = n x w is undefined there). The choice is made on the located minimum, not on
    the nearest sample, so it does not depend on where the samples fall (docs/conventions.md).",
            domain.eps_min,
        ),
        format!(
            "Eq. 26 is first order: it lands eps_new on [eps] only to first order (here {:.1e} rad
    short), so the check finds it a hair inside the cone and a refinement pass turns the control
    points by the shortfall. Every corrected stretch must clear [eps] (1 + 10^-3), so that
    rounding new axes to a file's digits cannot undo it, and rotations aim at [eps] (1 + 2 10^-3)
    (NOTES.md). The minimal rule aims there in one rotation; for a crossing it ends
    where Eq. 26 and the check end ({:.4e} against {:.4e} rad), and a graze needs less than
    Eq. 26. The rotation reported is the largest change of the tool axis measured on the curve.",
            thr - r.min_eps_eq26_only,
            c.max_axis_change(),
            r.paper_rule.max_axis_change(),
        ),
        "Reference [8] treats the singular axis as fixed and turns the tool by [eps]; the singular axis
    then turns back by mu [eps] as well, overshooting to (1 + mu) [eps]."
            .to_owned(),
        format!(
            "The paper gives no end-mill radius; {tool_radius} mm is our assumption (--tool-radius)."
        ),
        format!(
            "Our reading of Table 2 (docs/conventions.md): a cylinder for P of radius R = {} mm about
    (0, -{}), z0 from H = {} to H + h = {} mm. Fig. 10's second point (0, -790, 1400) lies beyond
    it for the paper's Table 2; our farthest point gives the mu shown.",
            r.workspace.radius,
            r.workspace.offset_y,
            r.workspace.distance,
            r.workspace.distance + r.workspace.height,
        ),
        format!(
            "v flips as the tool axis crosses the singular axis, so P jumps by 2 d_v = 240 mm and leg 1,
    across the y0 direction, by {:.1} mm (the paper: 108). With the arc in the y0-z0 plane the
    mechanism is mirror-symmetric in x0: legs 2 and 3 stay equal and depend on |r_P| only, which is
    the same on both sides, so they barely move (the paper's 31 mm needs its machine's setup,
    NOTES.md). theta4 turns by pi.",
            mb.trajectory.largest_steps()[0],
        ),
        format!(
            "The joints jump within one {} s period; interpolated linearly through the jump they swing the
    tool through a loop off the path. Our forward-kinematics simulation gives {:.1} mm, the paper's
    UG NX simulator of its machine 118.78 mm.",
            mb.trajectory.period,
            mb.simulation.max_tip_deviation().tip_mm,
        ),
        format!(
            "At the constant feed the corrected path's C axis still turns through pi in a few tenths of a
    millimetre of path: {:.2} rad and leg 1 {:.1} mm within one period, up to {:.0} times the joint
    limits of Section 4. Linear joint interpolation between such samples cuts chords of {:.3} mm.
    The paper's 0.05 mm was measured on a machine that respects those limits; a feed schedule that
    keeps the joints within them is what reaches it.",
            ma.trajectory.largest_steps()[3],
            ma.trajectory.largest_steps()[0],
            ma.limits.peaks.iter().map(trimule::motion::JointPeak::ratio).fold(0.0, f64::max),
            ma.simulation.max_tip_deviation().tip_mm,
        ),
        format!(
            "trimule's feed schedule: the time-optimal feed along the corrected path with every joint
    within {} of its speed and acceleration limits, F and A (TOPP-RA on {} grid points, dense
    where the joints move fast). The C axis's speed limit binds at the singular pass; elsewhere
    the feed is F.",
            r.settings.limit_fraction,
            sc.grid_points,
        ),
    ]
}

pub(super) fn render_table<const N: usize>(
    out: &mut String,
    header: &[&str; N],
    rows: &[[String; N]],
) {
    let mut widths = header.map(|h| h.chars().count());
    for row in rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let line = |out: &mut String, cells: [&str; N]| {
        let mut text = String::new();
        for (k, (cell, w)) in cells.iter().zip(widths).enumerate() {
            if k + 1 == N {
                text.push_str(cell);
            } else {
                let _ = write!(text, "{cell:<w$}  ");
            }
        }
        let _ = writeln!(out, "{}", text.trim_end());
    };
    line(out, *header);
    let rule: Vec<String> = widths.iter().map(|w| "-".repeat(*w)).collect();
    line(out, std::array::from_fn(|k| rule[k].as_str()));
    for row in rows {
        line(out, std::array::from_fn(|k| row[k].as_str()));
    }
}
