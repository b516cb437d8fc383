//! The joint programs `paper` and `plan` write, run in LinuxCNC 2.9's headless simulation
//! by the harness in `tests/linuxcnc/` (docs/linuxcnc.md). By the default route of
//! `--linuxcnc` (the playback: the operator's `trimule.ngc`, whose M100 plays the plan at the
//! servo period), LinuxCNC must run each motion without an error, in the cycle time trimule
//! reports within 3 %, within 0.01 mm and 0.01 degree of the planned joints at the same
//! instant, and command no joint more than 5 % beyond its speed or acceleration limit at the
//! 1 ms servo period; paused or aborted half-way, it must bring every joint to rest on a
//! planned sample within 5 % of its limits and end the program saying so. By the planner
//! route (`--linuxcnc-route planner`), each program runs in the cycle time within 3 %, on the
//! planned joint path within 0.01 mm and 0.01 degree, with
//! its tool tip (forward kinematics of LinuxCNC's commanded joints) within the plan's own
//! simulated deviation of the path; its peak commanded speeds and accelerations are printed
//! (they exceed the limits at junctions). Skipped, saying why, where LinuxCNC (Debian's
//! `linuxcnc-uspace`) is not installed.

use std::path::{Path, PathBuf};
use std::process::Command;

use nalgebra::Vector3;
use trimule::robot::Joints;
use trimule::{Machine, Robot as _};

use crate::trimule;

const PYTHON: &str = "/usr/bin/python3";

fn harness() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/linuxcnc/lcnc_run.py")
}

/// Runs one job through the harness, compared with `trajectory` when given: its summary, or
/// `None` when LinuxCNC is missing.
pub(crate) fn run(
    config: &Path,
    out: &Path,
    job: &[&str],
    trajectory: Option<&Path>,
) -> Option<serde_json::Value> {
    let mut command = Command::new(PYTHON);
    command.arg(harness()).arg(config).arg(out).args(job).args(["--timeout", "300"]);
    if let Some(trajectory) = trajectory {
        command.arg("--trajectory").arg(trajectory);
    }
    let output = command.output().unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    if output.status.code() == Some(77) {
        eprintln!("linuxcnc skipped: {}", stdout.trim());
        return None;
    }
    assert!(
        output.status.success(),
        "{job:?}: {stdout}\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    Some(serde_json::from_str(&stdout).unwrap())
}

pub(crate) fn numbers(v: &serde_json::Value, key: &str) -> Vec<f64> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("no {key} in {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// What trimule reported for the program it wrote.
pub(crate) struct Planned {
    /// The cycle time, s.
    cycle_time_s: f64,
    /// The cutting stretches, s from the start: where the path is programmed.
    cuts: Vec<(f64, f64)>,
    /// The largest simulated tip deviation of the plan (1 ms machining simulation), mm.
    deviation_mm: f64,
}

/// The paper's figures from `paper --format json`: the scheduled motion it writes.
fn paper_figures(v: &serde_json::Value) -> Planned {
    let s = &v["scheduled"];
    let cycle_time_s = s["cycle_time_s"].as_f64().unwrap();
    Planned {
        cycle_time_s,
        cuts: vec![(0.0, cycle_time_s)],
        deviation_mm: s["max_deviation_mm"].as_f64().unwrap(),
    }
}

/// A file's figures from `plan --simulate --format json`. The plan's simulated deviation is
/// measured against the programmed path, which its spline models within the fit deviation: the
/// two together bound the plan's own tip's distance from the path it planned.
pub(crate) fn plan_figures(v: &serde_json::Value) -> Planned {
    let moves = v["moves"].as_array().unwrap();
    Planned {
        cycle_time_s: v["cycle_time_s"].as_f64().unwrap(),
        cuts: moves
            .iter()
            .map(|m| (m["start_s"].as_f64().unwrap(), m["end_s"].as_f64().unwrap()))
            .collect(),
        deviation_mm: moves
            .iter()
            .map(|m| {
                m["max_deviation_mm"].as_f64().unwrap()
                    + m["fit_deviation"]["tip_mm"].as_f64().unwrap()
            })
            .fold(0.0, f64::max),
    }
}

/// Tool tips by forward kinematics, each row solved from the previous one's passive joints.
fn tips(robot: &Machine, joints: &[Joints]) -> Vec<Vector3<f64>> {
    let mut seed = robot.home();
    joints
        .iter()
        .map(|q| {
            let fk = robot.forward(q, &seed).unwrap();
            seed = fk.passive;
            fk.pose.tip()
        })
        .collect()
}

/// Rows of a CSV of numbers after its header.
fn rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .skip(1)
        .filter(|l| !l.is_empty())
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect()
}

fn distance_to_segment(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let ab = b - a;
    let den = ab.norm_squared();
    let f = if den == 0.0 { 0.0 } else { ((p - a).dot(&ab) / den).clamp(0.0, 1.0) };
    (p - (a + f * ab)).norm()
}

/// Subdivisions of each control period in the reference path.
const SUBDIVISIONS: usize = 10;

/// The path through the planned samples' tool tips (each the inverse kinematics of a path
/// point, so each on the path): a uniform Catmull-Rom cubic through them, evaluated
/// `SUBDIVISIONS` times per period, with the times of those points. Between samples the
/// cubic is within O(h^4) of the path, where a chord is within O(h^2).
fn reference_path(robot: &Machine, trajectory: &str) -> (Vec<f64>, Vec<Vector3<f64>>) {
    let rows = rows(trajectory);
    let points = tips(
        robot,
        &rows
            .iter()
            .map(|r| Joints::from_array(std::array::from_fn(|k| r[k + 1])))
            .collect::<Vec<_>>(),
    );
    let n = points.len();
    let (mut times, mut path) = (Vec::new(), Vec::new());
    for k in 0..n - 1 {
        let (p0, p1, p2, p3) =
            (points[k.saturating_sub(1)], points[k], points[k + 1], points[(k + 2).min(n - 1)]);
        for j in 0..SUBDIVISIONS {
            #[allow(clippy::cast_precision_loss)]
            let s = j as f64 / SUBDIVISIONS as f64;
            let q = 0.5
                * (2.0 * p1
                    + (p2 - p0) * s
                    + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * (s * s)
                    + (3.0 * p1 - p0 - 3.0 * p2 + p3) * (s * s * s));
            times.push(rows[k][0] + s * (rows[k + 1][0] - rows[k][0]));
            path.push(q);
        }
    }
    times.push(rows[n - 1][0]);
    path.push(points[n - 1]);
    (times, path)
}

/// The polyline through a trajectory's tool tips, with their times.
fn polyline(robot: &Machine, trajectory: &str) -> (Vec<f64>, Vec<Vector3<f64>>) {
    let rows = rows(trajectory);
    let joints: Vec<Joints> =
        rows.iter().map(|r| Joints::from_array(std::array::from_fn(|k| r[k + 1]))).collect();
    (rows.iter().map(|r| r[0]).collect(), tips(robot, &joints))
}

/// The tool-tip deviation of LinuxCNC's commanded joints (`joints.csv` of the run, one row
/// per servo period from the sample before the first move, aligned with the trajectory's
/// start) inside the cutting stretches `cuts`, from the reference path `(times, path)`: the
/// distance of each tip to that polyline, searched near the segment the previous tip was
/// nearest (2 s of the reference ahead, 0.5 s back: a reference may be timed differently);
/// and the polyline's own distance from its curve, bounded by the largest sagitta of three
/// consecutive points (the part of their second difference across the chord).
fn tip_deviation(
    robot: &Machine,
    run_dir: &Path,
    (times, path): &(Vec<f64>, Vec<Vector3<f64>>),
    period: f64,
    cuts: &[(f64, f64)],
) -> (f64, f64) {
    let dt = times[1] - times[0];
    let in_cut = |t: f64| cuts.iter().any(|(a, b)| (*a..=*b).contains(&t));
    let linuxcnc = rows(&std::fs::read_to_string(run_dir.join("joints.csv")).unwrap());
    let linuxcnc_tips = tips(
        robot,
        &linuxcnc
            .iter()
            .map(|r| Joints::from_array(std::array::from_fn(|k| r[k])))
            .collect::<Vec<_>>(),
    );
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let (back, ahead) = ((0.5 / dt).round() as usize, (2.0 / dt).round() as usize);
    let (mut at, mut deviation) = (0_usize, 0.0_f64);
    for (i, p) in linuxcnc_tips.iter().enumerate() {
        let (s, nearest) = (at.saturating_sub(back)..(at + ahead).min(path.len() - 1))
            .map(|s| (s, distance_to_segment(p, &path[s], &path[s + 1])))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        at = s;
        #[allow(clippy::cast_precision_loss)]
        if in_cut(i as f64 * period) {
            deviation = deviation.max(nearest);
        }
    }
    let sagitta = path
        .windows(3)
        .zip(&times[1..])
        .filter(|(_, t)| in_cut(**t))
        .map(|(w, _)| {
            let (second, chord) = (w[0] - 2.0 * w[1] + w[2], w[2] - w[0]);
            let across = if chord.norm() > 0.0 {
                let e = chord.normalize();
                second - second.dot(&e) * e
            } else {
                second
            };
            across.norm() / 8.0
        })
        .fold(0.0, f64::max);
    (deviation, sagitta)
}

/// Plans one case with `args` (a `paper` or `plan` command line without its outputs, whose
/// JSON `figures` reads) on `robot`, runs its program in LinuxCNC and checks the run; returns
/// the run's summary, or `None` when LinuxCNC is missing.
pub(crate) fn check_program(
    robot: &Machine,
    dir: &Path,
    name: &str,
    args: &[&str],
    fine: Option<&str>,
    figures: fn(&serde_json::Value) -> Planned,
) -> Option<serde_json::Value> {
    let (program, trajectory, config) =
        (dir.join(format!("{name}.ngc")), dir.join(format!("{name}.csv")), dir.join(name));
    let output = trimule()
        .args(args)
        .args(["--format", "json", "--program"])
        .arg(&program)
        .arg("--trajectory")
        .arg(&trajectory)
        .arg("--linuxcnc")
        .arg(&config)
        .args(["--linuxcnc-route", "planner"])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let summary: serde_json::Value = serde_json::from_slice(&output).unwrap();
    let planned = figures(&summary);
    let run_dir = dir.join(format!("{name}-run"));
    let names = trimule::Robot::machine(robot).names().join(",");
    let job = ["--program", program.to_str().unwrap(), "--names", &names];
    let v = run(&config, &run_dir, &job, Some(&trajectory))?;
    let program_text = std::fs::read_to_string(&program).unwrap();
    let trajectory_text = std::fs::read_to_string(&trajectory).unwrap();
    let blocks = crate::assert_program_follows(robot, &program_text, &trajectory_text)
        + program_text.lines().filter(|l| l.contains(" G04 ")).count();
    let run_time = v["run_time_s"].as_f64().unwrap();
    let ratio = run_time / planned.cycle_time_s;
    let period = v["servo_period_s"].as_f64().unwrap();
    let (tip, sagitta) = tip_deviation(
        robot,
        &run_dir,
        &reference_path(robot, &trajectory_text),
        period,
        &planned.cuts,
    );
    if let Some(fine) = fine {
        // The cubic through the 10 ms path points against the path planned at 1 ms (whose
        // polyline is itself within its sagitta of the path): the same deviation.
        let (at_1ms, sagitta_1ms) =
            tip_deviation(robot, &run_dir, &polyline(robot, fine), period, &planned.cuts);
        eprintln!(
            "{name}: against the 1 ms path {at_1ms:.6} mm (+ {sagitta_1ms:.6}), against the cubic {tip:.6} mm"
        );
        assert!((at_1ms - tip).abs() <= 1e-5 + sagitta_1ms, "{name}: {at_1ms} vs {tip}");
    }
    eprintln!(
        "{name}: {blocks} blocks, planned {} s, LinuxCNC {run_time} s, ratio {ratio:.5}, path \
         deviation {:?}, joint difference at the same time {:?}, tip deviation by FK {tip:.5} mm \
         (+ {sagitta:.5} mm polyline) against the plan's {:.5} mm",
        planned.cycle_time_s,
        v["largest_path_deviation"],
        v["largest_joint_difference"],
        planned.deviation_mm
    );
    eprintln!(
        "{name}: LinuxCNC {} ms behind the trajectory at best, then joint difference at the \
         same time {:?}",
        v["lag_s"].as_f64().unwrap_or(f64::NAN) * 1e3,
        v["largest_joint_difference_after_lag"]
    );
    let (speed, accel) = peak_ratios(robot, &v);
    eprintln!(
        "{name} (planner route): peak commanded speed / limit {speed:.3?}, acceleration / limit \
         {accel:.3?}"
    );
    assert_eq!(v["ok"], true, "{name}: {v}");
    assert_eq!(v["errors"].as_array().map(Vec::len), Some(0), "{name}: {v}");
    assert!((ratio - 1.0).abs() <= 0.03, "{name}: LinuxCNC took {ratio} times the planned time");
    for (k, d) in numbers(&v, "largest_path_deviation").iter().enumerate() {
        assert!(*d <= 0.01, "{name}: joint {k} leaves the planned path by {d}");
    }
    assert!(
        tip + sagitta <= planned.deviation_mm,
        "{name}: LinuxCNC's tool tip leaves the path by up to {tip} + {sagitta} mm, the plan \
         by {} mm",
        planned.deviation_mm
    );
    Some(v)
}

/// Each joint's peak commanded speed and acceleration at the servo period (the harness's
/// finite differences of LinuxCNC's samples, mm and degrees) over its limit.
pub(crate) fn peak_ratios(robot: &Machine, v: &serde_json::Value) -> ([f64; 5], [f64; 5]) {
    let limits = robot.limits();
    let unit = |j: usize, x: f64| if j < 3 { x } else { x.to_degrees() };
    let (speed, accel) = (numbers(v, "peak_speed"), numbers(v, "peak_accel"));
    (
        std::array::from_fn(|j| speed[j] / unit(j, limits.speed[j])),
        std::array::from_fn(|j| accel[j] / unit(j, limits.accel[j])),
    )
}

/// Runs the operator's program of a playback configuration (`config`, as `--linuxcnc` writes
/// it by default for a motion planned at the servo period, `trajectory`) and checks it: no
/// error, the planned time within 3 %, the planned joints at the same instant within 0.01 mm
/// and 0.01 degree, no joint commanded more than 5 % beyond its speed or acceleration limit.
pub(crate) fn check_playback(
    robot: &Machine,
    config: &Path,
    run_dir: &Path,
    name: &str,
    trajectory: &Path,
) -> Option<serde_json::Value> {
    let program = config.join(trimule::formats::PLAYBACK_PROGRAM);
    let names = trimule::Robot::machine(robot).names().join(",");
    let job = ["--program", program.to_str().unwrap(), "--names", &names];
    let v = run(config, run_dir, &job, Some(trajectory))?;
    let (speed, accel) = peak_ratios(robot, &v);
    eprintln!(
        "{name} (playback, the default route): LinuxCNC {} s for {} s (ratio {}), joint \
         difference at the same time {:?}, peak commanded speed / limit {speed:.3?}, \
         acceleration / limit {accel:.3?}",
        v["run_time_s"], v["planned_time_s"], v["time_ratio"], v["largest_joint_difference"]
    );
    assert_eq!(v["ok"], true, "{name}: {v}");
    assert_eq!(v["errors"].as_array().map(Vec::len), Some(0), "{name}: {v}");
    let ratio = v["time_ratio"].as_f64().unwrap();
    assert!((ratio - 1.0).abs() <= 0.03, "{name}: LinuxCNC took {ratio} times the planned time");
    for (k, d) in numbers(&v, "largest_joint_difference").iter().enumerate() {
        assert!(*d <= 0.01, "{name}: joint {k} is {d} off the plan at the same time");
    }
    assert_within_limits(name, &speed, &accel);
    Some(v)
}

/// Every joint's peak commanded speed and acceleration over its limit (`peak_ratios`) within
/// 1.05.
fn assert_within_limits(name: &str, speed: &[f64; 5], accel: &[f64; 5]) {
    for j in 0..5 {
        assert!(speed[j] <= 1.05, "{name}: joint {j} commanded at {} times its speed", speed[j]);
        assert!(accel[j] <= 1.05, "{name}: joint {j} commanded at {} times its accel", accel[j]);
    }
}

/// A fresh directory `name` in the tests' target directory with the paper's schedule at the
/// servo period and its default-route configuration, as (directory, trajectory,
/// configuration); `None`, saying why, without LinuxCNC's Python.
fn paper_at_servo_period(name: &str) -> Option<(PathBuf, PathBuf, PathBuf)> {
    if !Path::new(PYTHON).exists() {
        eprintln!("linuxcnc skipped: no {PYTHON} (LinuxCNC's Python)");
        return None;
    }
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let (trajectory, config) = (dir.join("paper-1ms.csv"), dir.join("paper-1ms"));
    trimule()
        .args(["paper", "-q", "--period", "0.001", "--trajectory"])
        .arg(&trajectory)
        .arg("--linuxcnc")
        .arg(&config)
        .assert()
        .success();
    Some((dir, trajectory, config))
}

#[test]
fn linuxcnc_runs_the_programs_in_their_time_and_on_their_path() {
    // The paper's schedule at the servo period: for the default route, and as a check of
    // the reference path the tip deviation is measured against.
    let Some((dir, trajectory, config)) = paper_at_servo_period("linuxcnc") else { return };
    let paper_1ms = std::fs::read_to_string(&trajectory).unwrap();
    let trimule_machine = Machine::default();
    // The default route first: the operator's program plays the plan.
    let Some(_) =
        check_playback(&trimule_machine, &config, &dir.join("paper-default"), "paper", &trajectory)
    else {
        return;
    };
    let paper = check_program(
        &trimule_machine,
        &dir,
        "paper",
        &["paper", "-q"],
        Some(&paper_1ms),
        paper_figures,
    );
    if paper.is_none() {
        return;
    }
    let data = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data");
    // One file whose tool axis changes on every line, one with a singular domain corrected.
    for file in ["goto-pathdata2.txt", "goto-tool_path_data3.txt"] {
        let path = data.join(file);
        if !path.exists() {
            eprintln!("linuxcnc: {file} skipped: no reference data at {}", data.display());
            continue;
        }
        let name = file.trim_end_matches(".txt");
        // By the default route, planned at the servo period.
        let (fine, fine_config) =
            (dir.join(format!("{name}-1ms.csv")), dir.join(format!("{name}-1ms")));
        trimule()
            .args(["plan", "-q", path.to_str().unwrap(), "--period", "0.001", "--trajectory"])
            .arg(&fine)
            .arg("--linuxcnc")
            .arg(&fine_config)
            .assert()
            .success();
        let _ = check_playback(
            &trimule_machine,
            &fine_config,
            &dir.join(format!("{name}-default")),
            name,
            &fine,
        );
        let _ = check_program(
            &trimule_machine,
            &dir,
            name,
            &["plan", "-q", "--simulate", path.to_str().unwrap()],
            None,
            plan_figures,
        );
    }
}

/// Pauses, in a second run holds the feed (the HAL signal `feed-hold`), in a third aborts, in a
/// fourth switches the machine off during the paper's playback 5000 samples in (the C axis
/// near its speed limit there) and checks the stop from
/// LinuxCNC's commanded joints at the servo period: no joint beyond 1.05 of its speed or
/// acceleration limit at any sample of the run (the stop among them), the joints at rest at
/// the end where the stream stopped (a planned sample), and the program's end as the operator
/// sees it: after Resume (or the hold's release), its message that the playback was stopped;
/// after Abort (or Machine Off and On), the next Run's message that an earlier one was; the
/// drives back with motion each time.
#[test]
fn linuxcnc_stops_the_playback_within_the_joints_limits() {
    let Some((dir, trajectory, config)) = paper_at_servo_period("linuxcnc-stop") else {
        return;
    };
    let machine = Machine::default();
    // The planned samples in LinuxCNC's units (mm, degrees), and the C axis's speed limit.
    let planned: Vec<Vec<f64>> = rows(&std::fs::read_to_string(&trajectory).unwrap())
        .iter()
        .map(|r| (0..5).map(|j| if j < 3 { r[j + 1] } else { r[j + 1].to_degrees() }).collect())
        .collect();
    let (period, c_limit) = (0.001, machine.limits().speed[3].to_degrees());
    let program = config.join(trimule::formats::PLAYBACK_PROGRAM);
    let names = trimule::Robot::machine(&machine).names().join(",");
    for (kind, message) in [
        ("pause", "the playback was stopped by Pause"),
        ("hold", "the playback was stopped by Pause"),
        ("abort", "an earlier playback was stopped"),
        ("off", "an earlier playback was stopped"),
    ] {
        let job = [
            "--program",
            program.to_str().unwrap(),
            "--names",
            &names,
            "--stop",
            kind,
            "--stop-after",
            "5000",
        ];
        let Some(v) = run(&config, &dir.join(kind), &job, Some(&trajectory)) else {
            return;
        };
        let (speed, accel) = peak_ratios(&machine, &v);
        assert_eq!(v["ok"], true, "{kind}: {v}");
        assert_eq!(v["errors"].as_array().map(Vec::len), Some(0), "{kind}: {v}");
        let messages = v["stop_messages"].as_array().unwrap();
        assert!(
            messages.len() == 1 && messages[0].as_str().unwrap().contains(message),
            "{kind}: {messages:?}"
        );
        assert_eq!(v["signals_at_end"]["playback"], "FALSE", "{kind}: {v}");
        // At rest for the last 0.1 s at least, on a planned sample (halsampler's 1e-6).
        assert!(v["still_samples_at_end"].as_u64().unwrap() >= 100, "{kind}: {v}");
        let end = numbers(&v, "final_joints");
        let distance = |q: &Vec<f64>| (0..5).map(|j| (q[j] - end[j]).abs()).fold(0.0, f64::max);
        let at = (0..planned.len())
            .min_by(|&a, &b| distance(&planned[a]).total_cmp(&distance(&planned[b])))
            .unwrap();
        assert!(distance(&planned[at]) <= 1e-5, "{kind}: at rest {end:?}, off the plan");
        let c_speed = (planned[at + 1][3] - planned[at][3]).abs() / period;
        eprintln!(
            "{kind} {} samples into the playback: at rest on planned sample {at} (C at {:.3} \
             of its speed limit there); peak commanded speed / limit {speed:.4?}, acceleration \
             / limit {accel:.4?}",
            v["stopped_after_samples"],
            c_speed / c_limit
        );
        assert!(c_speed >= 0.5 * c_limit, "{kind}: stopped where C is slow ({c_speed} deg/s)");
        assert_within_limits(kind, &speed, &accel);
    }
}

#[test]
fn the_default_route_writes_the_operators_program_its_m_codes_and_the_stream() {
    let dir = tempfile::tempdir().unwrap();
    let fixture = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../trimule/tests/fixtures/clsf/paper_arc.cls");
    let placement = crate::PAPER_PLACEMENT;
    let (trajectory, config) = (dir.path().join("t.csv"), dir.path().join("lc"));
    trimule()
        .arg("plan")
        .arg(&fixture)
        .args(placement)
        .args(["--period", "0.001", "--trajectory"])
        .arg(&trajectory)
        .arg("--linuxcnc")
        .arg(&config)
        .assert()
        .success();
    let read = |name: &str| std::fs::read_to_string(config.join(name)).unwrap();
    let (program, stream, ini) = (read("trimule.ngc"), read("trimule.stream"), read("trimule.ini"));
    assert!(ini.contains("\nUSER_M_PATH = .\n"), "{ini}");
    // The planner's accelerations are the joints' own by this route: 2000 mm/s^2 for a leg.
    assert!(ini.contains("[AXIS_U]\nMAX_VELOCITY = 250.000000\nMAX_ACCELERATION = 2000.000000\n"));
    #[cfg(unix)]
    for script in ["M100", "M101", "trimule-state"] {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(config.join(script)).unwrap().permissions().mode();
        assert!(mode & 0o100 != 0, "{script} is not executable: {mode:o}");
    }
    assert!(read("M100").contains("halstreamer trimule.stream"));
    // One stream line per trajectory sample, the same joints (mm, degrees).
    let rows = rows(&std::fs::read_to_string(&trajectory).unwrap());
    let lines: Vec<Vec<f64>> =
        stream.lines().map(|l| l.split(' ').map(|x| x.parse().unwrap()).collect()).collect();
    assert_eq!(lines.len(), rows.len());
    for (line, row) in lines.iter().zip(&rows) {
        for j in 0..5 {
            let planned = if j < 3 { row[j + 1] } else { row[j + 1].to_degrees() };
            assert!((line[j] - planned).abs() < 1e-8, "{line:?} against {row:?}");
        }
    }
    // The program goes to the first sample and plays; then, whether the playback played to
    // its end or was stopped, motion's command goes where the drives stand (read from HAL) and
    // the drives go back to motion; a stopped playback ends it with an ABORT message.
    let words =
        |l: &[f64]| format!("U{:.9} V{:.9} W{:.9} C{:.9} A{:.9}", l[0], l[1], l[2], l[3], l[4]);
    let play = format!(
        "\nG0 {}\n(The plan: trimule.stream through streamer.0, in its time, or until a \
         stop.)\nM100\n",
        words(&lines[0])
    );
    assert!(program.contains(&play), "{program}");
    let after = &program[program.find(&play).unwrap() + play.len()..];
    assert!(after.contains("\nM66 P0 L0\n#<played> = #5399\n"), "{program}");
    assert!(after.contains("\nG0 U#<j0> V#<j1> W#<j2> C#<j3> A#<j4>\nM101\nM66 P1 L0\n"));
    assert!(after.ends_with("O101 if [#<played> EQ 0]\n(ABORT, the playback was stopped by Pause, feed hold, Abort or Machine Off: the joints stand where it stopped them. Move clear, then Run again.)\nO101 endif\nM30\n"), "{program}");
    // At another period the playback is refused, saying what to do; the planner route is not.
    trimule()
        .arg("plan")
        .arg(&fixture)
        .args(placement)
        .arg("--linuxcnc")
        .arg(dir.path().join("refused"))
        .assert()
        .failure()
        .stderr(predicates::str::contains("--period 0.001, or --linuxcnc-route planner"));
    assert!(!dir.path().join("refused").exists());
    let planner = dir.path().join("planner");
    trimule()
        .arg("plan")
        .arg(&fixture)
        .args(placement)
        .arg("--linuxcnc")
        .arg(&planner)
        .args(["--linuxcnc-route", "planner"])
        .assert()
        .success();
    let ini = std::fs::read_to_string(planner.join("trimule.ini")).unwrap();
    assert!(
        ini.contains("[AXIS_U]\nMAX_VELOCITY = 250.000000\nMAX_ACCELERATION = 120000.000000\n")
    );
    assert!(!planner.join("trimule.ngc").exists() && !planner.join("M100").exists());
}
