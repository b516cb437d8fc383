//! Issue 28 from the outside: outputs that are not regular files written in place, outputs
//! that name inputs or each other refused, standard error that cannot be written, the same
//! files for any `--threads`, links and permissions of outputs, options that work as their
//! help says, JSON streamed, and the words of the messages.

use std::fs;
use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::process::{Command as Process, Stdio};
use std::time::Duration;

use predicates::prelude::*;

use crate::hard_programs::{HardProgram, PLACEMENT_OFFSET, PLACEMENT_ROTATION, hard_program};
use crate::trimule;

fn arc() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../trimule/tests/fixtures/clsf/paper_arc.cls")
}

/// The paper's placement (Eq. 34).
const PAPER: [&str; 2] =
    ["--workpiece-rotation=-1,0,0,0,1,0,0,0,-1", "--workpiece-offset=0,0,1350"];

/// Every test here must finish in seconds.
const QUICK: Duration = Duration::from_secs(60);

/// The file names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    names.sort();
    names
}

/// A FIFO at `path`, made by mkfifo(1); `false` where it cannot be made.
fn mkfifo(path: &Path) -> bool {
    Process::new("mkfifo").arg(path).status().is_ok_and(|s| s.success())
}

/// A FIFO given as an output is written through, not replaced by a regular file: what the
/// reader at its other end gets is the corrected file.
#[test]
fn a_fifo_output_is_written_in_place() {
    use std::os::unix::fs::FileTypeExt as _;
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("out.cls");
    if !mkfifo(&fifo) {
        return;
    }
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut text = String::new();
            fs::File::open(fifo).unwrap().read_to_string(&mut text).unwrap();
            text
        })
    };
    trimule()
        .arg("-q")
        .arg("fix")
        .arg(arc())
        .args(PAPER)
        .arg("-o")
        .arg(&fifo)
        .timeout(QUICK)
        .assert()
        .success();
    let text = reader.join().unwrap();
    assert!(text.starts_with("$$ trimule placement") && text.ends_with("END-OF-PATH\n"), "{text}");
    assert!(fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo(), "still a FIFO");
    assert_eq!(names(dir.path()), ["out.cls"], "nothing left beside it");
}

/// A character device given as an output (here a null device made in a temporary directory,
/// as root; skipped elsewhere) stays the device: `fix` and `plan` write into it.
#[test]
fn a_device_output_is_written_in_place() {
    use std::os::unix::fs::FileTypeExt as _;
    let dir = tempfile::tempdir().unwrap();
    let null = dir.path().join("null");
    let made = Process::new("mknod").arg(&null).args(["c", "1", "3"]).status();
    if !made.is_ok_and(|s| s.success()) {
        return;
    }
    trimule().arg("-q").arg("fix").arg(arc()).args(PAPER).arg("-o").arg(&null).assert().success();
    trimule()
        .arg("-q")
        .arg("plan")
        .arg(arc())
        .args(PAPER)
        .arg("--program")
        .arg(&null)
        .arg("--trajectory")
        .arg(&null)
        .timeout(QUICK)
        .assert()
        .success();
    assert!(fs::symlink_metadata(&null).unwrap().file_type().is_char_device());
    assert_eq!(names(dir.path()), ["null"]);
}

/// `-o /proc/self/fd/1` (what `/dev/stdout` links to) with standard output a pipe writes to
/// the pipe; `-` is standard output for `plan --program`, `--trajectory` and `report -o`, as
/// for `fix -o`, the summary then going to standard error.
#[test]
fn standard_output_is_an_output_by_dash_or_by_descriptor() {
    let dir = tempfile::tempdir().unwrap();
    let out = trimule()
        .current_dir(dir.path())
        .arg("-q")
        .arg("fix")
        .arg(arc())
        .args(PAPER)
        .args(["-o", "/proc/self/fd/1"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).ends_with("END-OF-PATH\n"), "no summary after it");
    for (option, starts) in
        [("--program", "%\n(trimule "), ("--trajectory", "t,q1,q2,q3,theta4,theta5\n")]
    {
        let out = trimule()
            .current_dir(dir.path())
            .arg("-q")
            .arg("plan")
            .arg(arc())
            .args(PAPER)
            .args([option, "-"])
            .timeout(QUICK)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        assert!(String::from_utf8_lossy(&out.stdout).starts_with(starts), "{option}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("cycle time"), "the summary");
    }
    let out = trimule()
        .current_dir(dir.path())
        .arg("-q")
        .arg("report")
        .arg(arc())
        .args(PAPER)
        .args(["-o", "-"])
        .timeout(QUICK)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("<!DOCTYPE html>"));
    assert!(names(dir.path()).is_empty(), "no file named -: {:?}", names(dir.path()));
    // Two outputs cannot both be standard output.
    trimule()
        .arg("plan")
        .arg(arc())
        .args(["--program", "-", "--trajectory", "-"])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("--program - and --trajectory - name one file"));
}

/// An output that names an input, or the file of another output, is refused before any work,
/// naming both, by what the names are (a hard link too); `fix X -o X` rewrites its input.
#[test]
fn outputs_that_name_inputs_or_each_other_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let x = dir.path().join("x.cls");
    fs::copy(arc(), &x).unwrap();
    let robot = dir.path().join("r.toml");
    fs::write(&robot, trimule::robot::trimule::DEFAULT_ROBOT_TOML).unwrap();
    let alias = dir.path().join("alias.cls");
    fs::hard_link(&x, &alias).unwrap();
    let before = fs::read(&x).unwrap();
    let refused = |args: &[&std::ffi::OsStr], message: &str| {
        trimule()
            .current_dir(dir.path())
            .args(args)
            .args(PAPER)
            .timeout(QUICK)
            .assert()
            .code(1)
            .stderr(predicate::str::contains(message));
    };
    let os = |s: &str| std::ffi::OsString::from(s);
    let (xs, rs, al) = (x.as_os_str(), robot.as_os_str(), alias.as_os_str());
    refused(&[&os("plan"), xs, &os("--program"), xs], "--program ");
    refused(&[&os("plan"), xs, &os("--trajectory"), al], "names the input");
    refused(&[&os("report"), xs, &os("-o"), xs], "-o ");
    refused(&[&os("--robot"), rs, &os("plan"), xs, &os("--trajectory"), rs], "names --robot");
    refused(&[&os("fix"), xs, &os("--robot"), rs, &os("-o"), rs], "names --robot");
    refused(
        &[&os("plan"), xs, &os("--program"), &os("o"), &os("--trajectory"), &os("./o")],
        "--program o and --trajectory ./o name one file",
    );
    refused(
        &[&os("plan"), xs, &os("--program"), &os("lc/trimule.ini"), &os("--linuxcnc"), &os("lc")],
        "name one file",
    );
    assert_eq!(fs::read(&x).unwrap(), before);
    assert_eq!(names(dir.path()), ["alias.cls", "r.toml", "x.cls"]);
    // The command whose purpose is to rewrite its input may.
    trimule().arg("-q").arg("fix").arg(&x).args(PAPER).arg("-o").arg(&alias).assert().success();
    assert_ne!(fs::read(&alias).unwrap(), before);
}

/// A standard error that is full or closed loses the words, not the exit status the work
/// earned: the output is written and the status is 0 (or the error's 1), never a panic's 101.
#[test]
fn a_full_or_closed_standard_error_keeps_the_exit_status() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.cls");
    if let Ok(full) = fs::OpenOptions::new().write(true).open("/dev/full") {
        let status = Process::new(env!("CARGO_BIN_EXE_trimule"))
            .arg("fix")
            .arg(arc())
            .args(PAPER)
            .arg("-o")
            .arg(&out)
            .stdout(Stdio::null())
            .stderr(full)
            .status()
            .unwrap();
        assert_eq!(status.code(), Some(0));
        assert!(fs::read_to_string(&out).unwrap().ends_with("END-OF-PATH\n"));
    }
    // Standard error a pipe whose reader is gone, for a success and for an error.
    for (args, code) in [
        (vec![arc().into_os_string(), "-o".into(), out.clone().into_os_string()], 0),
        (
            vec![
                dir.path().join("nonexistent.cls").into_os_string(),
                "-o".into(),
                out.into_os_string(),
            ],
            1,
        ),
    ] {
        let mut child = Process::new(env!("CARGO_BIN_EXE_trimule"))
            .arg("fix")
            .args(&args)
            .args(PAPER)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stderr.take());
        assert_eq!(child.wait().unwrap().code(), Some(code), "{args:?}");
    }
}

/// `g.cls` in `dir`: a generated program of 2000 GOTOs in 20 moves with `crossings` singular
/// crossings, and the placement arguments it is planned with.
fn generated_program(dir: &Path, crossings: usize) -> (PathBuf, [String; 2]) {
    let cls = dir.join("g.cls");
    let shape = HardProgram { gotos: 2000, moves: 20, crossings, corners_per_move: 4 };
    fs::write(&cls, hard_program(&shape)).unwrap();
    let rotation: Vec<String> = PLACEMENT_ROTATION.iter().flatten().map(f64::to_string).collect();
    let offset: Vec<String> = PLACEMENT_OFFSET.iter().map(f64::to_string).collect();
    let placement = [
        format!("--workpiece-rotation={}", rotation.join(",")),
        format!("--workpiece-offset={}", offset.join(",")),
    ];
    (cls, placement)
}

/// The joint program, the trajectory and the summary are the same bytes for any `--threads`
/// (the plan's windows were 16 stretches per thread, and the programs differed).
#[test]
fn every_output_is_the_same_for_any_number_of_threads() {
    let dir = tempfile::tempdir().unwrap();
    let (cls, placement) = generated_program(dir.path(), 1);
    let run = |threads: usize| {
        let (program, trajectory) = (dir.path().join("p.ngc"), dir.path().join("t.csv"));
        let out = trimule()
            .args(["-q", "--threads", &threads.to_string(), "plan"])
            .arg(&cls)
            .args(&placement)
            .arg("--program")
            .arg(&program)
            .arg("--trajectory")
            .arg(&trajectory)
            .timeout(Duration::from_secs(300))
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        (out.stdout, fs::read(program).unwrap(), fs::read(trajectory).unwrap())
    };
    let one = run(1);
    for threads in [2, 3] {
        let other = run(threads);
        assert!(other.0 == one.0, "the summary differs on {threads} threads");
        assert!(other.1 == one.1, "the program differs on {threads} threads");
        assert!(other.2 == one.2, "the trajectory differs on {threads} threads");
    }
}

/// `check`'s JSON, `fix`'s corrected file and `report`'s page are the same bytes for any
/// `--threads` too, on a program long enough to be split among the threads.
#[test]
fn check_fix_and_report_are_the_same_for_any_number_of_threads() {
    let dir = tempfile::tempdir().unwrap();
    let (cls, placement) = generated_program(dir.path(), 3);
    let run = |threads: usize| {
        let threads = threads.to_string();
        let command = |args: &[&str]| {
            let out = trimule()
                .args(["-q", "--threads", &threads])
                .args(args)
                .arg(&cls)
                .args(&placement)
                .timeout(Duration::from_secs(300))
                .output()
                .unwrap();
            // check's exit 3 says it found singular domains, which the crossings are.
            let code = out.status.code();
            assert!(
                matches!(code, Some(0 | 3)),
                "{args:?}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            (code, out.stdout)
        };
        let (fixed, page) = (dir.path().join("f.cls"), dir.path().join("r.html"));
        let check = command(&["check", "--format", "json"]);
        command(&["fix", "-o", fixed.to_str().unwrap()]);
        command(&["report", "-o", page.to_str().unwrap()]);
        (check, fs::read(fixed).unwrap(), fs::read(page).unwrap())
    };
    let one = run(1);
    assert_eq!(one.0.0, Some(3), "the crossings are singular domains: check says so");
    for threads in [2, 3] {
        let other = run(threads);
        assert!(other.0 == one.0, "check's JSON differs on {threads} threads");
        assert!(other.1 == one.1, "the corrected file differs on {threads} threads");
        assert!(other.2 == one.2, "the report differs on {threads} threads");
    }
}

/// A dangling symbolic link given as an output stays a link, the file it names written; a
/// read-only output is refused, as `cp` refuses one, and left as it was.
#[test]
fn links_stay_links_and_read_only_outputs_are_refused() {
    use std::os::unix::fs::PermissionsExt as _;
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("link.cls");
    std::os::unix::fs::symlink("target.cls", &link).unwrap();
    trimule().arg("-q").arg("fix").arg(arc()).args(PAPER).arg("-o").arg(&link).assert().success();
    assert!(fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert!(fs::read_to_string(dir.path().join("target.cls")).unwrap().ends_with("END-OF-PATH\n"));
    let locked = dir.path().join("locked.cls");
    fs::write(&locked, "kept\n").unwrap();
    fs::set_permissions(&locked, fs::Permissions::from_mode(0o444)).unwrap();
    trimule()
        .arg("fix")
        .arg(arc())
        .args(PAPER)
        .arg("-o")
        .arg(&locked)
        .assert()
        .code(1)
        .stderr(predicate::str::contains("is read-only"));
    assert_eq!(fs::read_to_string(&locked).unwrap(), "kept\n");
}

/// A run ended by SIGTERM or SIGINT while it plans leaves the outputs as they were and no file
/// beside them.
#[test]
fn a_terminated_plan_leaves_nothing_behind() {
    let dir = tempfile::tempdir().unwrap();
    let cls = dir.path().join("g.cls");
    let shape = HardProgram { gotos: 4000, moves: 40, crossings: 1, corners_per_move: 4 };
    fs::write(&cls, hard_program(&shape)).unwrap();
    let (program, trajectory) = (dir.path().join("p.ngc"), dir.path().join("t.csv"));
    for signal in ["TERM", "INT"] {
        fs::write(&program, "old\n").unwrap();
        fs::write(&trajectory, "old\n").unwrap();
        let mut child = Process::new(env!("CARGO_BIN_EXE_trimule"))
            .args(["-q", "plan"])
            .arg(&cls)
            .arg("--program")
            .arg(&program)
            .arg("--trajectory")
            .arg(&trajectory)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(1500));
        Process::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        let status = child.wait().unwrap();
        assert!(!status.success(), "{signal}: the plan had finished");
        assert_eq!(fs::read_to_string(&program).unwrap(), "old\n");
        assert_eq!(fs::read_to_string(&trajectory).unwrap(), "old\n");
        assert_eq!(names(dir.path()), ["g.cls", "p.ngc", "t.csv"], "{signal}");
    }
}

/// `--period` below 1 ms plans (the simulation follows it in two steps), and `--max-samples 1e10`
/// is read as its help writes the range.
#[test]
fn a_short_period_and_a_count_in_exponent_form_work() {
    trimule()
        .args(["-q", "--max-samples", "1e10", "plan"])
        .arg(arc())
        .args(PAPER)
        .args(["--period", "5e-4"])
        .timeout(QUICK)
        .assert()
        .success()
        .stdout(predicate::str::contains("every 0.25 ms"));
    trimule()
        .args(["--max-samples", "1.5", "check"])
        .arg(arc())
        .assert()
        .code(2)
        .stderr(predicate::str::contains("not a whole number"));
}

/// `poses.csv` in `dir`: `rows` poses within reach, the tool axis tilting a little.
fn poses_csv(dir: &Path, rows: usize) -> PathBuf {
    let csv = dir.join("poses.csv");
    let mut text = String::from("x,y,z,wx,wy,wz\n");
    for k in 0..rows {
        text.push_str(&format!("{},10,1350,0,0.{},1\n", k % 7, k % 10));
    }
    fs::write(&csv, text).unwrap();
    csv
}

/// A table to a pipe (or out of a CSV into `.npy`, whose header needs the row count) is
/// spooled to a temporary file, not held: two million rows of `.npy` through a pipe run in an
/// address space that holding their 160 MB of results did not fit (it failed at 500 MB), and
/// the bytes are the streamed file's.
#[test]
fn a_table_to_a_pipe_runs_in_the_memory_of_a_stream() {
    let dir = tempfile::tempdir().unwrap();
    let csv = poses_csv(dir.path(), 2_000_000);
    let (piped, file) = (dir.path().join("piped.npy"), dir.path().join("file.npy"));
    let bin = env!("CARGO_BIN_EXE_trimule");
    let (csv, piped_, file_) = (csv.display(), piped.display(), file.display());
    let script = format!(
        "set -o pipefail; ulimit -v 400000; '{bin}' ik '{csv}' --format npy | cat > '{piped_}' \
         && '{bin}' ik '{csv}' --format npy > '{file_}'"
    );
    let status =
        Process::new("bash").args(["-c", &script]).env("RAYON_NUM_THREADS", "2").status().unwrap();
    assert!(status.success(), "{status:?}");
    let bytes = fs::read(&piped).unwrap();
    assert_eq!(bytes.len(), 160_000_256, "a header of 256 bytes, ten f64 columns of 2e6 rows");
    assert!(bytes == fs::read(&file).unwrap(), "the pipe's bytes are the file's");
}

/// `ik --format json` streams to a file as CSV does: a million rows under an address space
/// limit that the table held as JSON values (about 2 KB a row) could not live in, the bytes
/// those serde_json would write.
#[test]
fn json_tables_stream() {
    let dir = tempfile::tempdir().unwrap();
    let csv = poses_csv(dir.path(), 1_000_000);
    let json = dir.path().join("joints.json");
    let script = format!(
        "ulimit -v 1500000; exec '{}' ik '{}' --format json > '{}'",
        env!("CARGO_BIN_EXE_trimule"),
        csv.display(),
        json.display()
    );
    let status =
        Process::new("sh").args(["-c", &script]).env("RAYON_NUM_THREADS", "2").status().unwrap();
    assert!(status.success(), "{status:?}");
    let text = fs::read_to_string(&json).unwrap();
    assert!(text.starts_with("[\n  {\n    \"q1\": ") && text.ends_with("\n  }\n]\n"));
    assert_eq!(text.matches("\n  {\n").count(), 1_000_000);
    // The bytes are those of serde_json's pretty printer, to a file and to a pipe alike.
    let small = dir.path().join("small.csv");
    fs::write(&small, "x,y,z,wx,wy,wz\n0,10,1350,0,0,1\n1,10,1350,0,0.1,1\n").unwrap();
    let piped = trimule().arg("ik").arg(&small).args(["--format", "json"]).output().unwrap();
    // What serde_json writes of the rows `ik` gives as CSV (Rust reads its numbers exactly).
    let csv = trimule().arg("ik").arg(&small).output().unwrap();
    let csv = String::from_utf8(csv.stdout).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let rows: Vec<serde_json::Value> = csv
        .lines()
        .skip(1)
        .map(|l| {
            let values = l.split(',').map(|v| serde_json::json!(v.parse::<f64>().unwrap()));
            serde_json::Value::Object(header.iter().map(|h| (*h).to_owned()).zip(values).collect())
        })
        .collect();
    let pretty = serde_json::to_string_pretty(&rows).unwrap() + "\n";
    assert_eq!(String::from_utf8(piped.stdout).unwrap(), pretty);
}

/// The words of issue 28: unreachable points once per line, no "0.0 mm" move, no 300-digit
/// numbers, no internal words, a UTF-16 file named as one, a zero feed refused at its line.
#[test]
fn messages_say_what_a_user_can_act_on() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &[u8]| {
        let path = dir.path().join(name);
        fs::write(&path, text).unwrap();
        path
    };
    // Three GOTOs out of reach at corners that split them into stretches sharing their ends
    // (they were "5 CAM point(s) on line(s) 3, 3, 4, 4, 5").
    let far = write(
        "far.cls",
        b"GOTO/0,0,0,0,0,1\nGOTO/0,0,900,0,0,1\nGOTO/50,0,900,0,0,1\nGOTO/50,50,900,0,0,1\nGOTO/0,50,900,0,0,1\n",
    );
    trimule()
        .arg("plan")
        .arg(&far)
        .args(PAPER)
        .assert()
        .code(3)
        .stderr(predicate::str::contains("3 CAM points out of reach, on lines 3, 4, 5;"));
    let short =
        write("short.cls", b"GOTO/0,0,0,0,0,1\nGOTO/0.04,0,0,0,0,1\nRAPID\nGOTO/20,0,0,0,0,1\n");
    trimule()
        .arg("check")
        .arg(&short)
        .args(PAPER)
        .assert()
        .stdout(predicate::str::contains("0.04 mm programmed"))
        .stdout(predicate::str::contains("1 point, no path to follow"))
        .stdout(predicate::str::contains("0.0 mm").not());
    let big = format!("1{}", "0".repeat(300));
    let huge = write(
        "huge.cls",
        format!("TOOL PATH/A,TOOL,EM10\nFEDRAT/MMPM,{big}\nINTOL/{big}\nGOTO/0,0,0,0,0,1\nGOTO/10,0,0,0,0,1\nEND-OF-PATH\n")
            .as_bytes(),
    );
    let out = trimule().arg("check").arg(&huge).args(PAPER).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(!text.contains("0000000000"), "{text}");
    assert!(text.contains("feed 1e300 mm/min") && text.contains("tolerance 1e300 mm"), "{text}");
    let zero = write("zero.cls", b"FEDRAT/MMPM,0\nGOTO/0,0,0,0,0,1\nGOTO/10,0,0,0,0,1\n");
    trimule()
        .arg("check")
        .arg(&zero)
        .assert()
        .code(1)
        .stderr(predicate::str::contains("line 1").and(predicate::str::contains("a feed of 0")));
    let wide: Vec<u8> =
        "\u{feff}GOTO/0,0,0,0,0,1\n".encode_utf16().flat_map(u16::to_le_bytes).collect();
    let utf16 = write("utf16.cls", &wide);
    trimule().arg("check").arg(&utf16).assert().code(1).stderr(
        predicate::str::contains("a UTF-16 text file").and(predicate::str::contains("iconv")),
    );
    let csv = write("far.csv", b"x,y,z,i,j,k\n0,0,0,0,0,1\n1e308,0,0,0,0,1\n");
    trimule()
        .arg("check")
        .arg(&csv)
        .assert()
        .code(1)
        .stderr(
            predicate::str::contains(": line ")
                .and(predicate::str::contains("beyond any machine's reach")),
        )
        .stderr(predicate::str::contains("NaN").not().and(predicate::str::contains("inf").not()));
    let comments = write("comments.cls", b"$$ only comments\n$$ and more\n");
    trimule()
        .arg("plan")
        .arg(&comments)
        .assert()
        .code(1)
        .stderr(predicate::str::contains("no CL point"));
}

/// The robot configuration's iteration counts, tolerances and every value are range-checked
/// when it is read, naming the key, before any work.
#[test]
fn absurd_robot_configurations_are_refused_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let toml = trimule::robot::trimule::DEFAULT_ROBOT_TOML;
    for (from, to, key) in [
        (
            "max_iterations = 30",
            "max_iterations = 18446744073709551615",
            "forward_kinematics.max_iterations",
        ),
        ("tolerance_mm = 1e-10", "tolerance_mm = 1e-300", "forward_kinematics.tolerance_mm"),
        ("tolerance_mm = 1e-10", "tolerance_mm = 4.49", "forward_kinematics.tolerance_mm"),
        ("height_mm = 300.0", "height_mm = 1e300", "workspace.height_mm"),
        ("d_w_mm = 350.0", "d_w_mm = 1e-300", "geometry.d_w_mm"),
        (
            "# offset_mm = [0.0, 0.0, 1350.0]",
            "offset_mm = [0.0, 0.0, 1.8e19]",
            "workpiece.offset_mm",
        ),
    ] {
        let mut text = toml.replace(from, to);
        if key.starts_with("workpiece") {
            text = text.replace("# [workpiece]\n# rotation", "[workpiece]\nrotation");
        }
        assert!(text.contains(to));
        let robot = dir.path().join("r.toml");
        fs::write(&robot, text).unwrap();
        trimule()
            .arg("--robot")
            .arg(&robot)
            .args(["config", "show"])
            .timeout(QUICK)
            .assert()
            .code(1)
            .stderr(
                predicate::str::contains(format!("{key} = "))
                    .and(predicate::str::contains("must lie in")),
            );
    }
}
