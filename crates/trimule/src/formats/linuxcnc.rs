//! LinuxCNC 2.9 configurations for a machine's five joints: the INI file, the HAL file, a
//! tool table and the HAL file's component of the program's state, and for the playback route the operator's G-code program, its user M-codes
//! and the stream of planned samples they play, written as text (docs/linuxcnc.md says why
//! each value is what it is).

use std::fmt::Write as _;

use crate::formats::joint_program::{COMMENT_WIDTH, wrapped};
use crate::robot::{Joint, JointLimits, Joints, Robot};

/// How LinuxCNC runs trimule's motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LinuxcncRoute {
    /// The planned samples themselves, one per servo period: the operator opens and runs
    /// [`PLAYBACK_PROGRAM`], whose `M100` ([`write_playback_files`]) has `streamer.0` play
    /// [`STREAM_FILE`] to the drives and waits for its end; LinuxCNC's planner moves only to the
    /// start and, with the drives standing, to the end. Every joint keeps the plan's speeds and
    /// accelerations (the planner's `[AXIS_*]` accelerations are the joints' own) and the
    /// plan's time. The plan must be sampled at the servo period.
    #[default]
    Playback,
    /// The joint program's blocks through LinuxCNC's planner, whose accelerations are
    /// [`planner_accel_factor`] times the joints' so that its blends keep the blocks' times:
    /// in the planned time, but with commanded accelerations several times the joints' limits
    /// for milliseconds at the junctions (docs/linuxcnc.md).
    PlannerScaled,
}

/// The operator's program of [`LinuxcncRoute::Playback`], in the configuration's directory.
pub const PLAYBACK_PROGRAM: &str = "trimule.ngc";
/// The planned samples [`LinuxcncRoute::Playback`] plays: one line of the five joints (mm,
/// degrees) per servo period.
pub const STREAM_FILE: &str = "trimule.stream";

/// Why a LinuxCNC configuration cannot be written for a motion.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LinuxcncError {
    /// The playback plays one sample per servo period, and the motion is sampled otherwise.
    #[error(
        "the playback plays one planned sample per servo period ({servo} s), and the motion is \
         sampled every {control} s: plan it at the servo period, or use the planner route"
    )]
    PeriodNotServo {
        /// The motion's control period, s.
        control: f64,
        /// The servo period, s.
        servo: f64,
    },
}

/// How the LinuxCNC configuration is written.
#[derive(Debug, Clone, PartialEq)]
pub struct LinuxcncSettings {
    /// How LinuxCNC runs the motion; the playback by default.
    pub route: LinuxcncRoute,
    /// The servo period, s; 1 ms by default.
    pub servo_period: f64,
    /// The shortest block of the programs it runs, s: the control period they are sampled at.
    pub shortest_block: f64,
    /// Comment lines for the INI file's head (what it was written from).
    pub header: Vec<String>,
}

impl Default for LinuxcncSettings {
    fn default() -> Self {
        Self {
            route: LinuxcncRoute::default(),
            servo_period: 0.001,
            shortest_block: 0.01,
            header: Vec::new(),
        }
    }
}

impl LinuxcncSettings {
    /// Whether a motion sampled every `control` seconds can run by this route: the playback
    /// needs one sample per servo period.
    ///
    /// # Errors
    /// [`LinuxcncError::PeriodNotServo`] for the playback of a motion sampled otherwise.
    ///
    /// ```
    /// use trimule::formats::{LinuxcncRoute, LinuxcncSettings};
    /// let playback = LinuxcncSettings::default();
    /// assert!(playback.check_period(0.001).is_ok() && playback.check_period(0.01).is_err());
    /// let planner = LinuxcncSettings { route: LinuxcncRoute::PlannerScaled, ..playback };
    /// assert!(planner.check_period(0.01).is_ok());
    /// ```
    pub fn check_period(&self, control: f64) -> Result<(), LinuxcncError> {
        let servo = self.servo_period;
        if self.route == LinuxcncRoute::Playback && (control - servo).abs() > 1e-9 * servo {
            return Err(LinuxcncError::PeriodNotServo { control, servo });
        }
        Ok(())
    }
}

/// A LinuxCNC configuration: the files of its directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LinuxcncConfig {
    /// `trimule.ini`.
    pub ini: String,
    /// `trimule.hal`, which the INI names.
    pub hal: String,
    /// `trimule.tbl`, the (empty) tool table the INI names.
    pub tool_table: String,
    /// `trimule-state`, the HAL file's component of the task's program state (a Python
    /// script: an executable).
    pub state_component: String,
}

/// The factor by which the planner's acceleration limits (`[AXIS_*] MAX_ACCELERATION`) exceed
/// the joints' own: LinuxCNC blends every junction of a five-joint move parabolically, halves
/// each block's acceleration and plans it to stop at its end, so a block of `T` seconds keeps
/// its time only if `T >= 2 v / a'` at the planner's `a'` for every joint moving at `v`. At
/// the joints' speed limits and the shortest block that asks `a' / a >= 2 v / (a T)`; 1.8
/// times that, rounded up, keeps LinuxCNC within 0.006 mm / 0.004 degree of the planned
/// joint path (its blends round the blocks' corners over 2 v / a' seconds; at 1.2 times it
/// was 0.009 mm on a real file, docs/linuxcnc.md).
///
/// ```
/// use trimule::formats::planner_accel_factor;
/// use trimule::robot::JointLimits;
/// let l = JointLimits { speed: [250.0, 250.0, 250.0, 1.5, 1.3], accel: [2000.0, 2000.0, 2000.0, 9.5, 7.8], jerk: None };
/// // The A axis binds: 2 x 1.3 / (7.8 x 0.01) = 33.3, times 1.8 = 60.
/// assert_eq!(planner_accel_factor(&l, 0.01), 60.0);
/// ```
#[must_use]
pub fn planner_accel_factor(limits: &JointLimits, shortest_block: f64) -> f64 {
    let need = (0..5)
        .map(|j| 2.0 * limits.speed[j] / (limits.accel[j] * shortest_block))
        .fold(1.0, f64::max);
    // (Less a hair, so that 1.8 x 33.333... = 60.000...01 stays 60.)
    (1.8 * need - 1e-9).ceil()
}

/// The configuration of `robot`'s joints: trivkins with joints 0-4 on the axes of their
/// letters (linear joints in mm, rotary ones in degrees); `[JOINT_*]` with the joints' own
/// limits and their ranges ([`crate::robot::JointSpec::range`]) as soft limits; `[AXIS_*]` with the speed limits and [`planner_accel_factor`] times the
/// acceleration limits; homing without switches that puts every joint at `start` (the
/// program's first sample); a HAL file whose simulated drives follow their commands exactly
/// and which hands the drives to `streamer.0` once the signal `playback` rises (one line of
/// five joint values per servo period, fed by `halstreamer`), stops the stream at the first
/// Machine Off, E-stop, Pause, Abort or `feed-hold` (`motion.motion-enabled`, the state
/// component's `program-running`), and passes every drive command through a `limit3` at the
/// joint's range, speed and acceleration, which brings a stopped stream to rest within them.
///
/// ```
/// use trimule::formats::{LinuxcncRoute, LinuxcncSettings, write_linuxcnc_config};
/// use trimule::robot::Joints;
/// let start = Joints([800.0, 700.0, 700.0, 0.0, 0.1]);
/// let robot = trimule::TriMule::default();
/// let c = write_linuxcnc_config(&robot, &start, &LinuxcncSettings::default());
/// assert!(c.ini.contains("[KINS]\nKINEMATICS = trivkins coordinates=UVWCA\nJOINTS = 5\n"));
/// // The playback route keeps the joints' own accelerations; the planner's are scaled.
/// assert!(c.ini.contains("[AXIS_U]\nMAX_VELOCITY = 250.000000\nMAX_ACCELERATION = 2000.000000\n"));
/// let planner = LinuxcncSettings { route: LinuxcncRoute::PlannerScaled, ..LinuxcncSettings::default() };
/// let c = write_linuxcnc_config(&robot, &start, &planner);
/// assert!(c.ini.contains("[AXIS_U]\nMAX_VELOCITY = 250.000000\nMAX_ACCELERATION = 120000.000000\n"));
/// assert!(c.hal.contains("net j0-pos-cmd joint.0.pos-cmd => j0-mux.in0 j0-handback.in1\n"));
/// ```
#[must_use]
pub fn write_linuxcnc_config<R: Robot + ?Sized>(
    robot: &R,
    start: &Joints,
    settings: &LinuxcncSettings,
) -> LinuxcncConfig {
    let (machine, limits) = (robot.machine(), robot.limits());
    let ini = ini(robot, start, settings);
    let mut hal = format!(
        "# HAL of the simulated {}, written by trimule: motion, and drives that follow their\n\
         # commands exactly.\n{HAL_MOTION}",
        machine.name
    );
    for j in 0..5 {
        let spec = &machine.joints[j];
        let (lo, hi) = (joint_units(j, spec.range.0), joint_units(j, spec.range.1));
        let (v, a) = (joint_units(j, limits.speed[j]), joint_units(j, limits.accel[j]));
        let _ = write!(
            hal,
            "\n# joint {j}: j{j}-sel is its command in joint units, from motion or the streamer;\n\
             # j{j}-cmd the same through j{j}-limit (limit3: within the joint's range, speed and\n\
             # acceleration; it passes a command within them exactly, and follows motion's\n\
             # untouched while the stream is not on, through homing's jump of the joint units);\n\
             # j{j}-drive the same in motor units (plus motion's homing offset), what a drive gets.\n\
             # Motion's feedback is the drive's (here its command), and its own command while\n\
             # the stream drives: motion's command stands still then, and no following error.\n\
             addf j{j}-mux servo-thread\naddf j{j}-limit servo-thread\naddf j{j}-rest servo-thread\n\
             addf j{j}-handback servo-thread\n\
             addf j{j}-motor servo-thread\naddf j{j}-fb servo-thread\n\
             net streamed => j{j}-mux.sel\n\
             net j{j}-pos-cmd joint.{j}.pos-cmd => j{j}-mux.in0 j{j}-handback.in1\n\
             net j{j}-stream streamer.0.pin.{j} => j{j}-mux.in1\n\
             net j{j}-sel j{j}-mux.out => j{j}-limit.in j{j}-rest.in1\n\
             net streamed-off => j{j}-limit.load\n\
             setp j{j}-limit.min {lo:.6}\nsetp j{j}-limit.max {hi:.6}\n\
             setp j{j}-limit.maxv {v:.6}\nsetp j{j}-limit.maxa {a:.6}\n\
             net j{j}-cmd j{j}-limit.out => j{j}-motor.in0 j{j}-rest.in2 j{j}-handback.in2 motion.analog-in-0{j}\n\
             # Motion's command where the drive stands, within 1e-6 (M101 hands back only then).\n\
             setp j{j}-handback.difference 1e-6\n\
             net j{j}-at-handback j{j}-handback.out => handback-ready.in-0{j}\n\
             setp j{j}-rest.difference 1e-9\n\
             net j{j}-at-rest j{j}-rest.out => playback-rest.in-0{j}\n\
             net j{j}-motor-offset joint.{j}.motor-offset => j{j}-motor.in1\n\
             net j{j}-drive j{j}-motor.out => j{j}-fb.in0\n\
             net j{j}-motor-cmd joint.{j}.motor-pos-cmd => j{j}-fb.in1\n\
             net streamed => j{j}-fb.sel\n\
             net j{j}-fb j{j}-fb.out => joint.{j}.motor-pos-fb\n"
        );
    }
    hal.push_str(
        "\n# Every joint's command where its limit3 is sent (jN-rest): once streamer.0 holds its\n\
         # sample after a stop, the joints at rest there (M100 waits for it).\naddf playback-rest servo-thread\nnet playback-rest playback-rest.and\n\
         # Every joint's motion command where its drive stands (jN-handback).\n\
         addf handback-ready servo-thread\nnet handback-ready handback-ready.and\n\
         \nnet estop-loop iocontrol.0.user-enable-out => iocontrol.0.emc-enable-in\n\
         net tool-prep-loop iocontrol.0.tool-prepare => iocontrol.0.tool-prepared\n\
         net tool-change-loop iocontrol.0.tool-change => iocontrol.0.tool-changed\n",
    );
    LinuxcncConfig {
        ini,
        hal,
        tool_table: "T1 P1 D0 Z0 ;\n".to_owned(),
        state_component: STATE_COMPONENT.to_owned(),
    }
}

/// A joint's value in LinuxCNC's joint units: mm for the linear joints, degrees for the
/// rotary ones.
fn joint_units(j: usize, x: f64) -> f64 {
    if Joint::ALL[j].is_linear() { x } else { x.to_degrees() }
}

/// The HAL file's motion and playback, before the joints' own lines.
const HAL_MOTION: &str = "loadrt [KINS]KINEMATICS\n\
     # num_aio=5: each joint's command reaches the operator's program (M66 E0..E4).\n\
     loadrt [EMCMOT]EMCMOT servo_period_nsec=[EMCMOT]SERVO_PERIOD num_joints=[KINS]JOINTS num_aio=5\n\
     addf motion-command-handler servo-thread\n\
     addf motion-controller servo-thread\n\
     \n\
     # Playback: streamer.0 replays planned joint samples, one per servo period, in place of\n\
     # motion's commands (the M100 script sets the signal `playback` once halstreamer has\n\
     # filled the FIFO). `playing` latches true as `playback` rises and false at the first\n\
     # stop: Machine Off or E-stop (motion.motion-enabled false), Pause or Abort\n\
     # (trimule-state.program-running false), the signal `feed-hold` (motion.feed-hold: wire\n\
     # a feed-hold button to it). streamer.0 plays while `playing` is true and then holds its\n\
     # sample; each joint's limit3 brings its command from its speed to rest there within\n\
     # the joint's acceleration (each joint on its own, time-optimally: past the sample by\n\
     # up to v^2 / 2a and back, off the path on the way).\n\
     # Only a new `playback` starts it again, never a Resume: the operator's program says\n\
     # that the playback stopped. `streamed` (the drives take the stream) latches true with\n\
     # `playing` and false with `playback`: a stop before the first sample leaves the drives\n\
     # with motion.\n\
     # trimule-state (a script here) puts the task's program state on HAL: no program running\n\
     # while it is paused or idle (after an Abort). (halui would, but LinuxCNC 2.9's crashes\n\
     # on a machine of U V W axes.)\n\
     loadusr -Wn trimule-state ./trimule-state\n\
     loadrt not names=playback-not,feed-hold-not\n\
     loadrt logic names=playback-stop,playback-reset,playback-stream,playback-rest,handback-ready personality=0x803,0x202,0x202,0x105,0x105\n\
     loadrt flipflop names=playback-latch,playback-streamed\n\
     loadrt streamer depth=[TRIMULE]STREAM_DEPTH cfg=fffff\n\
     loadrt mux2 names=j0-mux,j1-mux,j2-mux,j3-mux,j4-mux,j0-fb,j1-fb,j2-fb,j3-fb,j4-fb\n\
     loadrt limit3 names=j0-limit,j1-limit,j2-limit,j3-limit,j4-limit\n\
     loadrt near names=j0-rest,j1-rest,j2-rest,j3-rest,j4-rest,j0-handback,j1-handback,j2-handback,j3-handback,j4-handback\n\
     loadrt sum2 names=j0-motor,j1-motor,j2-motor,j3-motor,j4-motor\n\
     # In this order in the servo thread: a stop reaches the streamer in the period it happens.\n\
     addf playback-not servo-thread\n\
     addf feed-hold-not servo-thread\n\
     addf playback-stop servo-thread\n\
     addf playback-reset servo-thread\n\
     addf playback-latch servo-thread\n\
     addf playback-streamed servo-thread\n\
     addf playback-stream servo-thread\n\
     addf streamer.0 servo-thread\n\
     net playback => playback-not.in playback-latch.clk motion.digital-in-01\n\
     net playback-off playback-not.out => playback-reset.in-01 playback-streamed.reset\n\
     net feed-hold => motion.feed-hold feed-hold-not.in\n\
     net motion-enabled motion.motion-enabled => playback-stop.in-00\n\
     net program-running trimule-state.program-running => playback-stop.in-01\n\
     net no-feed-hold feed-hold-not.out => playback-stop.in-02\n\
     net playback-stop playback-stop.nand => playback-reset.in-00\n\
     net playback-reset playback-reset.or => playback-latch.reset\n\
     setp playback-latch.data 1\n\
     setp playback-streamed.data 1\n\
     net playing playback-latch.out => playback-streamed.clk playback-stream.in-00 motion.digital-in-00\n\
     net streamed playback-streamed.out\n\
     net streamed-off playback-streamed.out-not\n\
     # `playback-drain` (M100, while `playback` is false) empties the FIFO of what a stopped\n\
     # playback left: streamer.0's output goes nowhere then.\n\
     net playback-drain => playback-stream.in-01\n\
     net playback-stream playback-stream.or => streamer.0.enable\n\
     # A new signal takes its first pin's value (streamer.0.enable starts true): start false.\n\
     sets playback 0\n\
     sets playback-drain 0\n";

/// The HAL component `trimule-state` that [`LinuxcncConfig::state_component`] is: the
/// task's program state, read by LinuxCNC's Python module every 2 ms, on the pin
/// `program-running` (a program running in auto mode, neither paused nor idle).
const STATE_COMPONENT: &str = "#!/usr/bin/python3\n\
     # trimule-state, written by trimule: LinuxCNC's program state on HAL, for trimule.hal's\n\
     # playback (its stop). program-running: a program runs, neither paused nor idle.\n\
     import time\n\
     \n\
     import hal\n\
     import linuxcnc\n\
     \n\
     component = hal.component(\"trimule-state\")\n\
     component.newpin(\"program-running\", hal.HAL_BIT, hal.HAL_OUT)\n\
     component.ready()\n\
     RUNNING = (linuxcnc.INTERP_READING, linuxcnc.INTERP_WAITING)\n\
     stat = None\n\
     while True:\n\
     \x20   try:\n\
     \x20       # The task starts after the HAL files: connect when it is there.\n\
     \x20       stat = stat or linuxcnc.stat()\n\
     \x20       stat.poll()\n\
     \x20       component[\"program-running\"] = (\n\
     \x20           stat.task_mode == linuxcnc.MODE_AUTO\n\
     \x20           and stat.interp_state in RUNNING\n\
     \x20           and not stat.task_paused\n\
     \x20       )\n\
     \x20   except linuxcnc.error:\n\
     \x20       stat = None\n\
     \x20       component[\"program-running\"] = False\n\
     \x20   time.sleep(0.002)\n";

/// The INI file of [`write_linuxcnc_config`].
fn ini<R: Robot + ?Sized>(robot: &R, start: &Joints, settings: &LinuxcncSettings) -> String {
    let (machine, limits) = (robot.machine(), robot.limits());
    let playback = settings.route == LinuxcncRoute::Playback;
    let k = if playback { 1.0 } else { planner_accel_factor(limits, settings.shortest_block) };
    let letters = machine.letters();
    let start = start.to_array();
    let unit = joint_units;
    let servo_ns = (settings.servo_period * 1e9).round();
    let mut ini = String::new();
    let w = &mut ini;
    let _ = writeln!(
        w,
        "# LinuxCNC 2.9 configuration of the {}'s joints, written by trimule.",
        machine.name
    );
    for line in &settings.header {
        for piece in wrapped(&line.replace(['\n', '\r'], " "), COMMENT_WIDTH) {
            let _ = writeln!(w, "# {piece}");
        }
    }
    if playback {
        let _ = writeln!(
            w,
            "# The playback: open {PLAYBACK_PROGRAM} and Run. Its M100 (a script here, found by\n\
             # [RS274NGC] USER_M_PATH) has streamer.0 play {STREAM_FILE}, the planned joints one\n\
             # line per servo period, to the drives (the signal `playback` switches trimule.hal's\n\
             # muxes) and waits for its end; LinuxCNC's planner moves only to the start and,\n\
             # with the drives standing, to the end (M101 hands the drives back). [AXIS_*] are\n\
             # the joints' own limits. Pause, Abort, Machine Off, E-stop and the HAL signal\n\
             # `feed-hold` stop the playback: each joint, on its own, comes to rest within its\n\
             # speed and acceleration (trimule.hal's limit3) at the planned sample where the\n\
             # stream stopped, overshooting it and coming back (the tool leaves the path on\n\
             # the way), and the program ends saying so (after a Pause at Resume, after an\n\
             # Abort at the next Run). No Resume of the plan. On a machine wire the drives'\n\
             # enables from joint.N.amp-enable-out and a feed-hold button to `feed-hold`\n\
             # (trimule.hal)."
        );
    } else {
        let _ = writeln!(
            w,
            "# [AXIS_*] MAX_ACCELERATION is {k} times the joint's: LinuxCNC's planner blends the\n\
             # junctions of five-joint moves parabolically at half its acceleration and plans every\n\
             # block to stop, so a {} s block keeps its time only at 2 v / a <= {} s. trimule's\n\
             # schedule keeps the joints within [JOINT_*]; LinuxCNC does not check those in\n\
             # coordinated motion, and its blends command several times their accelerations for\n\
             # milliseconds at the junctions.",
            settings.shortest_block, settings.shortest_block
        );
    }
    let _ = write!(
        w,
        "\n[EMC]\nVERSION = 1.1\nMACHINE = {}\nDEBUG = 0\n\
         \n[DISPLAY]\nDISPLAY = axis\nCYCLE_TIME = 0.100\n\
         \n[TASK]\nTASK = milltask\nCYCLE_TIME = 0.001\n\
         \n[RS274NGC]\nPARAMETER_FILE = trimule.var\nRS274NGC_STARTUP_CODE = G21 G90 G94 G40 G49 G64\n{}\
         \n[EMCMOT]\nEMCMOT = motmod\nCOMM_TIMEOUT = 1.0\nSERVO_PERIOD = {servo_ns}\n\
         \n[EMCIO]\nEMCIO = io\nCYCLE_TIME = 0.100\nTOOL_TABLE = trimule.tbl\n\
         \n[HAL]\nHALFILE = trimule.hal\n\
         \n[TRIMULE]\n# Depth of streamer.0's FIFO, samples (a playback buffers up to this many).\nSTREAM_DEPTH = 131072\n",
        machine.kind,
        if playback {
            "# The playback's M100 and M101 are scripts in this directory.\nUSER_M_PATH = .\n"
        } else {
            ""
        },
    );
    let _ = write!(
        w,
        "\n[TRAJ]\nCOORDINATES = {}\nLINEAR_UNITS = mm\nANGULAR_UNITS = degree\n\
         # A block that moves the linear joints is limited to this speed: all three at theirs.\n\
         MAX_LINEAR_VELOCITY = {:.6}\nDEFAULT_LINEAR_VELOCITY = {:.6}\n\
         MAX_ANGULAR_VELOCITY = {:.6}\nDEFAULT_ANGULAR_VELOCITY = {:.6}\nNO_FORCE_HOMING = 0\n\
         \n[KINS]\nKINEMATICS = trivkins coordinates={}\nJOINTS = 5\n",
        letters.join(" "),
        3f64.sqrt() * limits.speed[..3].iter().copied().fold(0.0, f64::max),
        limits.speed[0],
        limits.speed[3].max(limits.speed[4]).to_degrees(),
        limits.speed[3].min(limits.speed[4]).to_degrees(),
        letters.concat(),
    );
    for j in 0..5 {
        let spec = &machine.joints[j];
        let (lo, hi) = (unit(j, spec.range.0), unit(j, spec.range.1));
        let (v, a) = (unit(j, limits.speed[j]), unit(j, limits.accel[j]));
        let home = unit(j, start[j]);
        let _ = write!(
            w,
            "\n[AXIS_{}]\nMAX_VELOCITY = {v:.6}\nMAX_ACCELERATION = {:.6}\nMIN_LIMIT = {lo:.6}\nMAX_LIMIT = {hi:.6}\n\
             \n[JOINT_{j}]\n# {} ({})\nTYPE = {}\nMAX_VELOCITY = {v:.6}\nMAX_ACCELERATION = {a:.6}\n\
             MIN_LIMIT = {lo:.6}\nMAX_LIMIT = {hi:.6}\n\
             # Simulation: the drives follow exactly. On a machine set these from its drives.\n\
             FERROR = 1e9\nMIN_FERROR = 1e9\n\
             HOME = {home:.6}\nHOME_OFFSET = {home:.6}\nHOME_SEARCH_VEL = 0\nHOME_LATCH_VEL = 0\nHOME_SEQUENCE = 0\n",
            letters[j],
            k * a,
            spec.name,
            spec.label,
            if Joint::ALL[j].is_linear() { "LINEAR" } else { "ANGULAR" },
        );
    }
    ini
}

/// The playback's files beside the configuration ([`LinuxcncRoute::Playback`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlaybackFiles {
    /// [`PLAYBACK_PROGRAM`]: what the operator opens and runs.
    pub program: String,
    /// The user M-codes it calls, as (file name, shell script): `M100` plays [`STREAM_FILE`]
    /// and returns at its end or once a stop has brought the joints to rest, `M101` hands the
    /// drives back to motion. Executables.
    pub m_codes: [(&'static str, String); 2],
}

/// The operator's program and its user M-codes for a playback from `start` (the motion's
/// first sample), its header's comment lines `header`: `G0` to the start (LinuxCNC's planner,
/// within the joints' limits: nothing moves after homing there), `M100` (the planned samples,
/// [`STREAM_FILE`], one per servo period, until their end or a stop; the interpreter waits
/// for it), `G0` to where the drives stand (read from HAL by `M66`: motion's command catches
/// up while the drives stand at the stream's last sample, or where a stop left them), `M101`
/// (the drives back to motion, which stands where they are), then `(ABORT, ...)` if a stop
/// cut the playback short, `M30`. A program run while an earlier, stopped playback still
/// holds the drives (after an Abort) hands them back the same way and ends, saying so.
///
/// ```
/// use trimule::formats::write_playback_files;
/// use trimule::robot::Joints;
/// let start = Joints([800.0, 700.0, 700.0, 0.0, 0.1]);
/// let files = write_playback_files(&trimule::TriMule::default(), &start, &[]);
/// assert!(files.program.contains("\nG0 U800.000000000 V700.000000000 W700.000000000 C0.000000000 A5.729577951\n"));
/// assert!(files.program.contains("\nM100\n") && files.program.ends_with("O101 endif\nM30\n"));
/// assert!(files.m_codes[0].1.contains("halstreamer trimule.stream"));
/// ```
#[must_use]
pub fn write_playback_files<R: Robot + ?Sized>(
    robot: &R,
    start: &Joints,
    header: &[String],
) -> PlaybackFiles {
    let machine = robot.machine();
    let letters = machine.letters();
    let values = stream_values(start);
    let start_words =
        (0..5).map(|j| format!("{}{:.9}", letters[j], values[j])).collect::<Vec<_>>().join(" ");
    // Motion's command to the drives' (trimule.hal's jN-cmd on motion.analog-in-0N), then the
    // drives back to motion. The interpreter reads ahead of a user M-code: a wait for an
    // input (M66 reads `playback`, which M101 clears) makes it run the G0 and M101 before any
    // ABORT after them.
    let words = (0..5).map(|j| format!("{}#<j{j}>", letters[j])).collect::<Vec<_>>().join(" ");
    let handback = |label: u32| {
        let mut text = String::new();
        for j in 0..5 {
            let _ = write!(text, "M66 E{j} L0\n#<j{j}> = #5399\n");
        }
        let _ = write!(
            text,
            "G0 {words}\nM101\nM66 P1 L0\nO{label} if [#5399 EQ 1]\n\
             (ABORT, M101 did not hand the drives back to motion: see its message.)\n\
             O{label} endif\n"
        );
        text
    };
    let mut program = format!(
        "(The {}'s planned motion, played one sample per servo period.)\n\
         (Written by trimule: see trimule.ini.)\n",
        machine.name
    );
    for line in header {
        let clean = line.replace(['\n', '\r'], " ").replace('(', "[").replace(')', "]");
        for piece in wrapped(&clean, COMMENT_WIDTH) {
            let _ = writeln!(program, "({piece})");
        }
    }
    let _ = write!(
        program,
        "G21 G90 G94\n\
         (An earlier playback that was stopped still holds the drives: motion's command to)\n\
         (where they stand, the drives back to motion, and the program ends.)\n\
         M66 P1 L0\nO100 if [#5399 EQ 1]\n{}\
         (ABORT, an earlier playback was stopped: the drives are motion's again where it left \
         them. Move clear, then Run again.)\n\
         O100 endif\n\
         (To the start, within the joints' limits.)\nG0 {start_words}\n\
         (The plan: {STREAM_FILE} through streamer.0, in its time, or until a stop.)\nM100\n\
         (Whether it played to its end, then motion's command to where the drives stand and)\n\
         (the drives back to motion.)\n\
         M66 P0 L0\n#<played> = #5399\n{}\
         O101 if [#<played> EQ 0]\n\
         (ABORT, the playback was stopped by Pause, feed hold, Abort or Machine Off: the joints \
         stand where it stopped them. Move clear, then Run again.)\n\
         O101 endif\nM30\n",
        handback(102),
        handback(103)
    );
    PlaybackFiles {
        program,
        m_codes: [("M100", play_script()), ("M101", HANDBACK_SCRIPT.to_owned())],
    }
}

/// The playback's `M100`: plays [`STREAM_FILE`] and returns at its end or once a stop has
/// brought the joints to rest ([`write_playback_files`]).
fn play_script() -> String {
    format!(
        "#!/bin/sh\n\
         # M100, written by trimule: plays {STREAM_FILE} (the planned joints, one line per servo\n\
         # period) through streamer.0, which drives the joints while the signal `playback` is\n\
         # true, and returns once its last sample is out, or once a stop (trimule.hal's\n\
         # `playing`: Pause, Abort, feed hold, Machine Off, E-stop) has brought the joints to\n\
         # rest. The interpreter waits for it; the program's next lines say which it was.\n\
         cd \"$(dirname \"$0\")\" || exit 1\n\
         # Never while a playback holds the drives: motion's command may be elsewhere.\n\
         [ \"$(halcmd gets playback)\" = FALSE ] || {{ echo 'M100: a playback is on' >&2; exit 1; }}\n\
         # What a stopped playback left: its halstreamer (an Abort may end this script and not\n\
         # its child) and its samples in the FIFO, drained where they go nowhere (`playback`\n\
         # false: the drives follow motion).\n\
         if [ -f halstreamer.pid ]; then\n\
         \x20 pid=$(cat halstreamer.pid)\n\
         \x20 [ \"$(cat /proc/\"$pid\"/comm 2>/dev/null)\" = halstreamer ] && kill \"$pid\"\n\
         \x20 rm -f halstreamer.pid\n\
         fi\n\
         if [ \"$(halcmd getp streamer.0.curr-depth)\" -gt 0 ]; then\n\
         \x20 halcmd sets playback-drain 1\n\
         \x20 while [ \"$(halcmd getp streamer.0.curr-depth)\" -gt 0 ]; do sleep 0.05; done\n\
         \x20 halcmd sets playback-drain 0\n\
         fi\n\
         halstreamer {STREAM_FILE} &\n\
         streamer=$!\n\
         echo $streamer > halstreamer.pid\n\
         trap 'kill $streamer 2>/dev/null; exit 1' INT TERM\n\
         # Fill the FIFO first: all of the stream, or until it is full (halstreamer then refills\n\
         # it as it plays).\n\
         last=-1\n\
         while kill -0 $streamer 2>/dev/null; do\n\
         \x20 depth=$(halcmd getp streamer.0.curr-depth)\n\
         \x20 if [ \"$depth\" = \"$last\" ] && [ \"$depth\" -gt 0 ]; then break; fi\n\
         \x20 last=$depth\n\
         \x20 sleep 0.2\n\
         done\n\
         halcmd sets playback 1 || exit 1\n\
         # Until the last sample is out, or a stop unlatches `playing`.\n\
         sleep 0.01\n\
         while [ \"$(halcmd gets playing)\" = TRUE ]; do\n\
         \x20 if ! kill -0 $streamer 2>/dev/null && [ \"$(halcmd getp streamer.0.curr-depth)\" -eq 0 ]; then\n\
         \x20   wait $streamer || exit 1\n\
         \x20   rm -f halstreamer.pid\n\
         \x20   # One servo period more: the last sample reaches the drives.\n\
         \x20   sleep 0.01\n\
         \x20   exit 0\n\
         \x20 fi\n\
         \x20 sleep 0.005\n\
         done\n\
         kill $streamer 2>/dev/null\n\
         wait $streamer\n\
         rm -f halstreamer.pid\n\
         # Stopped: streamer.0 holds its sample, each joint's limit3 brings it to rest there.\n\
         rest=0\n\
         while [ $rest -lt 3 ]; do\n\
         \x20 if [ \"$(halcmd gets playback-rest)\" = TRUE ]; then rest=$((rest + 1)); else rest=0; fi\n\
         \x20 sleep 0.02\n\
         done\n\
         echo 'M100: the playback was stopped; the joints are at rest where it stopped them' >&2\n"
    )
}

/// The playback's `M101`: hands the drives back to motion once motion's command stands
/// where they are ([`write_playback_files`]).
const HANDBACK_SCRIPT: &str = "#!/bin/sh\n\
         # M101, written by trimule: hands the drives back to motion (the signal `playback`\n\
         # false) once motion's command stands where they are (the program's G0 before it);\n\
         # refuses otherwise: the drives would jump to motion's command.\n\
         # (trimule.hal's handback-ready: every joint's within 1e-6 mm or degree.)\n\
         if [ \"$(halcmd gets handback-ready)\" != TRUE ]; then\n\
         \x20 for j in 0 1 2 3 4; do\n\
         \x20   echo \"M101: joint $j at $(halcmd gets j$j-cmd), motion's command at $(halcmd getp joint.$j.pos-cmd)\" >&2\n\
         \x20 done\n\
         \x20 exit 1\n\
         fi\n\
         exec halcmd sets playback 0\n";

/// A sample's joints in the stream's and the program's units: mm, degrees.
fn stream_values(q: &Joints) -> [f64; 5] {
    let q = q.to_array();
    std::array::from_fn(|j| joint_units(j, q[j]))
}

/// Appends the samples' lines of [`STREAM_FILE`]: the five joints, mm and degrees to 1e-9,
/// as `halstreamer` reads them for `streamer.0` (`cfg=fffff`).
///
/// ```
/// use trimule::robot::Joints;
/// let mut out = String::new();
/// trimule::formats::push_stream_rows(&mut out, &[(0.0, Joints([800.0, 700.0, 700.0, 0.0, std::f64::consts::PI]))]);
/// assert_eq!(out, "800.000000000 700.000000000 700.000000000 0.000000000 180.000000000\n");
/// ```
pub fn push_stream_rows(out: &mut String, samples: &[(f64, Joints)]) {
    for (_, q) in samples {
        let v = stream_values(q);
        let _ = writeln!(out, "{:.9} {:.9} {:.9} {:.9} {:.9}", v[0], v[1], v[2], v[3], v[4]);
    }
}
