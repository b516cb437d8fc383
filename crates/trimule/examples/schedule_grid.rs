//! Writes the paper's corrected arc on trimule's schedule grid, `s,q1,q2,q3,theta4,theta5`,
//! and trimule's time-optimal traversal time, for the independent check against the `toppra`
//! Python package in `bench/toppra/`.
//!
//! `cargo run --release -p trimule --example schedule_grid -- GRID.csv`

use std::time::Instant;

use trimule::motion::{ArcLength, FeedProfile, ScheduleSettings, schedule_feed};
use trimule::path::{CorrectionSettings, correct_path};
use trimule::{PaperCase, Robot, TriMule};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args().nth(1).ok_or("usage: schedule_grid GRID.csv")?;
    let robot = TriMule::default();
    let path =
        correct_path(&robot, &PaperCase::default().tool_path()?, &CorrectionSettings::default())?
            .path;
    let arc = ArcLength::new(path.tip_spline())?;
    let settings = ScheduleSettings::default();

    // Best of several runs of the whole schedule: grid, derivatives by IK, TOPP-RA.
    let mut best = f64::INFINITY;
    let mut result = None;
    for _ in 0..10 {
        let start = Instant::now();
        let r = schedule_feed(&robot, &path, &arc, &settings)?;
        best = best.min(start.elapsed().as_secs_f64());
        result = Some(r);
    }
    let (schedule, grid) = result.expect("ran at least once");

    let mut csv = String::from("s,q1,q2,q3,theta4,theta5\n");
    let mut previous: Option<trimule::robot::Joints> = None;
    for point in &grid {
        let pose = path.pose_at(arc.u_at(point.s))?;
        let mut j = robot.inverse(&pose)?.joints;
        if let Some(p) = previous {
            // The same unwrapping as the schedule's derivatives.
            for (value, reference) in [(&mut j.theta4, p.theta4), (&mut j.theta5, p.theta5)] {
                *value += std::f64::consts::TAU
                    * ((reference - *value + std::f64::consts::PI) / std::f64::consts::TAU).floor();
            }
        }
        previous = Some(j);
        csv.push_str(&format!(
            "{},{},{},{},{},{}\n",
            point.s, j.q1, j.q2, j.q3, j.theta4, j.theta5
        ));
    }
    std::fs::write(&out, csv)?;
    let limits = robot.limits();
    println!(
        "{{\"duration_s\": {}, \"compute_s\": {best}, \"grid_points\": {}, \"limit_fraction\": {}, \"feed\": {}, \"path_accel\": {}, \"speed\": {:?}, \"accel\": {:?}}}",
        schedule.duration(),
        grid.len(),
        settings.limit_fraction,
        settings.feed,
        settings.path_accel,
        limits.speed,
        limits.accel
    );
    Ok(())
}
