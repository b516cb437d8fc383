//! The table machines against LinuxCNC 2.9's own kinematics: a configuration with
//! `KINEMATICS = xyzac-trt-kins` (and one with `xyzbc-trt-kins`) and the machine's geometry
//! on its HAL pins moves, in world (tool-centre-point) mode, to a thousand poses; at each,
//! LinuxCNC's commanded joints agree with `trimule ik` of the same pose within 1e-6 mm and
//! 1e-9 degrees, on both sides of the tilt and near the pole. And the pole end to end: a
//! finishing pass over a hemisphere through the pole, posted for tool-centre-point control,
//! drives LinuxCNC's C axis beyond its limits; `trimule fix` and `plan --linuxcnc` give a joint
//! program LinuxCNC runs within every joint's limits, in the planned time and on the path.
//! Skipped, saying why, where LinuxCNC is not installed.

use std::path::{Path, PathBuf};
use std::process::Command;

use trimule::formats::{LinuxcncSettings, ProgramOptions, read_cl_file, write_linuxcnc_config};
use trimule::robot::table::Tilt;
use trimule::robot::{Joints, Machine, WorkpieceFrame};
use trimule::{Pose, Robot as _};

use crate::linuxcnc::{check_playback, check_program, numbers, plan_figures, run};
use crate::trimule;

/// The geometry every run uses, off every zero: (pin, value).
const PINS: [(&str, f64); 6] = [
    ("x-rot-point", 12.5),
    ("y-rot-point", -7.25),
    ("z-rot-point", -30.0),
    ("offset", 3.5), // y-offset for A, x-offset for B
    ("z-offset", 45.0),
    ("tool-offset", 80.0),
];

/// The kind's default configuration with the geometry of [`PINS`], travel wide enough for
/// the poses, and the tilt's range `tilt` (degrees).
fn config(kind: &str, tilt: (f64, f64)) -> String {
    let text = trimule::robot::MachineConfig::default_toml(kind).unwrap();
    let offset = if kind == "table-ac" { "y_offset_mm" } else { "x_offset_mm" };
    let mut out = String::new();
    let mut section = String::new();
    for line in text.lines() {
        if line.starts_with('[') {
            section = line.to_owned();
        }
        let key = line.split('=').next().unwrap_or_default().trim();
        let value = |v: f64| format!("{key} = {v}");
        let replaced = match (section.as_str(), key) {
            ("[geometry]", "x_rot_point_mm") => value(PINS[0].1),
            ("[geometry]", "y_rot_point_mm") => value(PINS[1].1),
            ("[geometry]", "z_rot_point_mm") => value(PINS[2].1),
            ("[geometry]", k) if k == offset => value(PINS[3].1),
            ("[geometry]", "z_offset_mm") => value(PINS[4].1),
            ("[geometry]", "tool_offset_mm") => value(PINS[5].1),
            ("[x]" | "[y]" | "[z]", "min_mm") => value(-1000.0),
            ("[x]" | "[y]" | "[z]", "max_mm") => value(1000.0),
            ("[a]" | "[b]", "min_deg") => value(tilt.0),
            ("[a]" | "[b]", "max_deg") => value(tilt.1),
            _ => line.to_owned(),
        };
        out.push_str(&replaced);
        out.push('\n');
    }
    out
}

/// The LinuxCNC configuration for the machine of `text` under its own trt kinematics: the
/// one `--linuxcnc` writes (trivkins, homed at `home`) with the kinematics module and its
/// pins in its place; every speed and acceleration limit `scale` times the joints' (the
/// world-space planner's own, `[AXIS_*]`, the joints' too: a machine set up for
/// tool-centre-point control).
fn trt_config(dir: &Path, kind: &str, text: &str, home: &Joints, scale: f64) {
    let machine = Machine::from_toml_str(text).unwrap();
    let files = write_linuxcnc_config(&machine, home, &LinuxcncSettings::default());
    let limits = machine.limits();
    let module = if kind == "table-ac" { "xyzac-trt-kins" } else { "xyzbc-trt-kins" };
    let letters = if kind == "table-ac" { "XYZAC" } else { "XYZBC" };
    let offset = if kind == "table-ac" { "y-offset" } else { "x-offset" };
    let mut ini = String::new();
    let mut joint = None;
    for line in files.ini.lines() {
        if line == format!("KINEMATICS = trivkins coordinates={letters}") {
            ini.push_str(&format!("KINEMATICS = {module}\n"));
            continue;
        }
        if let Some(axis) = line.strip_prefix("[AXIS_").and_then(|l| l.strip_suffix(']')) {
            joint = letters.find(axis);
        } else if line.starts_with("[JOINT_") {
            joint = line[7..line.len() - 1].parse().ok();
        } else if line.starts_with('[') {
            joint = None;
        }
        let unit = |j: usize, v: f64| if j < 3 { v } else { v.to_degrees() };
        let value = match (joint, line.split(" = ").next()) {
            (Some(j), Some("MAX_VELOCITY")) => Some(unit(j, limits.speed[j])),
            (Some(j), Some("MAX_ACCELERATION")) => Some(unit(j, limits.accel[j])),
            (_, Some(key @ ("MAX_LINEAR_VELOCITY" | "MAX_ANGULAR_VELOCITY"))) => {
                line[key.len() + 3..].parse().ok()
            }
            _ => None,
        };
        match value {
            Some(v) => {
                let key = line.split(" = ").next().unwrap();
                ini.push_str(&format!("{key} = {:.6}\n", scale * v));
            }
            None => {
                ini.push_str(line);
                ini.push('\n');
            }
        }
        if line == "HALFILE = trimule.hal" {
            for (pin, value) in PINS {
                let pin = if pin == "offset" { offset } else { pin };
                ini.push_str(&format!("HALCMD = setp {module}.{pin} {value}\n"));
            }
        }
    }
    assert!(ini.contains(&format!("KINEMATICS = {module}\n")), "{ini}");
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join("trimule.ini"), ini).unwrap();
    std::fs::write(dir.join("trimule.hal"), files.hal).unwrap();
    std::fs::write(dir.join("trimule.tbl"), files.tool_table).unwrap();
    let state = dir.join("trimule-state");
    std::fs::write(&state, files.state_component).unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&state, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
}

/// World poses (X Y Z, tilt, C; mm and degrees) along a random walk that crosses the table's
/// level both ways and dwells near it: a thousand, a tenth of them within 0.1 degree of the
/// pole, C within (-180, 180).
fn poses() -> Vec<[f64; 5]> {
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut unit = move || {
        // xorshift64*: deterministic, no dependency.
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        #[allow(clippy::cast_precision_loss)]
        let v = (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
        v
    };
    let (mut x, mut y, mut z, mut c) = (10.0, 5.0, 20.0, -150.0);
    (0..1000)
        .map(|k| {
            x += 4.0 * unit() - 2.0;
            y += 4.0 * unit() - 2.0;
            z += 4.0 * unit() - 2.0;
            c = (c + 3.0 * unit() + 0.2).min(179.0);
            if c >= 179.0 {
                c = -179.0;
            }
            #[allow(clippy::cast_precision_loss)]
            let phase = k as f64 / 1000.0;
            // Three swings through the level, and every tenth pose within 0.1 degree of it.
            let tilt = if k % 10 == 0 {
                // Near the pole, never on it (there C is undetermined).
                let t = 0.2 * unit() - 0.1;
                t.signum() * t.abs().clamp(1e-4, 0.099)
            } else {
                50.0 * (6.0 * std::f64::consts::PI * phase).sin()
            };
            [x, y, z, tilt, c]
        })
        .collect()
}

/// LinuxCNC's run of `poses` under the kind's trt kinematics: (world, joints) at each.
fn linuxcnc_poses(kind: &str, poses: &[[f64; 5]]) -> Option<Vec<(Vec<f64>, Vec<f64>)>> {
    let dir = tempfile::tempdir().unwrap();
    let text = config(kind, (-110.0, 110.0));
    let machine = Machine::from_toml_str(&text).unwrap();
    let tilt_letter = if kind == "table-ac" { "A" } else { "B" };
    // Homed where the walk starts.
    let [x, y, z, t, c] = poses[0];
    let pose = world_pose(kind, &[x, y, z, t, c]);
    let home = trimule::Robot::inverse(&machine, &pose).unwrap().joints;
    trt_config(&dir.path().join("config"), kind, &text, &home, 20.0);
    let words: String = poses
        .iter()
        .map(|p| format!("X{} Y{} Z{} {tilt_letter}{} C{}\n", p[0], p[1], p[2], p[3], p[4]))
        .collect();
    let list = dir.path().join("poses.txt");
    std::fs::write(&list, words).unwrap();
    let harness = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/linuxcnc/lcnc_run.py");
    let out = dir.path().join("out");
    let output = Command::new("/usr/bin/python3")
        .arg(harness)
        .arg(dir.path().join("config"))
        .arg(&out)
        .arg("--poses")
        .arg(&list)
        .args(["--feed", "100000", "--timeout", "300"])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    if output.status.code() == Some(77) {
        eprintln!("linuxcnc skipped: {}", stdout.trim());
        return None;
    }
    assert!(output.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&output.stderr));
    let summary: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(summary["ok"], true, "{summary}");
    let reached: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("poses.json")).unwrap()).unwrap();
    let numbers = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
    };
    Some(
        reached
            .as_array()
            .unwrap()
            .iter()
            .map(|r| (numbers(&r["world"]), numbers(&r["joints"])))
            .collect(),
    )
}

/// The tool pose of a world position (X Y Z, tilt, C; mm, degrees): the tip a tool length
/// below LinuxCNC's controlled point, in the table's frame, the axis from the angles.
fn world_pose(kind: &str, p: &[f64; 5]) -> trimule::Pose {
    let tilt = if kind == "table-ac" { Tilt::A } else { Tilt::B };
    let tip = nalgebra::Vector3::new(p[0], p[1], p[2] - PINS[5].1);
    let k = tilt.tool_axis(p[3].to_radians(), p[4].to_radians());
    trimule::Pose::from_cam(tip, k).unwrap()
}

/// `trimule ik` of the poses on the machine of `text`: its joints in mm and degrees.
fn trimule_ik(text: &str, poses: &[trimule::Pose]) -> Vec<[f64; 5]> {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("m.toml"), text).unwrap();
    let mut csv = String::from("x,y,z,wx,wy,wz\n");
    for p in poses {
        let (r, w) = (p.tip(), p.axis());
        csv.push_str(&format!("{},{},{},{},{},{}\n", r.x, r.y, r.z, w.x, w.y, w.z));
    }
    let out = trimule()
        .arg("--robot")
        .arg(dir.path().join("m.toml"))
        .arg("ik")
        .write_stdin(csv)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3].to_degrees(), v[4].to_degrees()]
        })
        .collect()
}

fn agree_with_linuxcnc(kind: &str) {
    let wanted = poses();
    let Some(reached) = linuxcnc_poses(kind, &wanted) else { return };
    assert_eq!(reached.len(), wanted.len());
    let tilt_index = if kind == "table-ac" { 3 } else { 4 };
    let world: Vec<[f64; 5]> =
        reached.iter().map(|(w, _)| [w[0], w[1], w[2], w[tilt_index], w[5]]).collect();
    let poses: Vec<trimule::Pose> = world.iter().map(|w| world_pose(kind, w)).collect();
    // trimule keeps the tilt to the side of 0 its range reaches farther: one machine a side.
    let positive = trimule_ik(&config(kind, (-109.9, 110.0)), &poses);
    let negative = trimule_ik(&config(kind, (-110.0, 109.9)), &poses);
    let (mut near_pole, mut sides) = (0, [0, 0]);
    for (k, (w, (_, joints))) in world.iter().zip(&reached).enumerate() {
        let ik = if w[3] >= 0.0 { positive[k] } else { negative[k] };
        sides[usize::from(w[3] < 0.0)] += 1;
        near_pole += usize::from(w[3].abs() < 0.1);
        for j in 0..5 {
            let tolerance = if j < 3 { 1e-6 } else { 1e-9 };
            assert!(
                (ik[j] - joints[j]).abs() <= tolerance,
                "{kind} pose {k} {w:?}, joint {j}: trimule {} LinuxCNC {}",
                ik[j],
                joints[j]
            );
        }
    }
    assert!(near_pole >= 100 && sides[0] >= 300 && sides[1] >= 300, "{near_pole} {sides:?}");
}

#[test]
fn table_ac_inverse_kinematics_agree_with_linuxcnc_xyzac_trt_kins() {
    agree_with_linuxcnc("table-ac");
}

#[test]
fn table_bc_inverse_kinematics_agree_with_linuxcnc_xyzbc_trt_kins() {
    agree_with_linuxcnc("table-bc");
}

/// The hemisphere of `tests/fixtures/tables/` (the library's).
fn hemisphere() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../trimule/tests/fixtures/tables/hemisphere.cls")
}

/// The CL file posted for tool-centre-point control, as a CAM post processor writes it: each
/// CL point's world position (the tip a tool length below LinuxCNC's controlled point) with
/// A and C from its tool axis, C unwrapped along the path and kept where the axis is on the
/// pole, at the programmed feed. Returns the program and the joints of its first point.
fn posted_for_tcp(machine: &Machine, frame: &WorkpieceFrame) -> (String, Joints) {
    let bytes = std::fs::read(hemisphere()).unwrap();
    let (_, program) = read_cl_file(None, &bytes, &ProgramOptions::default()).unwrap();
    let mut text = String::from("%\nG21 G90 G94 G64\n");
    let (mut previous, mut first): (Option<Joints>, Option<Joints>) = (None, None);
    for p in &program.points {
        let pose = frame.to_robot(p.position, p.axis).unwrap();
        let mut joints = match machine.inverse(&pose) {
            Ok(ik) => ik.joints,
            // On the pole C is undetermined: it stays where it was (the axis a nanoradian off
            // the pole toward it).
            Err(_) => {
                let c = previous.map_or(0.0, |q| q[4]);
                let k = Tilt::A.tool_axis(1e-9, c);
                machine.inverse(&Pose::from_cam(pose.tip(), k).unwrap()).unwrap().joints
            }
        };
        if let Some(q) = &previous {
            joints.unwrap_rotary_near(q);
        }
        let world = pose.tip() + nalgebra::Vector3::new(0.0, 0.0, PINS[5].1);
        text.push_str(&format!(
            "G1 X{:.6} Y{:.6} Z{:.6} A{:.7} C{:.7} F1500\n",
            world.x,
            world.y,
            world.z,
            joints[3].to_degrees(),
            joints[4].to_degrees()
        ));
        first.get_or_insert(joints);
        previous = Some(joints);
    }
    text.push_str("M2\n%\n");
    (text, first.unwrap())
}

#[test]
fn the_pole_drives_c_beyond_its_limits_as_posted_and_within_them_as_trimule_plans_it() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("linuxcnc-tables-pole");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let text = config("table-ac", (-10.0, 110.0));
    let machine_toml = dir.join("mill.toml");
    std::fs::write(&machine_toml, &text).unwrap();
    let machine = Machine::from_toml_str(&text).unwrap();
    // The part 150 mm off the C axis along X, as parts sit on a table: where C turns, the
    // X and Y joints swing it round.
    let frame = WorkpieceFrame {
        rotation: nalgebra::Rotation3::identity(),
        offset: nalgebra::Vector3::new(-150.0 - PINS[0].1, -PINS[1].1, -PINS[2].1),
    };
    let limits = *machine.limits();

    // As posted for tool-centre-point control: LinuxCNC's world-space planner keeps X Y Z A C
    // within their limits as world axes (C's axis is its joint: at the pole it turns the half
    // turn at its own speed limit, the tool standing there), not the X and Y joints the turn
    // swings round (LinuxCNC's issue 97).
    let (posted, home) = posted_for_tcp(&machine, &frame);
    let world = dir.join("world.ngc");
    std::fs::write(&world, posted).unwrap();
    let config_dir = dir.join("world-config");
    trt_config(&config_dir, "table-ac", &text, &home, 1.0);
    let job = ["--program", world.to_str().unwrap(), "--names", "x,y,z,a,c"];
    let Some(v) = run(&config_dir, &dir.join("world-run"), &job, None) else { return };
    let (speed, accel) = (numbers(&v, "peak_speed"), numbers(&v, "peak_accel"));
    let over = |j: usize| {
        let unit = |x: f64| if j < 3 { x } else { x.to_degrees() };
        (speed[j] / unit(limits.speed[j])).max(accel[j] / unit(limits.accel[j]))
    };
    let ratios: Vec<f64> = (0..5).map(over).collect();
    eprintln!(
        "as posted: each joint's peak over its limit (speed or acceleration) {ratios:.3?}, {v}"
    );
    assert!(ratios.iter().any(|&r| r > 1.05), "no joint over its limit as posted: {v}");

    // trimule: fix, then plan the joint program for LinuxCNC's joint mode.
    let fixed = dir.join("fixed.cls");
    let placement = [
        "--workpiece-rotation=1,0,0,0,1,0,0,0,1".to_owned(),
        format!("--workpiece-offset={},{},{}", frame.offset.x, frame.offset.y, frame.offset.z),
    ];
    trimule()
        .arg("--robot")
        .arg(&machine_toml)
        .args(["-q", "fix"])
        .arg(hemisphere())
        .arg("-o")
        .arg(&fixed)
        .args(&placement)
        .assert()
        .success();
    let args = [
        "--robot",
        machine_toml.to_str().unwrap(),
        "plan",
        "-q",
        "--simulate",
        fixed.to_str().unwrap(),
    ];
    // The joint program in LinuxCNC's joint mode: in the planned time, on the planned joint
    // path, the tip within the plan's deviation, every joint within its speed limit. (Its
    // planner's blends between blocks ask accelerations beyond the joints' limits at the servo
    // period: the default route below keeps them.)
    let Some(v) = check_program(&machine, &dir, "hemisphere", &args, None, plan_figures) else {
        return;
    };
    let within = |v: &serde_json::Value, what: &str, accelerations: bool| {
        let (speed, accel) = (numbers(v, "peak_speed"), numbers(v, "peak_accel"));
        for j in 0..5 {
            let unit = |x: f64| if j < 3 { x } else { x.to_degrees() };
            let (vl, al) = (unit(limits.speed[j]), unit(limits.accel[j]));
            eprintln!(
                "{what}: joint {j} at up to {:.3} and {:.3} against {vl} and {al}",
                speed[j], accel[j]
            );
            assert!(speed[j] <= 1.05 * vl, "{what}: joint {j}'s speed: {v}");
            assert!(
                !accelerations || accel[j] <= 1.05 * al,
                "{what}: joint {j}'s acceleration: {v}"
            );
        }
    };
    within(&v, "joint program", false);
    // The default route: the operator's program plays the schedule at the servo period
    // through streamer.0, every joint within its speed and acceleration limits as LinuxCNC
    // commands it.
    let (trajectory, config) = (dir.join("hemisphere-1ms.csv"), dir.join("hemisphere-1ms"));
    let quick = args.iter().filter(|a| **a != "--simulate");
    trimule()
        .args(quick)
        .args(["--period", "0.001", "--trajectory"])
        .arg(&trajectory)
        .arg("--linuxcnc")
        .arg(&config)
        .assert()
        .success();
    let run_dir = dir.join("hemisphere-default");
    let v = check_playback(&machine, &config, &run_dir, "hemisphere", &trajectory).unwrap();
    assert!((v["time_ratio"].as_f64().unwrap() - 1.0).abs() < 1e-3, "{v}");
    within(&v, "playback", true);
}
