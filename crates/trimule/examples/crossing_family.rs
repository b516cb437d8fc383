//! Measures the correction on the generated family of crossings of the library's tests
//! (`tests/library/crossings.rs`, issue 12): failures, the worst ratio of the largest axis
//! change to Eq. 26's `eps_w`, and the surface error of the paper's rule against the minimal
//! rule on the paper's case and on grazes. The same file builds against older versions of the
//! library, which is how the "before" figures were measured.
//!
//! `cargo run --release -p trimule --example crossing_family -- 2000` measures both rules;
//! `-- 2000 paper` or `-- 2000 minimal` one of them (to run the two side by side). Each case
//! that fails is printed with its number in the seed's sequence.

#[path = "../tests/library/crossings.rs"]
mod crossings;

use trimule::path::{CorrectionMethod, CorrectionSettings, ToolPath, correct_path};
use trimule::{PaperCase, TriMule};

/// Eq. 36's end-mill radius of the figures, mm.
const TOOL_RADIUS: f64 = 10.0;

struct Tally {
    cases: usize,
    errors: usize,
    still_singular: usize,
    over_bound: usize,
    worst_crossing: f64,
    worst_graze: f64,
    graze_sum: f64,
    grazes: usize,
}

fn run(method: CorrectionMethod, count: usize) -> Tally {
    let robot = TriMule::default();
    let mut numbers = crossings::Numbers(2026);
    let mut t = Tally {
        cases: 0,
        errors: 0,
        still_singular: 0,
        over_bound: 0,
        worst_crossing: 0.0,
        worst_graze: 0.0,
        graze_sum: 0.0,
        grazes: 0,
    };
    for index in 0..count {
        let spec = numbers.spec(false);
        let path = ToolPath::interpolate(&spec.poses()).expect("the family interpolates");
        let settings = CorrectionSettings {
            samples: 10_000usize.max(2 * (spec.points - 1)),
            method,
            keep_samples: false,
            ..CorrectionSettings::default()
        };
        t.cases += 1;
        let c = match correct_path(&robot, &path, &settings) {
            Ok(c) => c,
            Err(e) => {
                println!("case {index}: {e}");
                t.errors += 1;
                continue;
            }
        };
        let v = crossings::verdict(&path, &c.path);
        let ratio = v.axis_change / v.eps_w();
        if v.eps_min_after < crossings::EPS {
            println!("case {index}: left in the cone, {v:?}");
            t.still_singular += 1;
            continue;
        }
        let straddle = v.straddle(&spec);
        if spec.is_crossing() {
            t.worst_crossing = t.worst_crossing.max(ratio);
            if ratio > 1.05 + straddle {
                println!("case {index}: {ratio:.4} eps_w (straddle {straddle:.4}), {spec:?}");
                t.over_bound += 1;
            }
        } else {
            t.worst_graze = t.worst_graze.max(ratio);
            t.graze_sum += ratio;
            t.grazes += 1;
        }
    }
    t
}

fn main() {
    let count: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1000);
    let only = std::env::args().nth(2);
    let rules = [
        ("default rule", "minimal", CorrectionSettings::default().method),
        ("paper's rule (Eq. 26)", "paper", CorrectionMethod::VariableSingularAxis),
    ];
    for (name, _, method) in rules.iter().filter(|r| only.as_deref().is_none_or(|o| o == r.1)) {
        let t = run(*method, count);
        println!(
            "{name}: {} cases; {} errors, {} left in the cone, {} crossings over 1.05 eps_w; worst crossing {:.4} eps_w; grazes: worst {:.4}, mean {:.4} eps_w over {}",
            t.cases,
            t.errors,
            t.still_singular,
            t.over_bound,
            t.worst_crossing,
            t.worst_graze,
            t.graze_sum / t.grazes.max(1) as f64,
            t.grazes
        );
    }
    let robot = TriMule::default();
    let path = PaperCase::default().tool_path().expect("the paper's arc");
    for (name, _, method) in rules.iter().filter(|r| only.as_deref().is_none_or(|o| o == r.1)) {
        let settings = CorrectionSettings { method: *method, ..CorrectionSettings::default() };
        let c = correct_path(&robot, &path, &settings).expect("the paper's arc corrects");
        let v = crossings::verdict(&path, &c.path);
        println!(
            "paper's case, {name}: largest axis change {:.6e} rad, surface error {:.4} um (r = {TOOL_RADIUS} mm), min eps after {:.6e}",
            v.axis_change,
            1e3 * TOOL_RADIUS * v.axis_change.sin(),
            v.eps_min_after
        );
    }
}
