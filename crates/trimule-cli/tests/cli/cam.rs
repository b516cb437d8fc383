//! `trimule check`, `fix` and `plan` on CAM files, from the outside.

use std::path::PathBuf;

use assert_cmd::Command;
use predicates::prelude::*;

use crate::trimule;

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../trimule/tests/fixtures")
}

fn arc() -> PathBuf {
    fixtures().join("clsf/paper_arc.cls")
}

/// The paper's placement, Eq. 34.
const PAPER: [&str; 4] = crate::PAPER_PLACEMENT;

fn json(cmd: &mut Command) -> (i32, serde_json::Value) {
    let out = cmd.output().unwrap();
    let value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "{e}: {}\n{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    });
    (out.status.code().unwrap(), value)
}

#[test]
fn check_reports_the_singular_domain_with_exit_status_3() {
    let (code, v) = json(trimule().arg("check").arg(arc()).args(PAPER).args(["--format", "json"]));
    assert_eq!(code, 3);
    assert_eq!(v["clean"], false);
    assert_eq!(v["summary"]["singular_domains"], 1);
    // Its singular point at theta = 0 is a singular domain, not a point out of reach.
    assert_eq!(v["summary"]["unreachable_points"], 0, "{}", v["summary"]);
    let arc_move = &v["operations"][0]["moves"][0];
    let domain = &arc_move["singular_domains"][0];
    assert!(
        domain["first_line"].as_u64().unwrap() <= 57 && domain["last_line"].as_u64().unwrap() >= 57
    );
    assert!(arc_move["joint_jumps"].as_array().unwrap().len() >= 2);
    assert_eq!(v["placement"]["source"], "given");
    // The text report names the lines too; the one-point move after the arc has no fit.
    trimule().arg("check").arg(arc()).args(PAPER).assert().code(3).stdout(
        predicate::str::contains(
            "singular: near line 57 the tool axis comes within 0.00000 degrees",
        )
        .and(predicate::str::contains("problems found"))
        .and(predicate::str::contains("u 0.").not())
        .and(predicate::str::contains("fit deviation from the programmed path").count(1)),
    );
    // The paper's notation only with --verbose.
    trimule()
        .arg("check")
        .arg(arc())
        .args(PAPER)
        .arg("--verbose")
        .assert()
        .code(3)
        .stdout(predicate::str::contains("(u 0.").and(predicate::str::contains("min eps")));
}

#[test]
fn fix_then_check_finds_no_singular_domain() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fixed.cls");
    let (code, v) = json(
        trimule().arg("fix").arg(arc()).args(PAPER).arg("-o").arg(&out).args(["--format", "json"]),
    );
    assert_eq!(code, 0, "{v}");
    assert_eq!(v["remaining_singular_domains"], 0);
    let lines: Vec<u64> = v["corrections"][0]["changed_lines"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l.as_u64().unwrap())
        .collect();
    assert_eq!(lines, (54..=62).collect::<Vec<_>>());
    assert!(v["corrections"][0]["surface_error_mm"].as_f64().unwrap() < 0.01);
    let (before, after) =
        (std::fs::read_to_string(arc()).unwrap(), std::fs::read_to_string(&out).unwrap());
    // The first line records the placement the file was corrected for; the rest follows.
    let (placement, after) = after.split_once('\n').unwrap();
    assert!(
        placement.starts_with("$$ trimule placement rotation=-1,0,0,0,1,0,0,0,-1 offset=0,0,1350")
    );
    for (k, (a, b)) in before.lines().zip(after.lines()).enumerate() {
        if a != b {
            assert!(lines.contains(&(k as u64 + 1)), "line {} changed", k + 1);
        }
    }
    let (code, v) = json(trimule().arg("check").arg(&out).args(PAPER).args(["--format", "json"]));
    assert_eq!(v["summary"]["singular_domains"], 0);
    assert_eq!(v["summary"]["joint_jumps"], 0);
    // What remains is the constant feed's joint speeds near the singular pass: a warning,
    // which --strict-feed makes a problem.
    assert_eq!(code, 0);
    assert_eq!(v["summary"]["moves_over_limits"], 1);
    trimule().arg("check").arg(&out).args(PAPER).arg("--strict-feed").assert().code(3);
    // Without a placement, the check of the fixed file uses the one it records.
    let (code, v) = json(trimule().arg("check").arg(&out).args(["--format", "json"]));
    assert_eq!((code, v["summary"]["singular_domains"].as_u64()), (0, Some(0)));
    assert_eq!(v["placement"]["source"], "from the file");
    assert_eq!(v["placement"]["offset_mm"], serde_json::json!([0.0, 0.0, 1350.0]));
}

#[test]
fn fix_on_a_clean_file_writes_it_unchanged() {
    let dir = tempfile::tempdir().unwrap();
    let input = fixtures().join("clsf/five_axis.cls");
    let out = dir.path().join("same.cls");
    trimule()
        .arg("fix")
        .arg(&input)
        .arg("-o")
        .arg(&out)
        .assert()
        .success()
        .stdout(predicate::str::contains("written with no tool axis changed"))
        .stderr(predicate::str::contains(format!("wrote {}", out.display())));
    // The placement comment, then the file byte for byte.
    let written = std::fs::read(&out).unwrap();
    let end = written.iter().position(|&b| b == b'\n').unwrap();
    assert!(written.starts_with(b"$$ trimule placement rotation="));
    assert_eq!(std::fs::read(&input).unwrap(), &written[end + 1..]);
}

#[test]
fn csv_paths_are_checked_and_fixed_too() {
    let dir = tempfile::tempdir().unwrap();
    // The paper's arc as a CSV path, from the CLSF fixture's GOTOs.
    let mut csv = String::from("x,y,z,i,j,k,feed\n");
    for line in std::fs::read_to_string(arc()).unwrap().lines().filter(|l| l.starts_with("GOTO/")) {
        let numbers: Vec<&str> = line[5..].split(',').collect();
        if numbers.len() == 6 {
            csv.push_str(&format!("{},1200\n", numbers.join(",")));
        }
    }
    let input = dir.path().join("arc.csv");
    std::fs::write(&input, &csv).unwrap();
    let (code, v) = json(trimule().arg("check").arg(&input).args(PAPER).args(["--format", "json"]));
    assert_eq!((code, v["summary"]["singular_domains"].as_u64()), (3, Some(1)));
    let out = dir.path().join("fixed.csv");
    let (code, v) = json(
        trimule().arg("fix").arg(&input).args(PAPER).arg("-o").arg(&out).args(["--format", "json"]),
    );
    assert_eq!((code, v["remaining_singular_domains"].as_u64()), (0, Some(0)));
    let fixed = std::fs::read_to_string(&out).unwrap();
    assert_eq!(fixed.lines().count(), csv.lines().count());
    assert_eq!(fixed.lines().next(), Some("x,y,z,i,j,k,feed"));
}

#[test]
fn plan_writes_a_program_within_the_joint_limits() {
    let dir = tempfile::tempdir().unwrap();
    let (nc, traj) = (dir.path().join("arc.nc"), dir.path().join("arc.csv"));
    let (code, v) = json(
        trimule()
            .arg("plan")
            .arg(arc())
            .args(PAPER)
            .arg("--program")
            .arg(&nc)
            .arg("--trajectory")
            .arg(&traj)
            .args(["--simulate", "--format", "json"]),
    );
    assert_eq!(code, 0, "{v}");
    assert_eq!(v["limit_violations"], 0);
    assert_eq!(v["moves"][0]["singular_domains_corrected"], 1);
    assert!(v["moves"][0]["max_deviation_mm"].as_f64().unwrap() <= 0.05);
    for joint in ["q1", "q2", "q3", "theta4", "theta5"] {
        assert!(v["peak_ratio"][joint].as_f64().unwrap() <= 1.0 + 1e-9, "{joint}");
    }
    let program = std::fs::read_to_string(&nc).unwrap();
    let trajectory = std::fs::read_to_string(&traj).unwrap();
    crate::assert_program_follows(&trimule::Machine::default(), &program, &trajectory);
    assert_eq!(v["samples"].as_u64().unwrap() as usize, trajectory.lines().count() - 1);
    assert!(program.contains("(placement given:"));
}

#[test]
fn every_reference_file_is_checked_with_a_documented_status() {
    let data = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data");
    let Ok(entries) = std::fs::read_dir(&data) else {
        eprintln!("skipped: no reference data at {}", data.display());
        return;
    };
    let mut checked = 0;
    for entry in entries {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "md") {
            continue;
        }
        let out = trimule().arg("check").arg(&path).output().unwrap();
        let code = out.status.code().unwrap();
        assert!(
            code == 0 || code == 3,
            "{}: exit {code}: {}",
            path.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(String::from_utf8_lossy(&out.stdout).contains("placement automatic"));
        checked += 1;
    }
    assert!(checked >= 7);
}

#[test]
fn malformed_files_are_errors_with_file_and_line_never_panics() {
    let mut count = 0;
    for entry in std::fs::read_dir(fixtures().join("malformed")).unwrap() {
        let path = entry.unwrap().path();
        if path.file_name().is_some_and(|n| n.to_string_lossy().starts_with('.')) {
            continue;
        }
        let out = trimule().arg("check").arg(&path).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{}: {stderr}", path.display());
        assert!(!stderr.contains("panicked"), "{}: {stderr}", path.display());
        assert!(
            stderr.contains(&*path.file_name().unwrap().to_string_lossy()),
            "{}: {stderr}",
            path.display()
        );
        assert!(stderr.contains("line "), "{}: {stderr}", path.display());
        assert!(out.stdout.is_empty());
        count += 1;
    }
    assert!(count >= 30, "{count} malformed inputs");
    // A 10 MB line and a file cut off inside a record.
    let dir = tempfile::tempdir().unwrap();
    let long = dir.path().join("long.cls");
    std::fs::write(&long, format!("GOTO/{}1,2,3\n", "9".repeat(10 << 20))).unwrap();
    trimule().arg("check").arg(&long).assert().code(1).stderr(predicate::str::contains("line 1"));
}

#[test]
fn bad_placements_and_settings_are_errors() {
    let cases: [(&[&str], &str); 4] = [
        (&["--workpiece-rotation", "1,0,0,0,1,0,0,0,2", "--workpiece-offset", "0,0,0"], "rotation"),
        (&["--workpiece-rotation", "1,0,0", "--workpiece-offset", "0,0,0"], "9 numbers"),
        (&["--workpiece-offset", "0,0,0"], "go together"),
        (&["--eps-threshold", "0"], "--eps-threshold"),
    ];
    for (args, message) in cases {
        trimule()
            .arg("check")
            .arg(arc())
            .args(args)
            .assert()
            .code(1)
            .stderr(predicate::str::contains(message));
    }
    trimule()
        .args(["check", "/nonexistent.cls"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("cannot read"));
}

#[test]
fn report_of_a_cam_file_is_one_self_contained_page() {
    let dir = tempfile::tempdir().unwrap();
    let page = dir.path().join("arc.html");
    trimule().arg("report").arg(arc()).args(PAPER).arg("-o").arg(&page).assert().success();
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert_eq!(html.matches("<svg").count(), 6, "the path, the joints over time, Figs. 7-10");
    assert!(html.contains("singular domains (lines)") && html.contains("1 (57)"));
    // Self-contained: the 3-D view's data and script are in the page, nothing is fetched.
    assert_eq!(html.matches("<script").count(), 2);
    assert!(html.contains("<script type=\"application/json\" id=\"view-data\">"));
    for external in ["<link", "src=", "@import", "url(", "http://", "https://"] {
        let outside_svg_namespace = html.replace("xmlns=\"http://www.w3.org/2000/svg\"", "");
        assert!(!outside_svg_namespace.contains(external), "{external}");
    }
    let script = html.split("<script>").nth(1).and_then(|s| s.split("</script>").next()).unwrap();
    assert!(script.len() < 60_000, "the view's script: {} bytes", script.len());
    assert!(html.contains("Moves that need attention"));
}

/// Generated crossings of each kind (`crossings.rs`), written as CSV and as CLSF at a slow
/// feed (6 mm/min, so the C axis's turn past the singular axis stays within its limits at
/// the programmed feed): `fix` then `check` exits 0 with no singular domain.
#[test]
fn fix_then_check_is_clean_on_generated_crossings_of_each_kind() {
    use crate::crossings::{Kind, Spec, clsf, csv};
    let base = |kind: f64, graze: f64, at: f64| {
        let mut spec = Spec::from_unit(
            &[kind, 0.1, at, graze, 0.5, 0.4, 0.3, 0.5, 0.2, 0.7, 0.5, 0.02],
            false,
        );
        spec.points = 20;
        spec
    };
    let cases = [
        ("arc", base(0.1, 0.9, 0.6)),
        ("line", base(0.5, 0.9, 0.6)),
        ("pair", base(0.9, 0.9, 0.6)),
        ("graze", base(0.1, 0.2, 0.6)),
        ("first span", base(0.5, 0.9, 0.1)),
        ("last span", base(0.1, 0.9, 0.25)),
    ];
    assert_eq!(cases[2].1.kind, Kind::Pair);
    assert!(cases[3].1.graze.is_some());
    let dir = tempfile::tempdir().unwrap();
    for (name, spec) in cases {
        let poses = spec.poses();
        for (ext, text) in [("csv", csv(&poses, 6.0)), ("cls", clsf(&poses, 6.0))] {
            let input = dir.path().join(format!("{}.{ext}", name.replace(' ', "_")));
            std::fs::write(&input, text).unwrap();
            let (code, v) =
                json(trimule().arg("check").arg(&input).args(PAPER).args(["--format", "json"]));
            let domains = v["summary"]["singular_domains"].as_u64().unwrap();
            assert!(code == 3 && domains >= 1, "{name} {ext}: {v}");
            let out = dir.path().join(format!("fixed_{}.{ext}", name.replace(' ', "_")));
            let (code, v) = json(
                trimule()
                    .arg("fix")
                    .arg(&input)
                    .args(PAPER)
                    .arg("-o")
                    .arg(&out)
                    .args(["--format", "json"]),
            );
            assert_eq!(
                (code, v["remaining_singular_domains"].as_u64()),
                (0, Some(0)),
                "{name} {ext}: {v}"
            );
            let (code, v) =
                json(trimule().arg("check").arg(&out).args(PAPER).args(["--format", "json"]));
            assert_eq!(v["summary"]["singular_domains"], 0, "{name} {ext}: {v}");
            assert_eq!(code, 0, "{name} {ext}: {v}");
        }
    }
}

/// A domain the correction may not clear (here: it would need more than --max-rotation) is
/// named; `fix` still writes the file and `plan` its motion, and both exit 3.
#[test]
fn a_domain_left_is_named_and_exits_3() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("left.cls");
    let (code, v) = json(
        trimule()
            .arg("fix")
            .arg(arc())
            .args(PAPER)
            .args(["--max-rotation", "5e-4"])
            .arg("-o")
            .arg(&out)
            .args(["--format", "json"]),
    );
    assert_eq!(code, 3, "{v}");
    assert_eq!(v["corrections"][0]["domains_left"][0]["first_line"], 57, "{v}");
    assert_eq!(v["remaining_singular_domains"], 1);
    // Every byte is kept; only the placement comment is added in front.
    let written = std::fs::read_to_string(&out).unwrap();
    let (comment, rest) = written.split_once('\n').unwrap();
    assert!(comment.starts_with("$$ trimule placement "), "{comment}");
    assert_eq!(std::fs::read_to_string(arc()).unwrap(), rest);
    let program = dir.path().join("left.nc");
    let (code, v) = json(
        trimule()
            .arg("plan")
            .arg(arc())
            .args(PAPER)
            .args(["--max-rotation", "5e-4"])
            .arg("--program")
            .arg(&program)
            .args(["--format", "json"]),
    );
    assert_eq!(code, 3, "{v}");
    assert_eq!(v["complete"], false);
    let named = v["not_planned"].as_array().unwrap().len()
        + v["moves"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m["singular_domains_left"].as_array().unwrap().len())
            .sum::<usize>();
    assert_eq!(named, 1, "{v}");
    // Every sample is safe, so the program is written; its header says what it leaves out.
    let written = std::fs::read_to_string(&program).unwrap();
    let header: Vec<&str> = written.lines().take_while(|l| !l.starts_with('N')).collect();
    assert!(header.iter().any(|l| l.contains("INCOMPLETE: lines 7-107")), "{header:?}");
    // The paper's rule is there on the command line too, and gives the same clean result.
    trimule()
        .arg("fix")
        .arg(arc())
        .args(PAPER)
        .args(["--rotation", "paper", "-o"])
        .arg(dir.path().join("paper.cls"))
        .assert()
        .success();
}
fn programmed(name: &str) -> PathBuf {
    fixtures().join("programmed").join(name)
}

#[test]
fn a_square_is_planned_on_its_sides_and_reported_at_its_programmed_length() {
    let (code, v) =
        json(trimule().arg("plan").arg(programmed("square.cls")).args(["--format", "json"]));
    assert_eq!(code, 0);
    assert_eq!(v["within_tolerance"], true);
    let moves = v["moves"].as_array().unwrap();
    assert_eq!(moves.len(), 4, "split at the corners");
    let length: f64 = moves.iter().map(|m| m["length_mm"].as_f64().unwrap()).sum();
    assert!((length - 200.0).abs() < 1e-9, "{length}");
    for m in moves {
        assert!(m["max_deviation_mm"].as_f64().unwrap() <= 0.01);
        assert_eq!(m["deviation_period_s"], 0.001);
    }
    trimule().arg("check").arg(programmed("square.cls")).assert().success().stdout(
        predicate::str::contains("200.0 mm programmed")
            .and(predicate::str::contains("fit deviation from the programmed path"))
            .and(predicate::str::contains("a corner of 90.0 degrees")),
    );
}

#[test]
fn a_tolerance_the_plan_cannot_hold_is_reported_with_exit_status_3() {
    let circle = programmed("circle_gotos.cls");
    let dir = tempfile::tempdir().unwrap();
    let nc = dir.path().join("circle.nc");
    // At 10 nm the fit holds its half (points inserted on the chords), so `check` is clean,
    // and `plan` keeps its promise by slowing the stretch (it stopped at 1 % of the feed and
    // exited 3 before).
    let tight = ["--chord-tolerance", "1e-5"];
    trimule().arg("check").arg(&circle).args(tight).assert().success().stdout(
        predicate::str::contains("0 moves whose fit leaves the programmed path's tolerance"),
    );
    trimule()
        .arg("plan")
        .arg(&circle)
        .args(tight)
        .arg("--verbose")
        .assert()
        .success()
        .stdout(predicate::str::contains("of the feed to hold the tolerance"))
        .stdout(predicate::str::contains("OUTSIDE").not());
    // A zig-zag of 0.5 mm chords 0.01 mm apart at 1 nm: the fit reaches its cap of points
    // 1.66e-6 mm off, which no slowing mends. Both say so; the motion is within the joint
    // limits, so it is written, and its header says so.
    let zig_zag = dir.path().join("zig_zag.csv");
    let mut csv = String::from("x,y,z,i,j,k\n");
    for n in 0..40 {
        csv.push_str(&format!("{},{},0,0.1,0,1\n", 0.5 * f64::from(n), 0.01 * f64::from(n % 2)));
    }
    std::fs::write(&zig_zag, csv).unwrap();
    let tight = ["--chord-tolerance", "1e-6"];
    trimule().arg("check").arg(&zig_zag).args(tight).assert().code(3).stdout(
        predicate::str::contains("1 move whose fit leaves the programmed path's tolerance"),
    );
    trimule()
        .arg("plan")
        .arg(&zig_zag)
        .args(tight)
        .arg("--program")
        .arg(&nc)
        .assert()
        .code(3)
        .stdout(predicate::str::contains(
            "OUTSIDE the tolerance: the tip leaves the programmed path by",
        ))
        .stderr(predicate::str::contains("OUTSIDE THE TOLERANCE: lines"));
    let header = std::fs::read_to_string(&nc).unwrap();
    assert!(header.contains("OUTSIDE THE TOLERANCE"), "{}", &header[..header.len().min(600)]);
    for (option, value) in
        [("--axis-tolerance", "0"), ("--corner-angle", "0"), ("--axis-turn", "nan")]
    {
        trimule()
            .arg("plan")
            .arg(&circle)
            .args([option, value])
            .assert()
            .code(1)
            .stderr(predicate::str::contains(format!("{option} must lie in")));
    }
}

#[test]
fn the_tool_axis_is_held_within_the_axis_tolerance_by_slowing_where_it_must() {
    // The paper's arc: its axis spline fits to 1e-10 rad, and at the full feed the joints'
    // chords between control samples leave the planned axis by a few microradians.
    let plan = |tolerance: &str, simulate: bool| {
        let mut cmd = trimule();
        cmd.arg("plan").arg(arc()).args(PAPER).args(["--axis-tolerance", tolerance]);
        cmd.args(["--format", "json"]);
        if simulate {
            cmd.arg("--simulate");
        }
        let (code, v) = json(&mut cmd);
        assert_eq!(code, 0, "{v}");
        let m = v["moves"][0].clone();
        let number = |k: &str| m[k].as_f64().unwrap();
        (number("feed_scale"), number("max_axis_following_rad"), m)
    };
    let (scale, following, _) = plan("1e-3", false);
    assert_eq!(scale, 1.0);
    assert!(following > 2e-6 && following < 1e-4, "{following}");
    // Tighter than that, the plan slows until the axis keeps within it, by the quick bound
    // and by the full simulation (the axis at the nearest point rather than the parameter).
    for simulate in [false, true] {
        let (slower, held, m) = plan("2e-6", simulate);
        assert!(slower < 0.95, "{m}");
        let fit = m["fit_deviation"]["axis_rad"].as_f64().unwrap();
        assert!(fit + held <= 2e-6, "{m}");
        assert_eq!(m["within_tolerance"], true);
    }
}

#[test]
fn plan_says_where_and_why_the_joint_limits_slow_the_tool() {
    // The paper's arc crosses the singular axis at theta = 0, its middle point (line 57, half
    // way along): the C axis turns there as fast as it may, and holds the tool back.
    let (code, v) = json(trimule().arg("plan").arg(arc()).args(PAPER).args(["--format", "json"]));
    assert_eq!(code, 0, "{v}");
    let m = &v["moves"][0];
    let slowest = &m["slowest"];
    assert_eq!(slowest["line"], 57, "{m}");
    assert_eq!(slowest["joint"], "theta4");
    assert_eq!(slowest["limit"], "C axis speed");
    let half = m["length_mm"].as_f64().unwrap() / 2.0;
    assert!((slowest["s_mm"].as_f64().unwrap() - half).abs() < 0.5, "{m}");
    let lowest = m["min_feed_mm_s"].as_f64().unwrap();
    assert!(lowest > 0.0 && lowest < 0.1 * m["feed_mm_s"].as_f64().unwrap(), "{m}");
    trimule()
        .arg("plan")
        .arg(arc())
        .args(PAPER)
        .assert()
        .success()
        .stdout(predicate::str::contains("mm/min at line 57 (C axis speed)"));
}

#[test]
fn the_joint_programs_blocks_are_merged_no_wider_than_the_tip_tolerance_allows() {
    use trimule::Robot;
    let dir = tempfile::tempdir().unwrap();
    let (nc, csv) = (dir.path().join("p.nc"), dir.path().join("t.csv"));
    // 0.05 mm or degrees per joint would take the tip far beyond 0.01 mm: plan merges less.
    let out = trimule()
        .arg("plan")
        .arg(arc())
        .args(PAPER)
        .args(["--program-tolerance", "0.05", "--format", "json", "--program"])
        .arg(&nc)
        .arg("--trajectory")
        .arg(&csv)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("not --program-tolerance 0.05"), "{stderr}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let m = &v["moves"][0];
    let (planned, blocks) = (
        m["max_deviation_mm"].as_f64().unwrap(),
        m["program_block_deviation_mm"].as_f64().unwrap(),
    );
    assert!(planned + blocks <= m["tolerance"]["tip_mm"].as_f64().unwrap(), "{m}");
    // Recomputed from the files: the program's joints, linear in time between block ends, at
    // every sample of the trajectory, against the sample, by forward kinematics.
    let program = std::fs::read_to_string(&nc).unwrap();
    let (machine, settings) =
        (trimule::Machine::default(), trimule::formats::ProgramSettings::default());
    let writer = trimule::formats::JointProgram::new(trimule::Robot::machine(&machine), &settings);
    let ends = writer.parse(&program).unwrap();
    let samples: Vec<Vec<f64>> = std::fs::read_to_string(&csv)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let joints = |s: &[f64]| trimule::robot::Joints::from_array([s[1], s[2], s[3], s[4], s[5]]);
    let mut knots = vec![(0.0, joints(&samples[0]))];
    knots.extend(ends.iter().copied());
    let robot = trimule::TriMule::default();
    let (mut seed_a, mut seed_b) = (robot.home(), robot.home());
    let mut worst: f64 = 0.0;
    for s in &samples {
        let t = s[0];
        let k = knots.partition_point(|(kt, _)| *kt < t - 1e-9).clamp(1, knots.len() - 1);
        let ((t0, a), (t1, b)) = (knots[k - 1], knots[k]);
        let alpha = if t1 > t0 { ((t - t0) / (t1 - t0)).clamp(0.0, 1.0) } else { 1.0 };
        let (a, b) = (a.to_array(), b.to_array());
        let line = trimule::robot::Joints::from_array(std::array::from_fn(|j| {
            a[j] + alpha * (b[j] - a[j])
        }));
        let on_sample = robot.forward(&joints(s), &seed_a).unwrap();
        let on_program = robot.forward(&line, &seed_b).unwrap();
        (seed_a, seed_b) = (on_sample.passive, on_program.passive);
        worst = worst.max((on_sample.pose.tip() - on_program.pose.tip()).norm());
    }
    // The program's rounding (1 nm, 2 nrad) is all that may differ.
    assert!((worst - blocks).abs() < 1e-5, "recomputed {worst} mm, reported {blocks} mm");
    assert!(worst > 1e-4, "the blocks are merged: {worst}");
}

/// A generated program of 2000 short passes, each after a RAPID, in CLSF.
fn passes_2000() -> String {
    let mut text = String::from(
        "TOOL PATH/GEN,TOOL,EM\nTLDATA/MILL,10.0000,0.0000,75.0000,0.0000,0.0000\nFEDRAT/MMPM,600.0000\n",
    );
    for m in 0..2000_u32 {
        let (x, y) = (f64::from(m % 50) * 6.0, f64::from(m / 50) * 6.0);
        text.push_str(&format!(
            "RAPID\nGOTO/{x:.4},{y:.4},5.0000,0.0000000,0.1000000,0.9949874\nGOTO/{x:.4},{y:.4},0.0000\n\
             GOTO/{:.4},{y:.4},0.0000\nGOTO/{:.4},{:.4},0.2000\n",
            x + 2.0,
            x + 4.0,
            y + 1.0
        ));
    }
    text.push_str("END-OF-PATH\n");
    text
}

/// On a long program `check` and `plan` print a screenful: the moves that need attention and
/// a count of the rest; `--verbose` prints every move.
#[test]
fn check_and_plan_of_2000_moves_fit_a_screen() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("passes.cls");
    std::fs::write(&file, passes_2000()).unwrap();
    for command in ["check", "plan"] {
        let out = trimule().arg(command).arg(&file).output().unwrap();
        let text = String::from_utf8(out.stdout).unwrap();
        let lines = text.lines().count();
        assert!(lines <= 30, "{command}: {lines} lines:\n{text}");
        assert!(text.contains("--verbose lists every"), "{command}:\n{text}");
        let out = trimule().args(["--verbose", command]).arg(&file).output().unwrap();
        let lines = String::from_utf8(out.stdout).unwrap().lines().count();
        assert!(lines > 2000, "{command} --verbose: {lines} lines");
    }
}
