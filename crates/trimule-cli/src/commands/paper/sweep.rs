//! `trimule paper --sweep-threshold`: what the threshold [eps] trades.

use std::fmt::Write as _;

use serde_json::json;
use trimule::{
    CorrectionMethod, CorrectionSettings, PaperCase, ToolPath, TriMule, correct_path, surface_error,
};

use super::{Args, scheduled_motion, table::render_table};
use crate::progress::Steps;

/// One threshold's outcome.
pub(super) struct SweepRow {
    eps_threshold: f64,
    eps_w: f64,
    eps_w_mu0: f64,
    cycle_time: f64,
    min_feed: f64,
    max_deviation: f64,
    peak_ratio: f64,
    violations: usize,
}

/// Corrects the paper's arc at each threshold and schedules the feed within the joint limits.
pub(super) fn sweep(
    robot: &TriMule,
    args: &Args,
    steps: &Steps,
) -> Result<Vec<SweepRow>, Box<dyn std::error::Error>> {
    let path = PaperCase::default().tool_path()?;
    args.sweep_values
        .iter()
        .map(|&eps_threshold| {
            steps.step("correcting and scheduling for one [eps]", || {
                sweep_row(robot, &path, args, eps_threshold)
            })
        })
        .collect()
}

/// The outcome of one threshold.
fn sweep_row(
    robot: &TriMule,
    path: &ToolPath,
    args: &Args,
    eps_threshold: f64,
) -> Result<SweepRow, Box<dyn std::error::Error>> {
    let settings = CorrectionSettings {
        eps_threshold,
        samples: args.samples,
        ..CorrectionSettings::default()
    };
    let corrected = correct_path(robot, path, &settings)?;
    let fixed = CorrectionSettings { method: CorrectionMethod::FixedSingularAxis, ..settings };
    let eps_w_mu0 = correct_path(robot, path, &fixed)?.rotation_used();
    let scheduled = scheduled_motion(robot, &corrected.path, args)?;
    Ok(SweepRow {
        eps_threshold,
        eps_w: corrected.rotation_used(),
        eps_w_mu0,
        cycle_time: scheduled.cycle_time(),
        min_feed: scheduled.min_feed,
        max_deviation: scheduled.motion.simulation.max_tip_deviation().tip_mm,
        peak_ratio: scheduled.peak_ratio(),
        violations: scheduled.motion.limits.samples_in_violation,
    })
}

pub(super) fn table(rows: &[SweepRow], args: &Args) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "The threshold [eps] on the paper's arc: a larger cone costs surface error (Eq. 36, r = {} mm),\n\
         a smaller one costs time, because the C axis must turn through pi closer to the singular axis.\n\
         Feed scheduled within the joint limits ({} of each), F = {} mm/s, A = {} mm/s^2.\n",
        args.tool_radius, args.limit_fraction, args.feed, args.accel
    );
    let cells: Vec<[String; 8]> = rows
        .iter()
        .map(|r| {
            [
                format!("{:e}", r.eps_threshold),
                format!("{:.3e}", r.eps_w),
                format!("{:.2}", 1e3 * surface_error(args.tool_radius, r.eps_w)),
                format!("{:.2}", 1e3 * surface_error(args.tool_radius, r.eps_w_mu0)),
                format!("{:.3}", r.cycle_time),
                format!("{:.4}", r.min_feed),
                format!("{:.5}", r.max_deviation),
                format!("{:.3} / {}", r.peak_ratio, r.violations),
            ]
        })
        .collect();
    render_table(
        &mut out,
        &[
            "[eps], rad",
            "eps_w, rad",
            "surface error, um",
            "same, mu = 0, um",
            "cycle time, s",
            "lowest feed, mm/s",
            "max deviation, mm",
            "peak/limit / samples over",
        ],
        &cells,
    );
    out
}

pub(super) fn to_json(rows: &[SweepRow], args: &Args) -> serde_json::Value {
    json!({
        "tool_radius_mm": args.tool_radius,
        "feed_mm_s": args.feed,
        "sweep": rows.iter().map(|r| json!({
            "eps_threshold": r.eps_threshold,
            "eps_w": r.eps_w,
            "surface_error_mm": surface_error(args.tool_radius, r.eps_w),
            "surface_error_mu0_mm": surface_error(args.tool_radius, r.eps_w_mu0),
            "cycle_time_s": r.cycle_time,
            "min_feed_mm_s": r.min_feed,
            "max_deviation_mm": r.max_deviation,
            "peak_ratio": r.peak_ratio,
            "limit_violations": r.violations,
        })).collect::<Vec<_>>(),
    })
}
