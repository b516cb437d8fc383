//! `trimule paper`: the paper's Section 4 case, end to end, beside the paper's numbers.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use miette::{IntoDiagnostic, Result, miette};
use nalgebra::Vector3;
use serde_json::json;
use trimule::{
    ArcLength, Correction, CorrectionMethod, CorrectionSettings, MotionRun, PAPER_FIGURES,
    PaperCase, PassiveLimb, PathError, Periods, ProgramSettings, TaskWorkspace, ToolPath,
    Trapezoid, TriMule, correct_path, run_motion, write_joint_program, write_trajectory_csv,
};

use crate::Cli;
use crate::io::{robot_config, write_file, write_stdout};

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
    after_help = "Examples:\n  trimule paper\n  trimule paper --format json\n  trimule paper --csv fig7.csv"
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
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum PaperFormat {
    /// A table: quantity, ours, the paper's, and notes.
    Table,
    /// One JSON object.
    Json,
}

/// Everything the command computes.
struct Results {
    case: PaperCase,
    settings: CorrectionSettings,
    with_mu: Correction,
    without_mu: Correction,
    /// eps_new left by Eq. 26 alone, before the check's refinement.
    min_eps_eq26_only: f64,
    mu_max_paper_point: f64,
    mu_min_paper_point: f64,
    mu_nearest: (Vector3<f64>, f64),
    mu_farthest: (Vector3<f64>, f64),
    /// The robot's d_w, mm.
    d_w: f64,
    workspace: TaskWorkspace,
    /// Constant-feed motion of the original and the corrected path (Figs. 8-9).
    motion_before: MotionRun<PassiveLimb>,
    motion_after: MotionRun<PassiveLimb>,
}

pub(crate) fn run(cli: &Cli, args: &Args) -> Result<ExitCode> {
    if !(args.tool_radius.is_finite() && args.tool_radius > 0.0) {
        return Err(miette!("--tool-radius must be a positive number of millimetres"));
    }
    let config = robot_config(cli)?;
    let robot = TriMule::from_config(&config);
    let results = compute(&robot, args).map_err(|e| miette!("{e}"))?;
    if let Some(path) = &args.csv {
        write_file(path, &fig7_csv(&results))?;
    }
    let samples: Vec<(f64, trimule::Joints)> =
        results.motion_after.trajectory.samples.iter().map(|s| (s.t, s.solution.joints)).collect();
    if let Some(path) = &args.trajectory {
        write_file(path, &write_trajectory_csv(&samples))?;
    }
    if let Some(path) = &args.program {
        let joints: Vec<_> = samples.iter().map(|(_, j)| *j).collect();
        let mut header = vec![
            format!(
                "trimule {}: joint program of the paper's Section 4 arc, corrected",
                env!("CARGO_PKG_VERSION")
            ),
            format!(
                "one block every {} s; feed {} mm/s, acceleration {} mm/s^2",
                args.period, args.feed, args.accel
            ),
            "U V W: legs q1 q2 q3 in mm; C: theta4, A: theta5 in degrees".to_owned(),
            "robot configuration:".to_owned(),
        ];
        header.extend(
            config.to_toml_string().lines().filter(|l| !l.is_empty()).map(|l| format!("  {l}")),
        );
        write_file(
            path,
            &write_joint_program(
                &joints,
                &ProgramSettings { header, ..ProgramSettings::default() },
            ),
        )?;
    }
    let text = match args.format {
        PaperFormat::Table => table(&results, args.tool_radius),
        PaperFormat::Json => {
            let mut t = serde_json::to_string_pretty(&to_json(&results, args.tool_radius))
                .into_diagnostic()?;
            t.push('\n');
            t
        }
    };
    write_stdout(&text)?;
    Ok(ExitCode::SUCCESS)
}

fn compute(robot: &TriMule, args: &Args) -> Result<Results, Box<dyn std::error::Error>> {
    let case = PaperCase::default();
    let path = case.tool_path()?;
    let settings = CorrectionSettings {
        eps_threshold: args.eps_threshold,
        samples: args.samples,
        ..CorrectionSettings::default()
    };
    let with_mu = correct_path(robot, &path, &settings)?;
    let fixed = CorrectionSettings { method: CorrectionMethod::FixedSingularAxis, ..settings };
    let without_mu = correct_path(robot, &path, &fixed)?;
    // One pass only: what Eq. 26 leaves before the check refines it.
    let single = CorrectionSettings { max_passes: 1, ..settings };
    let min_eps_eq26_only = match correct_path(robot, &path, &single) {
        Ok(c) => c.min_eps_after(),
        Err(PathError::NotResolved { eps_min, .. }) => eps_min,
        Err(e) => return Err(e.into()),
    };
    let periods = Periods { control: args.period, simulation: args.sim_period };
    let constant_feed =
        |p: &ToolPath| -> Result<MotionRun<PassiveLimb>, Box<dyn std::error::Error>> {
            let arc = ArcLength::new(p.tip_spline())?;
            let profile = Trapezoid::try_new(arc.length(), args.feed, args.accel)?;
            Ok(run_motion(robot, p, &arc, &profile, periods)?)
        };
    let motion_before = constant_feed(&path)?;
    let motion_after = constant_feed(&with_mu.path)?;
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
        with_mu,
        without_mu,
        min_eps_eq26_only,
    })
}

/// Theta (deg) of the arc at sample `k` of the original path.
fn theta_deg(r: &Results, k: usize) -> f64 {
    r.case.theta_of_tip(&r.with_mu.samples_before[k].pose.tip()).to_degrees()
}

fn surface_error_mm(tool_radius: f64, eps_w: f64) -> f64 {
    // Eq. 36: e = r sin(eps_w).
    tool_radius * eps_w.sin()
}

fn to_json(r: &Results, tool_radius: f64) -> serde_json::Value {
    let c = &r.with_mu;
    let Some(domain) = c.domains.first() else {
        return json!({ "singular_domain": null, "min_eps_before": c.min_eps_before() });
    };
    let first = &c.rotations[0];
    json!({
        "eps_threshold": r.settings.eps_threshold,
        "samples": r.settings.samples,
        "singular_domains": c.domains.len(),
        "singular_domain": {
            "f": domain.f, "g": domain.g, "d": domain.d,
            "u_f": domain.u_f, "u_g": domain.u_g, "u_d": domain.u_d,
            "theta_min_deg": theta_deg(r, domain.f), "theta_max_deg": theta_deg(r, domain.g),
        },
        "knots": { "a": first.span.a, "b": first.span.b, "u_a": first.span.u_a, "u_b": first.span.u_b },
        "modified_control_points": c.modified_control_points(),
        "mu": first.mu,
        "s": [first.s.x, first.s.y, first.s.z],
        "s_rule": format!("{:?}", first.rule),
        "eps_w": first.angle,
        "eps_w_used": c.rotation_used(),
        "correction_passes": c.rotations.iter().map(|x| x.pass).max().map_or(0, |p| p + 1),
        "min_eps_before": c.min_eps_before(),
        "min_eps_after_eq26_only": r.min_eps_eq26_only,
        "min_eps_after": c.min_eps_after(),
        "min_eps_after_mu0": r.without_mu.min_eps_after(),
        "eps_w_mu0": r.without_mu.rotation_used(),
        "tool_radius_mm": tool_radius,
        "surface_error_mm": surface_error_mm(tool_radius, c.rotation_used()),
        "surface_error_mu0_mm": surface_error_mm(tool_radius, r.without_mu.rotation_used()),
        "mu_max": r.mu_max_paper_point,
        "mu_min": r.mu_min_paper_point,
        "mu_workspace_nearest": { "r_p": [r.mu_nearest.0.x, r.mu_nearest.0.y, r.mu_nearest.0.z], "mu": r.mu_nearest.1 },
        "mu_workspace_farthest": { "r_p": [r.mu_farthest.0.x, r.mu_farthest.0.y, r.mu_farthest.0.z], "mu": r.mu_farthest.1 },
        "jump_before": joint_map(r.motion_before.trajectory.largest_steps()),
        "jump_after": joint_map(r.motion_after.trajectory.largest_steps()),
        "jumps_detected_before": r.motion_before.trajectory.jumps.len(),
        "jumps_detected_after": r.motion_after.trajectory.jumps.len(),
        "peak_speed_before": joint_map(r.motion_before.limits.peaks.map(|p| p.speed)),
        "peak_speed_after": joint_map(r.motion_after.limits.peaks.map(|p| p.speed)),
        "peak_accel_before": joint_map(r.motion_before.limits.peaks.map(|p| p.accel)),
        "peak_accel_after": joint_map(r.motion_after.limits.peaks.map(|p| p.accel)),
        "speed_limit": joint_map(r.motion_after.limits.peaks.map(|p| p.speed_limit)),
        "accel_limit": joint_map(r.motion_after.limits.peaks.map(|p| p.accel_limit)),
        "limit_violations_before": r.motion_before.limits.samples_in_violation,
        "limit_violations_after": r.motion_after.limits.samples_in_violation,
        "max_deviation_before_mm": r.motion_before.simulation.max_tip_deviation().tip_mm,
        "max_deviation_after_mm": r.motion_after.simulation.max_tip_deviation().tip_mm,
        "max_axis_deviation_before_rad": r.motion_before.simulation.max_axis_deviation(),
        "max_axis_deviation_after_rad": r.motion_after.simulation.max_axis_deviation(),
        "cycle_time_s": r.motion_after.trajectory.samples.last().map_or(0.0, |s| s.t),
    })
}

/// A JSON object keyed by joint name.
fn joint_map(values: [f64; 5]) -> serde_json::Value {
    let mut map = serde_json::Map::new();
    for (joint, value) in trimule::Joint::ALL.iter().zip(values) {
        map.insert(joint.name().to_owned(), json!(value));
    }
    serde_json::Value::Object(map)
}

fn table(r: &Results, tool_radius: f64) -> String {
    let c = &r.with_mu;
    let p = &PAPER_FIGURES;
    let thr = r.settings.eps_threshold;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "The paper's Section 4 case: arc R_c = {} mm, {} deg, {} CAM points; [eps] = {thr:e} rad, m = {}.\n",
        r.case.arc_radius,
        r.case.central_angle.to_degrees(),
        r.case.segments + 1,
        r.settings.samples
    );
    let Some(domain) = c.domains.first() else {
        let _ =
            writeln!(out, "No singular domain: min eps = {:.4e} rad > [eps].", c.min_eps_before());
        return out;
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
    row("eps_w = [eps]/(1+mu) (Eq. 26), rad", format!("{:.4e}", first.angle), "-".into(), "[1]");
    row("min eps before, rad", format!("{:.3e}", c.min_eps_before()), "~0".into(), "");
    row(
        "min eps after Eq. 26 alone, rad",
        format!("{:.9e}", r.min_eps_eq26_only),
        "> [eps]".into(),
        "[4]",
    );
    row("eps_w used after the check, rad", format!("{:.4e}", c.rotation_used()), "-".into(), "[4]");
    row("min eps after, with mu, rad", format!("{:.6e}", c.min_eps_after()), "> [eps]".into(), "");
    row(
        "min eps after, mu = 0 (ref. [8]), rad",
        format!("{:.6e}", r.without_mu.min_eps_after()),
        "> [eps]".into(),
        "[5]",
    );
    row(
        &format!("surface error e = r sin eps_w (Eq. 36), r = {tool_radius} mm, um"),
        format!("{:.3}", 1e3 * surface_error_mm(tool_radius, c.rotation_used())),
        "-".into(),
        "[6]",
    );
    row(
        "  same with mu = 0, um",
        format!("{:.3}", 1e3 * surface_error_mm(tool_radius, r.without_mu.rotation_used())),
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
    row(
        "mu at our workspace's nearest r_P",
        format!(
            "{:.4} at ({}, {}, {})",
            r.mu_nearest.1, r.mu_nearest.0.x, r.mu_nearest.0.y, r.mu_nearest.0.z
        ),
        format!("{}", p.mu_max),
        "[7]",
    );
    row(
        "mu at our workspace's farthest r_P",
        format!(
            "{:.4} at ({}, {}, {})",
            r.mu_farthest.1, r.mu_farthest.0.x, r.mu_farthest.0.y, r.mu_farthest.0.z
        ),
        format!("{}", p.mu_min),
        "[7]",
    );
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
    render_table(&mut out, &["quantity", "trimule", "paper", "note"], &rows);
    // To first order n turns by k theta, k = (R_c + d_w)/|r_Q| with |r_Q| = d_w/mu.
    let k = (r.case.arc_radius + r.d_w) * first.mu / r.d_w;
    let bound = thr / (1.0 + k);
    let half_u = bound / r.case.central_angle;
    let _ = write!(
        out,
        "
Notes
[1] To first order the tool axis turns by theta and the singular axis by (R_c + d_w) theta / |r_Q|
    = {k:.3} theta the other way, so eps = {:.3} |theta| and the domain is |theta| <= {:.4} deg,
    u in [{:.5}, {:.5}]. The paper prints two figures that cannot both hold
    (NOTES.md): +-0.042 deg, which equals eps_w = [eps]/(1 + mu) = {:.4} deg, and u_f* = 0.4978,
    u_g* = 0.5022, which mean +-0.022 deg. The knot span a..b is the same either way.
[2] d_w / |r_Q| with |r_Q| = {:.1} mm at the most singular sample. Fig. 10's 0.3525 is for
    r_P = (0, 0, 1000), a different point (|r_Q| = sqrt(|r_P|^2 - d_v^2) = {:.1} mm).
[3] eps(u_d) = {:.1e} rad <= [eps] 10^-2, so s comes from Eq. 33: along the tool axis's motion,
    which moves the axis sideways past the singular axis instead of along its own track (Eq. 32's
    s = n x w is undefined there).
[4] Eq. 26 is first order: it lands eps_new on [eps] at the worst sample only to first order
    (here {:.1e} rad short), so the check finds it a hair inside the cone and a refinement pass
    turns the control points of that tiny domain by the shortfall plus 10^-3 [eps] (NOTES.md).
[5] Reference [8] treats the singular axis as fixed and turns the tool by [eps]; the singular axis
    then turns back by mu [eps] as well, overshooting to (1 + mu) [eps].
[6] The paper gives no end-mill radius; {tool_radius} mm is our assumption (--tool-radius).
[7] Our reading of Table 2 (docs/conventions.md): a cylinder for P of radius R = {} mm about
    (0, -{}), z0 from H = {} to H + h = {} mm. Fig. 10's second point (0, -790, 1400) lies beyond
    it for the paper's Table 2; our farthest point gives the mu shown.
[8] v flips as the tool axis crosses the singular axis, so P jumps by 2 d_v = 240 mm and leg 1,
    across the y0 direction, by {:.1} mm (the paper: 108). With the arc in the y0-z0 plane the
    mechanism is mirror-symmetric in x0: legs 2 and 3 stay equal and depend on |r_P| only, which is
    the same on both sides, so they barely move (the paper's 31 mm needs its machine's setup,
    NOTES.md). theta4 turns by pi.
[9] The joints jump within one {} s period; interpolated linearly through the jump they swing the
    tool through a loop off the path. Our forward-kinematics simulation gives {:.1} mm, the paper's
    UG NX simulator of its machine 118.78 mm.
[10] At the constant feed the corrected path's C axis still turns through pi in a few tenths of a
    millimetre of path: {:.2} rad and leg 1 {:.1} mm within one period, up to {:.0} times the joint
    limits of Section 4. Linear joint interpolation between such samples cuts chords of {:.3} mm.
    The paper's 0.05 mm was measured on a machine that respects those limits; a feed schedule that
    keeps the joints within them is what reaches it.
",
        1.0 + k,
        bound.to_degrees(),
        0.5 - half_u,
        0.5 + half_u,
        first.angle.to_degrees(),
        r.d_w / first.mu,
        r.d_w / r.mu_max_paper_point,
        domain.eps_min,
        thr - r.min_eps_eq26_only,
        r.workspace.radius,
        r.workspace.offset_y,
        r.workspace.distance,
        r.workspace.distance + r.workspace.height,
        mb.trajectory.largest_steps()[0],
        r.motion_before.trajectory.period,
        mb.simulation.max_tip_deviation().tip_mm,
        ma.trajectory.largest_steps()[3],
        ma.trajectory.largest_steps()[0],
        ma.limits.peaks.iter().map(trimule::JointPeak::ratio).fold(0.0, f64::max),
        ma.simulation.max_tip_deviation().tip_mm,
    );
    out
}

fn render_table(out: &mut String, header: &[&str; 4], rows: &[[String; 4]]) {
    let mut widths = header.map(str::len);
    for row in rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let line = |out: &mut String, cells: [&str; 4]| {
        let _ = writeln!(
            out,
            "{:<w0$}  {:<w1$}  {:<w2$}  {}",
            cells[0],
            cells[1],
            cells[2],
            cells[3],
            w0 = widths[0],
            w1 = widths[1],
            w2 = widths[2]
        );
    };
    line(out, *header);
    let rule: Vec<String> = widths.iter().map(|w| "-".repeat(*w)).collect();
    line(out, [&rule[0], &rule[1], &rule[2], &rule[3]]);
    for row in rows {
        line(out, [&row[0], &row[1], &row[2], &row[3]]);
    }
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
