//! The joint programs `paper` and `plan` write, run in LinuxCNC 2.9's headless simulation
//! by the harness in `tests/linuxcnc/` (docs/linuxcnc.md): with the configuration
//! `--linuxcnc` writes, LinuxCNC must run each program without an error, in the planned time
//! within 3 %, on the planned joint path within 0.01 mm and 0.01 degree, and replay the
//! schedule sampled at the servo period exactly. Skipped, saying why, where LinuxCNC (Debian's
//! `linuxcnc-uspace`) is not installed.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::trimule;

const PYTHON: &str = "/usr/bin/python3";

fn harness() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/linuxcnc/lcnc_run.py")
}

/// Runs one job through the harness: its summary, or `None` when LinuxCNC is missing.
fn run(config: &Path, out: &Path, job: &[&str], trajectory: &Path) -> Option<serde_json::Value> {
    let output = Command::new(PYTHON)
        .arg(harness())
        .arg(config)
        .arg(out)
        .args(job)
        .arg("--trajectory")
        .arg(trajectory)
        .args(["--timeout", "300"])
        .output()
        .unwrap();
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

fn joints(v: &serde_json::Value, key: &str) -> Vec<f64> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("no {key} in {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Plans one case with `args` (a `paper` or `plan` command line without its outputs), runs
/// its program in LinuxCNC and checks the run.
fn check_program(dir: &Path, name: &str, args: &[&str]) -> bool {
    let (program, trajectory, config) =
        (dir.join(format!("{name}.ngc")), dir.join(format!("{name}.csv")), dir.join(name));
    trimule()
        .args(args)
        .arg("--program")
        .arg(&program)
        .arg("--trajectory")
        .arg(&trajectory)
        .arg("--linuxcnc")
        .arg(&config)
        .assert()
        .success();
    let Some(v) = run(
        &config,
        &dir.join(format!("{name}-run")),
        &["--program", program.to_str().unwrap()],
        &trajectory,
    ) else {
        return false;
    };
    let blocks =
        std::fs::read_to_string(&program).unwrap().lines().filter(|l| l.contains(" G0")).count();
    eprintln!(
        "{name}: {blocks} blocks, planned {} s, LinuxCNC {} s, ratio {}, path deviation {:?}, joint difference at the same time {:?}",
        v["planned_time_s"],
        v["run_time_s"],
        v["time_ratio"],
        v["largest_path_deviation"],
        v["largest_joint_difference"]
    );
    assert_eq!(v["ok"], true, "{name}: {v}");
    assert_eq!(v["errors"].as_array().map(Vec::len), Some(0), "{name}: {v}");
    let ratio = v["time_ratio"].as_f64().unwrap();
    assert!((ratio - 1.0).abs() <= 0.03, "{name}: LinuxCNC took {ratio} times the planned time");
    for (k, d) in joints(&v, "largest_path_deviation").iter().enumerate() {
        assert!(*d <= 0.01, "{name}: joint {k} leaves the planned path by {d}");
    }
    true
}

#[test]
fn linuxcnc_runs_the_programs_in_their_time_and_on_their_path() {
    if !Path::new(PYTHON).exists() {
        eprintln!("linuxcnc skipped: no {PYTHON} (LinuxCNC's Python)");
        return;
    }
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("linuxcnc");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    if !check_program(&dir, "paper", &["paper", "-q"]) {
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
        check_program(&dir, name, &["plan", "-q", path.to_str().unwrap()]);
    }

    // The playback: the paper's schedule sampled at the servo period, through streamer.0.
    let (trajectory, config) = (dir.join("paper-1ms.csv"), dir.join("paper-1ms"));
    trimule()
        .args(["paper", "-q", "--period", "0.001", "--trajectory"])
        .arg(&trajectory)
        .arg("--linuxcnc")
        .arg(&config)
        .assert()
        .success();
    let v = run(
        &config,
        &dir.join("paper-playback"),
        &["--playback", trajectory.to_str().unwrap()],
        &trajectory,
    )
    .unwrap();
    eprintln!(
        "paper playback: ratio {}, joint difference {:?}",
        v["time_ratio"], v["largest_joint_difference"]
    );
    assert_eq!(v["ok"], true, "{v}");
    assert!((v["time_ratio"].as_f64().unwrap() - 1.0).abs() < 1e-3, "{v}");
    for (k, d) in joints(&v, "largest_joint_difference").iter().enumerate() {
        assert!(*d <= 0.01, "playback: joint {k} is {d} off the trajectory at the same time");
    }
}
