#!/usr/bin/python3
"""Headless DISPLAY program for LinuxCNC 2.9: runs one job, writes result.json, exits.

`linuxcnc` starts this (its [DISPLAY] DISPLAY) once HAL and the task are loaded and shuts
everything down when it exits. The job is a JSON file named by $TRIMULE_LCNC_JOB:

  {"mode": "program", "program": PATH, "out": DIR, "deadline": UNIX_TIME}
  {"mode": "poses", "poses": PATH, "feed": MM_PER_MIN, "out": DIR, "deadline": UNIX_TIME}

program:  estop reset, machine on, home all joints, open and run PATH to its end. With
          "stop": {"kind": K, "after_samples": N, "stream_samples": M}, once the default
          route's playback (M samples in streamer.0's FIFO) is N samples in: K "pause": Pause,
          then Resume once the joints rest (the program then ends with its ABORT message);
          "hold": the HAL signal `feed-hold` true, then false once they rest (the program ends
          the same); "abort": Abort, and "off": Machine Off then On, then once they rest Run
          again (which hands the drives back and ends, saying so). The expected messages go
          into result.json's "stop_messages", the HAL signals `playback` and `playing` at the
          end into "signals_at_end".
poses:    the same up to homing, then in MDI one G1 to each line of PATH (the axis words of a
          pose in world coordinates, "X10 Y5 Z20 A-3.5 C40") at the feed; once it stands
          there, LinuxCNC's commanded world position (X Y Z A B C) and joints go, at full
          precision, into DIR/poses.json.
For a program, halsampler records every servo period's drive commands into DIR/samples.txt, and
every message of LinuxCNC's error channel goes into result.json.

Run by Debian's /usr/bin/python3: the `linuxcnc` module is built for it.
"""

import json
import os
import signal
import subprocess
import sys
import time

import linuxcnc

ERROR_KINDS = {linuxcnc.NML_ERROR: "error", linuxcnc.OPERATOR_ERROR: "operator error"}
TEXT_KINDS = {
    linuxcnc.NML_TEXT: "text",
    linuxcnc.OPERATOR_TEXT: "operator text",
    linuxcnc.NML_DISPLAY: "display",
    linuxcnc.OPERATOR_DISPLAY: "operator display",
}
POLL_S = 0.005


class Failed(Exception):
    """A step of the job did not happen; the message says which."""


class Job:
    def __init__(self, spec):
        self.spec = spec
        self.out = spec["out"]
        self.deadline = float(spec["deadline"])
        self.result = {"mode": spec["mode"], "errors": [], "messages": [], "steps": []}
        self.stat = None
        self.command = None
        self.channel = None
        self.children = []

    # -- LinuxCNC plumbing -------------------------------------------------------------
    def connect(self):
        # The task starts in the background while this program is launched: retry.
        while True:
            try:
                self.stat = linuxcnc.stat()
                self.stat.poll()
                self.command = linuxcnc.command()
                self.channel = linuxcnc.error_channel()
                return
            except linuxcnc.error:
                self.check_deadline("connecting to the task")
                time.sleep(0.1)

    def drain(self):
        while True:
            msg = self.channel.poll()
            if not msg:
                return
            kind, text = msg
            entry = {"t": round(time.time(), 3), "kind": ERROR_KINDS.get(kind, TEXT_KINDS.get(kind, str(kind))), "text": text}
            (self.result["errors"] if kind in ERROR_KINDS else self.result["messages"]).append(entry)

    def check_deadline(self, what):
        if time.time() > self.deadline:
            raise Failed(f"timed out {what}")

    def wait(self, what, predicate, poll_s=POLL_S):
        while True:
            self.stat.poll()
            self.drain()
            if predicate(self.stat):
                return
            if self.result["errors"]:
                raise Failed(f"error while {what}: {self.result['errors'][-1]['text']}")
            self.check_deadline(what)
            time.sleep(poll_s)

    def step(self, name):
        self.result["steps"].append({"t": round(time.time(), 3), "step": name})

    def halcmd(self, *args):
        run = subprocess.run(["halcmd", *args], capture_output=True, text=True, timeout=20)
        if run.returncode != 0:
            raise Failed(f"halcmd {' '.join(args)}: {run.stderr.strip() or run.stdout.strip()}")
        return run.stdout.strip()

    def start(self, argv, **kw):
        proc = subprocess.Popen(argv, **kw)
        self.children.append(proc)
        return proc

    # -- the job -------------------------------------------------------------------------
    def machine_ready(self):
        self.connect()
        self.step("connected")
        self.command.state(linuxcnc.STATE_ESTOP_RESET)
        self.wait("resetting estop", lambda s: s.task_state == linuxcnc.STATE_ESTOP_RESET)
        self.command.state(linuxcnc.STATE_ON)
        self.wait("switching the machine on", lambda s: s.task_state == linuxcnc.STATE_ON)
        self.command.mode(linuxcnc.MODE_MANUAL)
        self.command.wait_complete()
        self.command.home(-1)
        joints = self.stat.joints
        self.wait("homing", lambda s: all(s.homed[i] for i in range(joints)))
        self.step("homed")
        self.result["home"] = list(self.stat.joint_actual_position[:joints])
        with open(os.path.join(self.out, "hal-after-homing.txt"), "w") as f:
            f.write(self.halcmd("show", "sig"))

    def start_sampling(self):
        path = os.path.join(self.out, "samples.txt")
        self.sampler = self.start(["halsampler", "-t", path], stderr=subprocess.PIPE)
        time.sleep(0.2)  # let it attach to the FIFO before the first sample
        if self.sampler.poll() is not None:
            raise Failed(f"halsampler exited: {self.sampler.stderr.read().decode().strip()}")
        self.halcmd("sets", "sampling", "1")
        self.step("sampling")

    def stop_sampling(self):
        self.halcmd("sets", "sampling", "0")
        time.sleep(0.2)  # the FIFO drains to the file
        self.sampler.send_signal(signal.SIGINT)
        try:
            self.sampler.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.sampler.kill()
            self.sampler.wait()
        self.result["sampler_overruns"] = int(float(self.halcmd("getp", "sampler.0.overruns")))
        self.step("sampled")

    def run_program(self):
        self.command.mode(linuxcnc.MODE_AUTO)
        self.command.wait_complete()
        self.command.program_open(self.spec["program"])
        self.command.wait_complete()
        self.drain()
        if self.result["errors"]:
            raise Failed(f"opening the program: {self.result['errors'][-1]['text']}")
        self.start_sampling()
        t0 = time.time()
        self.command.auto(linuxcnc.AUTO_RUN, 0)
        self.wait("starting the program", lambda s: s.interp_state != linuxcnc.INTERP_IDLE)
        self.step("running")
        if "stop" in self.spec:
            self.stop_playback(self.spec["stop"])
        else:
            self.wait(
                "running the program",
                lambda s: s.interp_state == linuxcnc.INTERP_IDLE and s.queue == 0 and s.inpos,
            )
        self.result["wall_s"] = round(time.time() - t0, 3)
        self.step("program end")
        time.sleep(0.05)
        self.stop_sampling()

    def stop_playback(self, stop):
        """Pause or Abort the running program `after_samples` into its playback, and see it
        through to the program's end (module docstring)."""
        played = lambda: stop["stream_samples"] - int(self.halcmd("getp", "streamer.0.curr-depth"))
        self.wait("starting the playback", lambda s: self.halcmd("gets", "playing") == "TRUE")
        while played() < stop["after_samples"]:
            self.check_deadline("playing up to the stop")
            time.sleep(POLL_S)
        if stop["kind"] == "pause":
            self.command.auto(linuxcnc.AUTO_PAUSE)
        elif stop["kind"] == "off":
            self.command.state(linuxcnc.STATE_OFF)
        elif stop["kind"] == "hold":
            self.halcmd("sets", "feed-hold", "1")
        else:
            self.command.abort()
        self.result["stopped_after_samples"] = played()
        self.step(stop["kind"])
        self.wait("stopping the playback", lambda s: self.halcmd("gets", "playing") == "FALSE")
        rest = 0
        while rest < 3:
            self.check_deadline("the joints coming to rest")
            rest = rest + 1 if self.halcmd("gets", "playback-rest") == "TRUE" else 0
            time.sleep(0.02)
        self.step("at rest")
        time.sleep(0.5)
        if stop["kind"] == "pause":
            self.command.auto(linuxcnc.AUTO_RESUME)
        elif stop["kind"] == "hold":
            self.halcmd("sets", "feed-hold", "0")
        else:
            self.wait("aborting", lambda s: s.interp_state == linuxcnc.INTERP_IDLE)
            if stop["kind"] == "off":
                self.command.state(linuxcnc.STATE_ON)
                self.wait("switching the machine on", lambda s: s.task_state == linuxcnc.STATE_ON)
            self.command.mode(linuxcnc.MODE_AUTO)
            self.command.wait_complete()
            self.command.auto(linuxcnc.AUTO_RUN, 0)
        self.step("resumed" if stop["kind"] == "pause" else "run again")
        # The program ends with its ABORT message: expected, unlike any other error.
        expected = []
        while True:
            self.stat.poll()
            self.drain()
            expected += self.result["errors"]
            self.result["errors"] = []
            s = self.stat
            if expected and s.interp_state == linuxcnc.INTERP_IDLE and s.queue == 0 and s.inpos:
                break
            self.check_deadline("ending the stopped program")
            time.sleep(POLL_S)
        self.result["stop_messages"] = [e["text"] for e in expected]
        self.result["signals_at_end"] = {
            name: self.halcmd("gets", name) for name in ("playback", "playing")
        }

    def run_poses(self):
        self.command.mode(linuxcnc.MODE_MDI)
        self.command.wait_complete()
        self.command.mdi("G21 G90 G94 G40 G49")
        self.command.wait_complete()
        feed = float(self.spec["feed"])
        reached = []
        with open(self.spec["poses"]) as f:
            poses = [line.strip() for line in f if line.strip()]
        t0 = time.time()
        for k, words in enumerate(poses):
            target = {w[0].upper(): float(w[1:]) for w in words.split()}
            self.command.mdi(f"G1 {words} F{feed}")
            reached.append(self.settle(f"moving to pose {k}", target))
            self.drain()
            if self.result["errors"]:
                raise Failed(f"pose {k}: {self.result['errors'][-1]['text']}")
        self.result["wall_s"] = round(time.time() - t0, 3)
        with open(os.path.join(self.out, "poses.json"), "w") as f:
            json.dump(reached, f)
        self.step("poses reached")

    def settle(self, what, target):
        """The commanded world position and joints once the world position is at `target`
        (axis letter to value) and the joints have held still over three polls 5 ms apart:
        the move's end, not a moment before it started or while its last servo periods are
        still under way."""
        axes = {"X": 0, "Y": 1, "Z": 2, "A": 3, "B": 4, "C": 5}

        def arrived(s):
            return s.inpos and all(abs(s.position[axes[k]] - v) < 1e-9 for k, v in target.items())

        self.wait(what, arrived, poll_s=0.001)
        still, last = 0, None
        while still < 3:
            self.check_deadline(what)
            time.sleep(POLL_S)
            self.stat.poll()
            now = (tuple(self.stat.position[:6]), tuple(self.stat.joint_position[:5]))
            still = still + 1 if now == last else 0
            last = now
        return {"world": list(last[0]), "joints": list(last[1])}

    def run(self):
        try:
            self.machine_ready()
            if self.spec["mode"] == "program":
                self.run_program()
            elif self.spec["mode"] == "poses":
                self.run_poses()
            else:
                raise Failed(f"unknown mode {self.spec['mode']!r}")
            self.stat.poll()
            self.drain()
            self.result["ok"] = not self.result["errors"]
        except Failed as exc:
            self.result["ok"] = False
            self.result["failure"] = str(exc)
            if self.command is not None:
                self.command.abort()
        except Exception as exc:  # the result file must say what happened
            self.result["ok"] = False
            self.result["failure"] = f"{type(exc).__name__}: {exc}"
        finally:
            for proc in self.children:
                if proc.poll() is None:
                    proc.kill()
                    proc.wait()
            tmp = os.path.join(self.out, "result.json.tmp")
            with open(tmp, "w") as f:
                json.dump(self.result, f, indent=1)
            os.replace(tmp, os.path.join(self.out, "result.json"))


def main():
    with open(os.environ["TRIMULE_LCNC_JOB"]) as f:
        spec = json.load(f)
    Job(spec).run()
    return 0


if __name__ == "__main__":
    sys.exit(main())
