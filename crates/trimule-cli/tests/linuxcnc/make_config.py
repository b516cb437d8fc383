#!/usr/bin/python3
"""Write a LinuxCNC 2.9 configuration (INI + HAL) for the TriMule's five joints.

A stand-in for `trimule linuxcnc-config` while the harness is being built and for the
experiments of docs/linuxcnc.md: same layout, parameters from the command line.

The joints are U V W (legs, mm), C (theta4, deg), A (theta5, deg) under trivkins; the HAL
file simulates drives that follow their commands exactly and routes each joint's drive
command through a mux so that a `streamer` can replay planned samples (playback mode).
"""

import argparse
import json
import math
import os
import sys

JOINT_NAMES = ["q1", "q2", "q3", "theta4", "theta5"]


def ini_text(p):
    letters = p["letters"]
    lin = [f"[AXIS_{a}]" for a in letters]
    v_leg, a_leg = p["leg_speed"], p["leg_accel"]
    v_c, a_c = math.degrees(p["c_speed"]), math.degrees(p["c_accel"])
    v_a, a_a = math.degrees(p["a_speed"]), math.degrees(p["a_accel"])
    kv, ka = p["vel_factor"], p["accel_factor"]
    # The planner's velocity limit on a block that moves the legs is the leg-space speed
    # |(dq1, dq2, dq3)| / dt: all three legs at their limit is sqrt(3) times one leg's.
    max_lin = math.sqrt(3.0) * v_leg * kv * 1.001
    joints = [
        ("LINEAR", v_leg, a_leg, p["leg_min"], p["leg_max"]),
        ("LINEAR", v_leg, a_leg, p["leg_min"], p["leg_max"]),
        ("LINEAR", v_leg, a_leg, p["leg_min"], p["leg_max"]),
        ("ANGULAR", v_c, a_c, p["c_min"], p["c_max"]),
        ("ANGULAR", v_a, a_a, p["a_min"], p["a_max"]),
    ]
    home = p["home"]
    out = []
    w = out.append
    w("# LinuxCNC 2.9 configuration of the TriMule's joints, written by make_config.py")
    w(f"# {json.dumps(p, sort_keys=True)}")
    w("[EMC]")
    w("VERSION = 1.1")
    w("MACHINE = trimule")
    w("DEBUG = 0")
    w("")
    w("[DISPLAY]")
    w("DISPLAY = dummy")
    w("CYCLE_TIME = 0.100")
    w("")
    w("[TASK]")
    w("TASK = milltask")
    w("CYCLE_TIME = 0.001")
    w("")
    w("[RS274NGC]")
    w("PARAMETER_FILE = trimule.var")
    w("RS274NGC_STARTUP_CODE = G21 G90 G94 G40 G49 G64")
    w("")
    w("[EMCMOT]")
    w("EMCMOT = motmod")
    w("COMM_TIMEOUT = 1.0")
    w(f"SERVO_PERIOD = {p['servo_ns']}")
    w("")
    w("[EMCIO]")
    w("EMCIO = io")
    w("CYCLE_TIME = 0.100")
    w("TOOL_TABLE = trimule.tbl")
    w("")
    w("[HAL]")
    w("HALFILE = trimule.hal")
    w("")
    w("[TRAJ]")
    w(f"COORDINATES = {' '.join(letters)}")
    w("LINEAR_UNITS = mm")
    w("ANGULAR_UNITS = degree")
    w(f"MAX_LINEAR_VELOCITY = {max_lin:.6f}")
    w(f"DEFAULT_LINEAR_VELOCITY = {v_leg:.6f}")
    w(f"MAX_ANGULAR_VELOCITY = {max(v_c, v_a) * kv * 1.001:.6f}")
    w(f"DEFAULT_ANGULAR_VELOCITY = {min(v_c, v_a):.6f}")
    if p.get("arc_blend") is not None:
        enable, depth = p["arc_blend"]
        w(f"ARC_BLEND_ENABLE = {enable}")
        w(f"ARC_BLEND_OPTIMIZATION_DEPTH = {depth}")
    w("NO_FORCE_HOMING = 0")
    w("")
    w("[KINS]")
    w(f"KINEMATICS = trivkins coordinates={''.join(letters)}")
    w("JOINTS = 5")
    w("")
    for i, (letter, (kind, v, a, lo, hi)) in enumerate(zip(letters, joints)):
        w(f"[AXIS_{letter}]")
        w(f"MAX_VELOCITY = {v * kv:.6f}")
        w(f"MAX_ACCELERATION = {a * ka:.6f}")
        w(f"MIN_LIMIT = {lo:.6f}")
        w(f"MAX_LIMIT = {hi:.6f}")
        w("")
        w(f"[JOINT_{i}]")
        w(f"# {JOINT_NAMES[i]}")
        w(f"TYPE = {kind}")
        w(f"MAX_VELOCITY = {v:.6f}")
        w(f"MAX_ACCELERATION = {a:.6f}")
        w(f"MIN_LIMIT = {lo:.6f}")
        w(f"MAX_LIMIT = {hi:.6f}")
        w("FERROR = 1e9")
        w("MIN_FERROR = 1e9")
        w(f"HOME = {home[i]:.6f}")
        w(f"HOME_OFFSET = {home[i]:.6f}")
        w("HOME_SEARCH_VEL = 0")
        w("HOME_LATCH_VEL = 0")
        w("HOME_SEQUENCE = 0")
        w("")
    return "\n".join(out)


HAL = """\
# HAL of the simulated TriMule: motion, and drives that follow their commands exactly.
loadrt [KINS]KINEMATICS
loadrt [EMCMOT]EMCMOT servo_period_nsec=[EMCMOT]SERVO_PERIOD num_joints=[KINS]JOINTS
addf motion-command-handler servo-thread
addf motion-controller servo-thread

# Playback: streamer.0 replays planned joint samples, one per servo period, in place of
# motion's commands while the signal `playback` is true (halstreamer fills its FIFO).
loadrt streamer depth=[TRIMULE]STREAM_DEPTH cfg=fffff
addf streamer.0 servo-thread
loadrt mux2 names=j0-mux,j1-mux,j2-mux,j3-mux,j4-mux
loadrt sum2 names=j0-motor,j1-motor,j2-motor,j3-motor,j4-motor
net playback => streamer.0.enable
# A new signal takes the value of its first pin (streamer.0.enable starts true): start false.
sets playback 0
""" + "".join(
    f"""
# joint {i}: jN-cmd is the joint command in joint units, whichever source; jN-drive the
# same in motor units (joint plus motion's homing offset), which a drive is given.
addf j{i}-mux servo-thread
addf j{i}-motor servo-thread
net playback => j{i}-mux.sel
net j{i}-pos-cmd joint.{i}.pos-cmd => j{i}-mux.in0
net j{i}-stream streamer.0.pin.{i} => j{i}-mux.in1
net j{i}-cmd j{i}-mux.out => j{i}-motor.in0
net j{i}-motor-offset joint.{i}.motor-offset => j{i}-motor.in1
net j{i}-drive j{i}-motor.out => joint.{i}.motor-pos-fb
"""
    for i in range(5)
) + """
net estop-loop iocontrol.0.user-enable-out => iocontrol.0.emc-enable-in
net tool-prep-loop iocontrol.0.tool-prepare => iocontrol.0.tool-prepared
net tool-change-loop iocontrol.0.tool-change => iocontrol.0.tool-changed
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--home", required=True, help="q1,q2,q3 mm, theta4,theta5 rad")
    ap.add_argument("--accel-factor", type=float, default=1.0)
    ap.add_argument("--vel-factor", type=float, default=1.0)
    ap.add_argument("--letters", default="UVWCA")
    ap.add_argument("--servo-ns", type=int, default=1_000_000)
    ap.add_argument("--arc-blend", default=None, help="ENABLE,DEPTH")
    ap.add_argument("--stream-depth", type=int, default=32768)
    a = ap.parse_args()
    home = [float(x) for x in a.home.split(",")]
    if len(home) != 5:
        sys.exit("--home needs five values")
    home = home[:3] + [math.degrees(home[3]), math.degrees(home[4])]
    p = {
        "letters": list(a.letters),
        "leg_speed": 250.0,
        "leg_accel": 2000.0,
        "c_speed": 1.5,
        "c_accel": 9.5,
        "a_speed": 1.3,
        "a_accel": 7.8,
        "leg_min": 580.0,
        "leg_max": 1310.0,
        "c_min": -3600.0,
        "c_max": 3600.0,
        "a_min": -180.0,
        "a_max": 180.0,
        "home": home,
        "accel_factor": a.accel_factor,
        "vel_factor": a.vel_factor,
        "servo_ns": a.servo_ns,
        "arc_blend": [int(x) for x in a.arc_blend.split(",")] if a.arc_blend else None,
    }
    os.makedirs(a.dir, exist_ok=True)
    with open(os.path.join(a.dir, "trimule.ini"), "w") as f:
        f.write(ini_text(p))
        f.write(f"\n[TRIMULE]\nSTREAM_DEPTH = {a.stream_depth}\n")
    with open(os.path.join(a.dir, "trimule.hal"), "w") as f:
        f.write(HAL)
    with open(os.path.join(a.dir, "trimule.tbl"), "w") as f:
        f.write("T1 P1 D0 Z0 ;\n")


if __name__ == "__main__":
    main()
