//! The LinuxCNC configuration: every number of the INI file recomputed from the machine's
//! joints (their letters, limits and ranges) and the start it was written from.

use std::collections::HashMap;

use trimule::formats::{
    JointProgram, LinuxcncRoute, LinuxcncSettings, ProgramSettings, planner_accel_factor,
    write_linuxcnc_config, write_playback_files,
};
use trimule::robot::{JointLimits, Joints, Robot};

use crate::mock_machine::Gantry;

/// The INI file's `[SECTION] KEY = value` entries (the first of each key).
fn ini(text: &str) -> HashMap<(String, String), String> {
    let mut out = HashMap::new();
    let mut section = String::new();
    for line in text.lines().map(str::trim).filter(|l| !l.starts_with('#') && !l.is_empty()) {
        if let Some(name) = line.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
            section = name.to_owned();
        } else if let Some((k, v)) = line.split_once('=') {
            out.entry((section.clone(), k.trim().to_owned()))
                .or_insert_with(|| v.trim().to_owned());
        }
    }
    out
}

#[test]
fn the_ini_carries_the_limits_ranges_start_and_planner_factor() {
    let limits = JointLimits {
        speed: [200.0, 210.0, 220.0, 0.9, 1.1],
        accel: [1500.0, 1600.0, 1700.0, 5.0, 6.0],
        jerk: None,
    };
    let machine = Gantry::new(limits);
    let start = Joints([800.0, 810.0, 820.0, 0.3, -7.0]);
    let settings = LinuxcncSettings {
        route: LinuxcncRoute::PlannerScaled,
        shortest_block: 0.02,
        ..LinuxcncSettings::default()
    };
    let config = write_linuxcnc_config(&machine, &start, &settings);
    // The playback's is the same but for the planner's accelerations (the joints' own) and
    // the user M-codes' path.
    let playback = write_linuxcnc_config(&machine, &start, &LinuxcncSettings::default());
    let playback_ini = ini(&playback.ini);
    assert_eq!(playback.hal, config.hal);
    assert_eq!(playback_ini[&("RS274NGC".to_owned(), "USER_M_PATH".to_owned())], ".");
    assert!(!config.ini.contains("USER_M_PATH"));
    let ini = ini(&config.ini);
    for (key, value) in &ini {
        if key.1 != "MAX_ACCELERATION" || !key.0.starts_with("AXIS_") {
            assert_eq!(playback_ini.get(key), Some(value), "{key:?}");
        }
    }
    let get = |s: &str, k: &str| -> f64 {
        ini.get(&(s.to_owned(), k.to_owned()))
            .unwrap_or_else(|| panic!("[{s}] {k}"))
            .parse()
            .unwrap()
    };
    // The C axis binds here: 2 x 1.1 / (6 x 0.02) = 18.33..., times 1.8 = 33 exactly (which
    // floating point makes 33.000...01: it must not round up to 34).
    let k = planner_accel_factor(&limits, 0.02);
    assert_eq!(k, 33.0);
    assert_eq!(planner_accel_factor(&limits, 0.021), (1.8f64 * 2.0 * 1.1 / (6.0 * 0.021)).ceil());
    let start = start.to_array();
    assert!(config.ini.contains("\n[KINS]\nKINEMATICS = trivkins coordinates=XYZBC\n"));
    assert!(config.ini.contains("\nCOORDINATES = X Y Z B C\n"));
    assert!(config.ini.contains("\nMACHINE = gantry\n"));
    for (j, letter) in ["X", "Y", "Z", "B", "C"].iter().enumerate() {
        let unit = |x: f64| if j < 3 { x } else { x.to_degrees() };
        let (axis, joint) = (format!("AXIS_{letter}"), format!("JOINT_{j}"));
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * (1.0 + b.abs());
        assert!(close(get(&axis, "MAX_VELOCITY"), unit(limits.speed[j])), "{axis}");
        assert!(close(get(&joint, "MAX_VELOCITY"), unit(limits.speed[j])), "{joint}");
        assert!(close(get(&joint, "MAX_ACCELERATION"), unit(limits.accel[j])), "{joint}");
        assert!(close(get(&axis, "MAX_ACCELERATION"), k * unit(limits.accel[j])), "{axis}");
        let playback_accel: f64 =
            playback_ini[&(axis.clone(), "MAX_ACCELERATION".to_owned())].parse().unwrap();
        assert!(close(playback_accel, unit(limits.accel[j])), "{axis}");
        assert!(close(get(&joint, "HOME"), unit(start[j])), "{joint}");
        // The playback's limit3 keeps each command within the joint's own limits.
        let (lo, hi) = machine.machine().joints[j].range;
        for (pin, value) in [
            ("min", unit(lo)),
            ("max", unit(hi)),
            ("maxv", unit(limits.speed[j])),
            ("maxa", unit(limits.accel[j])),
        ] {
            let line = format!("setp j{j}-limit.{pin} {value:.6}\n");
            assert!(config.hal.contains(&line), "{line}");
        }
        assert!(close(get(&joint, "HOME_OFFSET"), unit(start[j])), "{joint}");
        let (lo, hi) = machine.machine().joints[j].range;
        assert!(
            close(get(&joint, "MIN_LIMIT"), unit(lo)) && close(get(&axis, "MIN_LIMIT"), unit(lo))
        );
        assert!(
            close(get(&joint, "MAX_LIMIT"), unit(hi)) && close(get(&axis, "MAX_LIMIT"), unit(hi))
        );
    }
    assert!((get("TRAJ", "MAX_LINEAR_VELOCITY") - 3f64.sqrt() * 220.0).abs() < 1e-5);
    assert_eq!(get("EMCMOT", "SERVO_PERIOD"), 1e6);
    // The HAL file wires all five joints through the playback muxes: the drive's command
    // from motion or the streamer, motion's feedback from the drive or, while the streamer
    // drives, motion's own command.
    for j in 0..5 {
        for line in [
            format!("net j{j}-stream streamer.0.pin.{j} => j{j}-mux.in1\n"),
            format!("net j{j}-sel j{j}-mux.out => j{j}-limit.in j{j}-rest.in1\n"),
            format!("net j{j}-drive j{j}-motor.out => j{j}-fb.in0\n"),
            format!("net j{j}-motor-cmd joint.{j}.motor-pos-cmd => j{j}-fb.in1\n"),
            format!("net j{j}-fb j{j}-fb.out => joint.{j}.motor-pos-fb\n"),
        ] {
            assert!(config.hal.contains(&line), "{line}");
        }
    }
}

#[test]
fn long_header_lines_are_wrapped_within_linuxcnc_line_length() {
    // A placement comment as `plan` writes it: longer than LinuxCNC's 255 characters a line.
    let numbers = (0..9).map(|k| format!("-0.{k}0015759225755090838")).collect::<Vec<_>>();
    let long = format!("placement automatic: --workpiece-rotation={}", numbers.join(","));
    let word = "x".repeat(450);
    let header = vec![long.clone(), format!("{word} é (tail)")];
    let start = Joints([800.0, 810.0, 820.0, -7.0, 0.3]);
    let samples = [(0.0, start), (0.01, start.with(0, 800.5))];
    let machine = Gantry::default();
    let settings = ProgramSettings::default();
    let program = JointProgram::new(machine.machine(), &settings).write(&samples, &header);
    let config = write_linuxcnc_config(
        &machine,
        &start,
        &LinuxcncSettings { header: header.clone(), ..LinuxcncSettings::default() },
    );
    let playback = write_playback_files(&machine, &start, &header);
    for text in [&program, &config.ini, &playback.program] {
        assert!(text.lines().all(|l| l.len() < 254), "{text}");
    }
    // The playback's program keeps every comment closed, parentheses as brackets.
    for line in playback.program.lines().filter(|l| l.starts_with('(')) {
        assert!(line.ends_with(')') && !line[1..line.len() - 1].contains(['(', ')']), "{line}");
    }
    // Nothing is lost: the comments put back together are the header (the placement broken
    // at the space before its option, the long word inside itself, parentheses as brackets).
    let comments: String = program
        .lines()
        .filter_map(|l| l.strip_prefix('(').and_then(|l| l.strip_suffix(')')))
        .collect();
    assert!(comments.contains(&long.replacen(" --", "--", 1)), "{comments}");
    assert!(program.contains(&format!("\n(--workpiece-rotation={})\n", numbers.join(","))));
    assert!(comments.contains(&format!("{word} é [tail]")), "{comments}");
    assert!(program.contains(&format!("\n({})\n", &word[..250])));
}
