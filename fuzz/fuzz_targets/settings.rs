//! Fuzzes the settings a CAM job takes (what `check`, `fix` and `plan` turn their options
//! into) together with a short CSV tool path: nothing may panic, and the work stays within
//! the cap the settings give, decided before it starts, whatever the feeds, periods and
//! sampling densities.
//!
//! The first 64 bytes are eight little-endian `f64`s (settings), the rest a CSV tool path.
//! Settings are taken within the command line's documented ranges
//! (crates/trimule-cli/src/options.rs), as the commands would pass them.

#![no_main]

use libfuzzer_sys::fuzz_target;
use trimule::cam::auto_placement;
use trimule::formats::read_cl_csv;
use trimule::{CamJob, CamSettings, TriMule};

/// `v` mapped into `[low, high]` (NaN to `low`), on a log scale when `log`.
fn within(v: f64, low: f64, high: f64, log: bool) -> f64 {
    let t = if v.is_finite() { v.abs().fract() } else { 0.0 };
    if log { low * (high / low).powf(t) } else { low + (high - low) * t }
}

fuzz_target!(|data: &[u8]| {
    if data.len() < 64 {
        return;
    }
    let f: Vec<f64> =
        data[..64].chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect();
    let Ok(program) = read_cl_csv(&data[64..]) else { return };
    if program.points.len() > 64 {
        return;
    }
    let mut settings = CamSettings::default();
    settings.correction.eps_threshold = within(f[0], 1e-6, 0.49, true);
    settings.samples_per_mm = within(f[1], 1e-3, 1000.0, true);
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let per_span = within(f[2], 1.0, 1000.0, true) as usize;
    settings.samples_per_span = per_span;
    settings.default_feed = within(f[3], 0.01, 2000.0, true);
    settings.path_accel = within(f[4], 1.0, 1e5, true);
    settings.periods = trimule::motion::Periods::for_control(within(f[5], 1e-4, 1.0, true));
    settings.schedule.limit_fraction = within(f[6], 0.01, 1.0, false);
    // A small cap keeps each run short: the point is that it holds.
    settings.max_samples = 500;
    let robot = TriMule::default();
    let frame = auto_placement(&robot, &program);
    let job = CamJob::new(&robot, &program, &frame, &settings);
    let _ = job.check();
    if f[7].is_sign_negative() {
        if let Ok(plan) = job.plan(false) {
            // Whatever was planned was checked: a sample beyond the stroke is never silent.
            let beyond = plan
                .samples
                .iter()
                .filter(|(_, j)| trimule::Robot::check_stroke(&robot, j).is_err())
                .count();
            assert_eq!(beyond, plan.samples_out_of_reach);
        }
    } else {
        let _ = job.fix();
    }
});
