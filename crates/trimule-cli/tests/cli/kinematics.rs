//! `trimule ik`, `trimule fk` and `trimule config` from the outside.

use predicates::prelude::*;

use crate::trimule;

fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_owned).collect();
    let rows = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    (header, rows)
}

const POSES: &str = "x,y,z,wx,wy,wz\n0,-17.45,1350.15,0,0.01745,0.99985\n120,-250,1450,0.2,0.1,1\n";

#[test]
fn ik_writes_one_row_per_pose_and_fk_brings_the_poses_back() {
    let out = trimule().arg("ik").write_stdin(POSES).assert().success().get_output().stdout.clone();
    let (header, rows) = parse_csv(std::str::from_utf8(&out).unwrap());
    assert_eq!(
        header,
        ["q1", "q2", "q3", "q4", "theta1", "theta2", "theta4", "theta5", "eps", "mu"]
    );
    assert_eq!(rows.len(), 2);
    // The first pose lies in the y0-z0 plane: legs 2 and 3 are equal.
    assert!((rows[0][1] - rows[0][2]).abs() < 1e-9);

    let mut joints = String::from("q1,q2,q3,theta4,theta5\n");
    for r in &rows {
        joints.push_str(&format!("{},{},{},{},{}\n", r[0], r[1], r[2], r[6], r[7]));
    }
    let out =
        trimule().arg("fk").write_stdin(joints).assert().success().get_output().stdout.clone();
    let (header, back) = parse_csv(std::str::from_utf8(&out).unwrap());
    assert_eq!(header, ["x", "y", "z", "wx", "wy", "wz", "theta1", "theta2", "q4", "iterations"]);
    let (_, poses) = parse_csv(POSES);
    for (pose, fk) in poses.iter().zip(&back) {
        for k in 0..3 {
            assert!((pose[k] - fk[k]).abs() < 1e-9, "{pose:?} vs {fk:?}");
        }
        let norm = (pose[3].powi(2) + pose[4].powi(2) + pose[5].powi(2)).sqrt();
        for k in 3..6 {
            assert!((pose[k] / norm - fk[k]).abs() < 1e-12);
        }
    }
}

#[test]
fn ik_json_has_the_same_numbers() {
    let csv = trimule().arg("ik").write_stdin(POSES).assert().success().get_output().stdout.clone();
    let json = trimule()
        .args(["ik", "--format", "json"])
        .write_stdin(POSES)
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let (header, rows) = parse_csv(std::str::from_utf8(&csv).unwrap());
    let value: serde_json::Value = serde_json::from_slice(&json).unwrap();
    let array = value.as_array().unwrap();
    assert_eq!(array.len(), rows.len());
    for (object, row) in array.iter().zip(&rows) {
        let keys: Vec<&String> = object.as_object().unwrap().keys().collect();
        assert_eq!(keys, header.iter().collect::<Vec<_>>());
        for (name, v) in header.iter().zip(row) {
            assert_eq!(object[name].as_f64().unwrap(), *v);
        }
    }
}

#[test]
fn ik_reads_a_file_argument() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("poses.csv");
    std::fs::write(&path, POSES).unwrap();
    trimule().arg("ik").arg(&path).assert().success().stdout(predicate::str::starts_with("q1,q2"));
}

#[test]
fn bad_input_names_the_line_and_writes_nothing() {
    let cases = [
        (
            "x,y,z,wx,wy,wz\n0,10,1350,0,0,1\n0,1,1350,0,0,0\n",
            "line 3: the tool axis has zero length",
        ),
        ("x,y,z,wx,wy,wz\n0,0,1350,0,0,1\n", "line 2: singular pose"),
        (
            "x,y,z,wx,wy,wz\n0,1,1350,0,abc,1\n",
            "line 2, column wy: expected a number, found \"abc\"",
        ),
        ("x,y,z,wx,wy,wz\n0,1,1350,0,NaN,1\n", "line 2, column wy: NaN is not a finite number"),
        ("x,y,z,wx,wy,wz\n0,1,1350,0,0\n", "line 2: expected 6 fields"),
        ("x,y,z\n", "the header lacks column \"wx\""),
        ("", "empty input"),
        ("x,y,z,wx,wy,wz\n0,10,2900,0,0,1\n", "line 2: leg 1 would be"),
        ("x,y,z,wx,wy,wz\n0,50,400,0,0,1\n", "line 2: out of reach"),
    ];
    for (input, message) in cases {
        trimule()
            .arg("ik")
            .write_stdin(input)
            .assert()
            .code(1)
            .stdout("")
            .stderr(predicate::str::contains(message).and(predicate::str::contains("<stdin>")));
    }
    trimule()
        .args(["ik", "/nonexistent/poses.csv"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("cannot read /nonexistent/poses.csv"));
    trimule()
        .arg("fk")
        .write_stdin("q1,q2,q3,theta4,theta5\n700,700,700,0,0\n1e9,700,700,0,0\n")
        .assert()
        .code(1)
        .stdout("")
        .stderr(predicate::str::contains(
            "line 3: leg 1 would be 1e9 mm, outside its stroke [580, 1310] mm",
        ));
}

#[test]
fn config_init_writes_the_default_and_show_reads_it_back() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("robot.toml");
    trimule().args(["config", "init"]).arg(&path).assert().success();
    let written = std::fs::read_to_string(&path).unwrap();
    assert_eq!(written, trimule::robot::trimule::DEFAULT_ROBOT_TOML);
    trimule()
        .args(["config", "init"])
        .arg(&path)
        .assert()
        .code(1)
        .stderr(predicate::str::contains("--force"));

    // An edited configuration changes the answer; `config show` reports it.
    std::fs::write(&path, written.replace("d_w_mm = 350.0", "d_w_mm = 300.0")).unwrap();
    trimule()
        .arg("--robot")
        .arg(&path)
        .args(["config", "show"])
        .assert()
        .success()
        .stdout(predicate::str::contains("d_w_mm = 300.0"));
    let mu = |robot: Option<&std::path::Path>| {
        let mut cmd = trimule();
        if let Some(p) = robot {
            cmd.arg("--robot").arg(p);
        }
        let out = cmd.arg("ik").write_stdin(POSES).assert().success().get_output().stdout.clone();
        parse_csv(std::str::from_utf8(&out).unwrap()).1[0][9]
    };
    assert!((mu(None) - mu(Some(&path)) * 350.0 / 300.0).abs() > 1e-6);

    std::fs::write(&path, "[geometry]\nd_w = 1.0\n").unwrap();
    trimule()
        .arg("--robot")
        .arg(&path)
        .args(["config", "show"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("robot.toml").and(predicate::str::contains("d_w")));
}

#[test]
fn help_explains_units_and_conventions() {
    trimule().args(["ik", "--help"]).assert().success().stdout(
        predicate::str::contains("from spindle to tip")
            .and(predicate::str::contains("x,y,z,wx,wy,wz")),
    );
}

/// The standard output of a successful `trimule ARGS` fed `stdin`.
fn run_ok(args: &[&str], stdin: impl Into<Vec<u8>>) -> Vec<u8> {
    trimule().args(args).write_stdin(stdin).assert().success().get_output().stdout.clone()
}

/// Many poses (several parallel pieces), generated: a spiral over the workspace's middle.
fn many_poses(n: usize) -> String {
    let mut text = String::from("x,y,z,wx,wy,wz\n");
    for k in 0..n {
        #[allow(clippy::cast_precision_loss)]
        let t = k as f64 * 1e-3;
        let (tilt, turn) = (0.05 + 0.2 * (t * 7.0).sin().abs(), t * 13.0);
        text.push_str(&format!(
            "{},{},{},{},{},{}\n",
            80.0 * t.cos(),
            -150.0 + 100.0 * t.sin(),
            1400.0 + 30.0 * (t * 3.0).sin(),
            tilt.sin() * turn.cos(),
            tilt.sin() * turn.sin(),
            tilt.cos()
        ));
    }
    text
}

#[test]
fn csv_of_many_poses_reads_back_to_the_same_bits_as_one_pose_at_a_time() {
    let poses = many_poses(40_000);
    let all = run_ok(&["ik"], poses.clone());
    let (_, rows) = parse_csv(std::str::from_utf8(&all).unwrap());
    assert_eq!(rows.len(), 40_000);
    // Every 997th pose alone: the same numbers, to the bit.
    for k in (0..40_000).step_by(997) {
        let one = format!("x,y,z,wx,wy,wz\n{}\n", poses.lines().nth(k + 1).unwrap());
        let out = run_ok(&["ik"], one);
        let (_, single) = parse_csv(std::str::from_utf8(&out).unwrap());
        let bits = |r: &[f64]| r.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&single[0]), bits(&rows[k]), "pose {k}");
    }
}

#[test]
fn npy_in_and_out_carries_the_same_numbers_as_csv() {
    let poses = many_poses(3_000);
    let csv = run_ok(&["ik"], poses.clone());
    let (header, rows) = parse_csv(std::str::from_utf8(&csv).unwrap());
    let npy = run_ok(&["ik", "--format", "npy"], poses);
    let names: Vec<&str> = header.iter().map(String::as_str).collect();
    let table = trimule::formats::read_npy::<10>(&npy, names.clone().try_into().unwrap()).unwrap();
    for (k, row) in rows.iter().enumerate() {
        for (column, value) in table.values.iter().zip(row) {
            assert_eq!(column[k].to_bits(), value.to_bits());
        }
    }
    // The joints as .npy go through fk too, and come back as the poses' tips.
    let dir = tempfile::tempdir().unwrap();
    let joints = dir.path().join("joints.npy");
    let q: Vec<&[f64]> = [0, 1, 2, 6, 7].iter().map(|&c| table.values[c].as_slice()).collect();
    std::fs::write(
        &joints,
        trimule::formats::write_npy(&["q1", "q2", "q3", "theta4", "theta5"], &q),
    )
    .unwrap();
    let back = trimule().arg("fk").arg(&joints).assert().success().get_output().stdout.clone();
    let (_, tips) = parse_csv(std::str::from_utf8(&back).unwrap());
    assert_eq!(tips.len(), 3_000);
    let (_, given) = parse_csv(&many_poses(3_000));
    for (a, b) in given.iter().zip(&tips) {
        assert!((a[0] - b[0]).abs() < 1e-8 && (a[2] - b[2]).abs() < 1e-8);
    }
    // NumPy reads what trimule writes, when it is installed (CI installs python3-numpy).
    let out = dir.path().join("ik.npy");
    std::fs::write(&out, &npy).unwrap();
    let script = "import sys, numpy\na = numpy.load(sys.argv[1])\nprint(len(a), repr(float(a['q1'][7])), repr(float(a['mu'][2999])))";
    // Debian's own Python has python3-numpy; a python3 earlier on PATH may not.
    let python = ["/usr/bin/python3", "python3"]
        .into_iter()
        .find(|p| {
            std::process::Command::new(p)
                .args(["-c", "import numpy"])
                .output()
                .is_ok_and(|o| o.status.success())
        })
        .unwrap_or("python3");
    match std::process::Command::new(python).args(["-c", script]).arg(&out).output() {
        Ok(o) if o.status.success() => {
            let text = String::from_utf8(o.stdout).unwrap();
            let fields: Vec<&str> = text.split_whitespace().collect();
            assert_eq!(fields[0], "3000");
            assert_eq!(fields[1].parse::<f64>().unwrap().to_bits(), rows[7][0].to_bits());
            assert_eq!(fields[2].parse::<f64>().unwrap().to_bits(), rows[2999][9].to_bits());
        }
        Ok(o) => eprintln!(
            "npy_in_and_out: numpy.load skipped (python3 with NumPy not available: {})",
            String::from_utf8_lossy(&o.stderr).lines().last().unwrap_or("")
        ),
        Err(e) => eprintln!("npy_in_and_out: numpy.load skipped (no python3: {e})"),
    }
}

#[test]
fn bad_npy_input_names_the_problem() {
    let bad = b"\x93NUMPY\x01\x00\x10\x00{'descr': '<i8'}".to_vec();
    trimule()
        .arg("ik")
        .write_stdin(bad)
        .assert()
        .code(1)
        .stdout("")
        .stderr(predicate::str::contains("not a readable .npy file"));
}

/// How standard output's file is opened: as the shell's `>`, `>>` and `1<>` open it.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Open {
    Truncate,
    Append,
    /// Read and write, at offset 0, neither truncated nor appending.
    InPlace,
}

/// Runs `trimule ARGS` with `input` on standard input and standard output on `out`, opened as
/// `open` says; returns the exit code and stderr.
fn run_to_file(args: &[&str], input: &[u8], out: &std::path::Path, open: Open) -> (i32, String) {
    run_to_file_limited(args, input, out, open, None)
}

/// [`run_to_file`] with the files the command writes held to `limit` bytes (`ulimit -f`, in
/// blocks of 512 bytes), past which a write fails.
fn run_to_file_limited(
    args: &[&str],
    input: &[u8],
    out: &std::path::Path,
    open: Open,
    limit: Option<u64>,
) -> (i32, String) {
    use std::io::Write as _;
    let file = std::fs::OpenOptions::new()
        .create(true)
        .read(open == Open::InPlace)
        .write(true)
        .append(open == Open::Append)
        .truncate(open == Open::Truncate)
        .open(out)
        .unwrap();
    let trimule = assert_cmd::cargo::cargo_bin("trimule");
    let mut command = match limit {
        None => std::process::Command::new(trimule),
        Some(bytes) => {
            // The signal a write past the limit raises is ignored, so that the write fails.
            let mut sh = std::process::Command::new("sh");
            let script = format!("trap '' XFSZ; ulimit -f {}; exec \"$0\" \"$@\"", bytes / 512);
            sh.arg("-c").arg(script).arg(trimule);
            sh
        }
    };
    let mut child = command
        .args(args)
        .stdin(std::process::Stdio::piped())
        .stdout(file)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let input = input.to_vec();
    // Written from a thread: the child may stop reading at an error before the end.
    let feeder = std::thread::spawn(move || {
        let _ = stdin.write_all(&input);
    });
    let output = child.wait_with_output().unwrap();
    feeder.join().unwrap();
    (output.status.code().unwrap_or(-1), String::from_utf8_lossy(&output.stderr).into_owned())
}

/// Poses enough for several of the streamed tables' blocks (2 MiB of input each).
const STREAMED_POSES: usize = 60_000;

#[test]
fn a_table_streamed_to_a_file_is_the_table_held_for_a_pipe() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let poses = many_poses(STREAMED_POSES);
    assert!(poses.len() > 3 * (2 << 20), "{} bytes: fewer than four blocks", poses.len());
    // CSV: a pipe holds the table and writes it at the end; a file gets it block by block.
    let held = run_ok(&["ik"], poses.clone());
    assert_eq!(run_to_file(&["ik"], poses.as_bytes(), &out, Open::Truncate).0, 0);
    assert_eq!(std::fs::read(&out).unwrap(), held);
    // .npy in, .npy out: the header's row count is known from the start.
    let (_, rows) = parse_csv(&poses);
    let columns: Vec<Vec<f64>> = (0..6).map(|c| rows.iter().map(|r| r[c]).collect()).collect();
    let slices: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
    let npy = trimule::formats::write_npy(&["x", "y", "z", "wx", "wy", "wz"], &slices);
    let held_npy = run_ok(&["ik", "--format", "npy"], npy.clone());
    assert_eq!(run_to_file(&["ik", "--format", "npy"], &npy, &out, Open::Truncate).0, 0);
    assert_eq!(std::fs::read(&out).unwrap(), held_npy);
    // CSV in, .npy out: held, as the row count is known only at the end; the same bytes.
    assert_eq!(
        run_to_file(&["ik", "--format", "npy"], poses.as_bytes(), &out, Open::Truncate).0,
        0
    );
    assert_eq!(std::fs::read(&out).unwrap(), held_npy);
    // fk, whose rows are seeded by the row before, across the blocks too.
    let joints = String::from_utf8(held).unwrap();
    let joints: String = std::iter::once("q1,q2,q3,theta4,theta5\n".to_owned())
        .chain(joints.lines().skip(1).map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            format!("{},{},{},{},{}\n", f[0], f[1], f[2], f[6], f[7])
        }))
        .collect();
    let held_fk = run_ok(&["fk"], joints.clone());
    assert_eq!(run_to_file(&["fk"], joints.as_bytes(), &out, Open::Truncate).0, 0);
    assert_eq!(std::fs::read(&out).unwrap(), held_fk);
    let (_, tips) = parse_csv(std::str::from_utf8(&held_fk).unwrap());
    for (a, b) in rows.iter().zip(&tips) {
        assert!((a[0] - b[0]).abs() < 1e-8 && (a[2] - b[2]).abs() < 1e-8);
    }
}

#[test]
fn a_failure_in_a_late_block_leaves_standard_output_as_it_was() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let poses = many_poses(STREAMED_POSES);
    let last = STREAMED_POSES as u64 + 2;
    let nul = {
        let mut bytes = poses.clone().into_bytes();
        let at = bytes.len() - 30;
        bytes[at] = 0;
        bytes
    };
    let cases: [(Vec<u8>, String); 4] = [
        (format!("{poses}0,0,1350,0,0,1\n").into_bytes(), format!("line {last}: singular pose")),
        (
            format!("{poses}0,1,1350,0,abc,1\n").into_bytes(),
            format!("line {last}, column wy: expected a number"),
        ),
        (nul, format!("line {}: a NUL byte", last - 1)),
        (format!("{poses}0,1\n").into_bytes(), format!("line {last}: expected 6 fields")),
    ];
    for (input, message) in &cases {
        for open in [Open::Truncate, Open::Append, Open::InPlace] {
            std::fs::write(&out, "kept\n").unwrap();
            let (code, stderr) = run_to_file(&["ik"], input, &out, open);
            assert_eq!(code, 1, "{stderr}");
            assert!(stderr.contains(message.as_str()) && stderr.contains("<stdin>"), "{stderr}");
            // In place (`1<>`), the writes would replace the file's bytes: the table is held.
            let left = if open == Open::Truncate { "" } else { "kept\n" };
            assert_eq!(std::fs::read_to_string(&out).unwrap(), left, "{message}");
        }
    }
    // An input over the cap, found part way.
    std::fs::write(&out, "kept\n").unwrap();
    let (code, stderr) =
        run_to_file(&["--max-input-mib", "5", "ik"], poses.as_bytes(), &out, Open::Append);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("larger than 5 MiB (--max-input-mib)"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "kept\n");
    // A .npy file cut short, found only at its end.
    let (_, rows) = parse_csv(&poses);
    let columns: Vec<Vec<f64>> = (0..6).map(|c| rows.iter().map(|r| r[c]).collect()).collect();
    let slices: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
    let npy = trimule::formats::write_npy(&["x", "y", "z", "wx", "wy", "wz"], &slices);
    std::fs::write(&out, "kept\n").unwrap();
    let (code, stderr) =
        run_to_file(&["ik", "--format", "npy"], &npy[..npy.len() - 8], &out, Open::Append);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains(&format!("shorter than {STREAMED_POSES} rows")), "{stderr}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "kept\n");
}

#[test]
fn a_line_longer_than_a_block_is_read_whole() {
    let padding = " ".repeat(5 << 20);
    let input =
        format!("x,y,z,wx,wy,wz\n0,10,1350,0,0,{padding}1\n0,-17.45,1350.15,0,0.01745,0.99985\n");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    assert_eq!(run_to_file(&["ik"], input.as_bytes(), &out, Open::Truncate).0, 0);
    let plain =
        run_ok(&["ik"], "x,y,z,wx,wy,wz\n0,10,1350,0,0,1\n0,-17.45,1350.15,0,0.01745,0.99985\n");
    assert_eq!(std::fs::read(&out).unwrap(), plain);
}

/// A write that fails part way (the file size limit) leaves standard output as it stood,
/// whether the table was streamed (CSV, JSON) or spooled and copied at the end (`.npy` out
/// of a CSV: the limit, which is every file's, then stops the spool first).
#[test]
fn a_write_that_fails_leaves_standard_output_as_it_was() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let poses = many_poses(STREAMED_POSES);
    for format in ["csv", "json", "npy"] {
        for open in [Open::Truncate, Open::Append] {
            std::fs::write(&out, "kept\n").unwrap();
            let args = ["ik", "--format", format];
            let limit = Some(1 << 20);
            let (code, stderr) = run_to_file_limited(&args, poses.as_bytes(), &out, open, limit);
            assert_eq!(code, 1, "{format} {open:?}: {stderr}");
            let said = if format == "npy" {
                "cannot hold the table in a temporary file"
            } else {
                "cannot write standard output"
            };
            assert!(stderr.contains(said), "{stderr}");
            let left = if open == Open::Append { "kept\n" } else { "" };
            assert_eq!(std::fs::read_to_string(&out).unwrap(), left, "{format} {open:?}");
        }
    }
}

/// A table whose input is also its standard output (`ik s.csv >> s.csv`, `ik < s.csv >>
/// s.csv`) would read back the rows it writes: refused, the file left as it was.
#[test]
fn an_input_that_is_also_standard_output_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.csv");
    let poses = many_poses(100);
    std::fs::write(&path, &poses).unwrap();
    let name = path.to_str().unwrap();
    let (code, stderr) = run_to_file(&["ik", name], b"", &path, Open::Append);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("is also standard output"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), poses);
    let output = std::process::Command::new(assert_cmd::cargo::cargo_bin("trimule"))
        .arg("ik")
        .stdin(std::fs::File::open(&path).unwrap())
        .stdout(std::fs::OpenOptions::new().append(true).open(&path).unwrap())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("<stdin> is also standard output"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), poses);
}

/// A machine of another kind through `config`, `ik` and `fk`: `config init --kind` writes its
/// annotated default, `ik` and `fk` take its joints' names for their columns and undo each
/// other, and a kind trimule does not know is refused with the kinds it does.
#[test]
fn table_machines_have_their_own_columns_through_config_ik_and_fk() {
    let dir = tempfile::tempdir().unwrap();
    for (kind, tilt) in [("table-ac", "a"), ("table-bc", "b")] {
        let toml = dir.path().join(format!("{kind}.toml"));
        trimule().args(["config", "init"]).arg(&toml).args(["--kind", kind]).assert().success();
        let shown = trimule().arg("--robot").arg(&toml).args(["config", "show"]).output().unwrap();
        assert!(String::from_utf8_lossy(&shown.stdout).contains(&format!("kind = \"{kind}\"")));
        let poses = "x,y,z,wx,wy,wz\n10,20,30,0.1,-0.3,-0.94\n-5,2,40,0.2,0.1,-0.97\n";
        let out =
            trimule().arg("--robot").arg(&toml).arg("ik").write_stdin(poses).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let (header, rows) = parse_csv(&String::from_utf8(out.stdout).unwrap());
        assert_eq!(header, ["x", "y", "z", tilt, "c", "eps", "mu"]);
        let joints: String = std::iter::once(format!("x,y,z,{tilt},c\n"))
            .chain(rows.iter().map(|r| {
                r[..5].iter().map(|v| format!("{v:e}")).collect::<Vec<_>>().join(",") + "\n"
            }))
            .collect();
        let out =
            trimule().arg("--robot").arg(&toml).arg("fk").write_stdin(joints).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let (header, back) = parse_csv(&String::from_utf8(out.stdout).unwrap());
        assert_eq!(header, ["x", "y", "z", "wx", "wy", "wz", "iterations"]);
        let (_, given) = parse_csv(poses);
        for (b, g) in back.iter().zip(&given) {
            let norm = (g[3] * g[3] + g[4] * g[4] + g[5] * g[5]).sqrt();
            for k in 0..3 {
                assert!((b[k] - g[k]).abs() < 1e-9, "{kind}: {b:?} vs {g:?}");
                assert!((b[k + 3] - g[k + 3] / norm).abs() < 1e-12, "{kind}: {b:?} vs {g:?}");
            }
        }
    }
    let unknown = dir.path().join("lathe.toml");
    std::fs::write(&unknown, "kind = \"lathe\"\n").unwrap();
    let out = trimule()
        .arg("--robot")
        .arg(&unknown)
        .arg("ik")
        .write_stdin("x,y,z,wx,wy,wz\n")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("lathe") && err.contains("trimule, table-ac, table-bc"), "{err}");
    let out = trimule()
        .args(["config", "init"])
        .arg(dir.path().join("x.toml"))
        .args(["--kind", "lathe"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
}
