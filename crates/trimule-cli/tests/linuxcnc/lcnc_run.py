#!/usr/bin/python3
"""Run one joint program in LinuxCNC 2.9's headless simulation.

  lcnc_run.py CONFIG_DIR OUT_DIR --program FILE.ngc [--trajectory T.csv] [--stop pause|hold|abort|off
              --stop-after N] [--timeout S]
  lcnc_run.py CONFIG_DIR OUT_DIR --poses POSES.txt [--feed MM_PER_MIN] [--timeout S]

CONFIG_DIR holds trimule.ini and the files it names (as `trimule linuxcnc-config` writes
them). OUT_DIR is emptied and receives a copy of the configuration with this harness's
display program and sampler, LinuxCNC's log, samples.txt (one line per servo period: sample
number, the five drive commands, the program line), joints.csv (the commanded joints from
the sample before the first move to the one after the last, as `trimule fk` reads them) and
result.json, which is also printed:
the error channel's messages, the run time measured on the samples and, with --trajectory,
the comparison with the planned samples. With --stop (the default route's program, whose M100
plays CONFIG_DIR/trimule.stream), the display program pauses or aborts it N samples into the
playback and sees it to its end (display.py). With --poses (one "x y z a c" line each, world
coordinates), the configuration's own kinematics (its [KINS] KINEMATICS) moves to each pose in
turn and poses.json receives LinuxCNC's commanded world position and joints there.

Every run ends every process it started, even on a timeout or a crash: they all carry a
token in their environment, and whatever still has it at the end is killed by its pid.
Runs are serialised by a lock; a LinuxCNC that this harness did not start is left alone
(the run fails instead). Nothing here uses the network.

Exit status: 0 the job ran (result.json says whether LinuxCNC reported errors), 1 it could
not run or was cut off, 77 LinuxCNC is not installed (the reason is printed).
"""

import argparse
import configparser
import csv
import fcntl
import glob
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time
import uuid

HERE = os.path.dirname(os.path.abspath(__file__))
LOCK = "/tmp/trimule-linuxcnc.lock"
# How long a run waits for the harness runs before it, at most, s.
LOCK_WAIT_S = 3600.0
LINUXCNC_LOCK = "/tmp/linuxcnc.lock"
LINUXCNC_PROCESSES = {"rtapi_app", "milltask", "linuxcncsvr", "halui"}
NOBODY = 65534
SKIP = 77


def skip_reason():
    """Why LinuxCNC cannot run here, or None."""
    for tool in ("linuxcnc", "halcmd", "halsampler", "halstreamer"):
        if shutil.which(tool) is None:
            return f"`{tool}` is not on PATH (install the Debian package linuxcnc-uspace)"
    probe = subprocess.run(
        ["/usr/bin/python3", "-c", "import linuxcnc, hal"], capture_output=True, text=True
    )
    if probe.returncode != 0:
        return "Debian's /usr/bin/python3 cannot import the `linuxcnc` module"
    return None


# -- processes ------------------------------------------------------------------------------
def live_processes():
    """{pid: (name, environment)} of every process here that is not a zombie.

    A zombie has ended: in a container whose first process does not reap orphans, the
    processes of an earlier run stay listed as zombies and must not count as running.
    """
    live = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit() or int(entry) == os.getpid():
            continue
        try:
            with open(f"/proc/{entry}/stat", "rb") as f:
                state = f.read().rsplit(b")", 1)[1].split()[0]
            with open(f"/proc/{entry}/comm") as f:
                name = f.read().strip()
            try:
                with open(f"/proc/{entry}/environ", "rb") as f:
                    env = f.read().split(b"\0")
            except OSError:
                env = []
        except OSError:
            continue
        if state not in (b"Z", b"X"):
            live[int(entry)] = (name, env)
    return live


def processes_with_token(token):
    """Pids of live processes whose environment carries TRIMULE_LCNC_TOKEN=token."""
    needle = f"TRIMULE_LCNC_TOKEN={token}".encode()
    return [pid for pid, (_, env) in live_processes().items() if needle in env]


def process_names():
    """{pid: name} of the live processes."""
    return {pid: name for pid, (name, _) in live_processes().items()}


def end_processes(token, grace_s=5.0):
    """SIGTERM, then SIGKILL, every process of this run; returns what had to be ended."""
    ended = []
    for sig, wait_s in ((signal.SIGTERM, grace_s), (signal.SIGKILL, 2.0)):
        pids = processes_with_token(token)
        if not pids:
            break
        names = process_names()
        for pid in pids:
            try:
                os.kill(pid, sig)
                ended.append({"pid": pid, "name": names.get(pid, "?"), "signal": sig.name})
            except ProcessLookupError:
                pass
        deadline = time.time() + wait_s
        while time.time() < deadline and processes_with_token(token):
            time.sleep(0.1)
    return ended


def foreign_linuxcnc():
    """Names and pids of LinuxCNC processes running here that this harness did not start."""
    return sorted((n, p) for p, n in process_names().items() if n in LINUXCNC_PROCESSES)


# -- configuration ----------------------------------------------------------------------------
def prepare_config(config_dir, run_dir):
    """Copy the configuration into run_dir with the harness's display program and sampler."""
    dest = os.path.join(run_dir, "config")
    shutil.copytree(config_dir, dest)
    ini_path = os.path.join(dest, "trimule.ini")
    if not os.path.exists(ini_path):
        raise SystemExit(f"{config_dir}: no trimule.ini")
    lines = open(ini_path).read().splitlines()
    out, section, last_halfile = [], None, None
    for line in lines:
        stripped = line.strip()
        if stripped.startswith("[") and stripped.endswith("]"):
            section = stripped[1:-1]
        key = stripped.split("=", 1)[0].strip() if "=" in stripped else None
        if section == "DISPLAY" and key == "DISPLAY":
            line = f"DISPLAY = {os.path.join(HERE, 'display.py')}"
        out.append(line)
        if section == "HAL" and key == "HALFILE":
            last_halfile = len(out)
    if last_halfile is None:
        raise SystemExit(f"{ini_path}: no [HAL] HALFILE")
    out.insert(last_halfile, f"HALFILE = {os.path.join(HERE, 'sampler.hal')}")
    with open(ini_path, "w") as f:
        f.write("\n".join(out) + "\n")
    parser = configparser.ConfigParser(strict=False, interpolation=None)
    parser.optionxform = str
    parser.read_string("\n".join(l for l in out if not l.lstrip().startswith("#")))
    return ini_path, parser


# -- samples ----------------------------------------------------------------------------------
def read_samples(path):
    """(sample numbers, rows of five joint values, program lines); raises on a gap."""
    numbers, rows, lines = [], [], []
    with open(path) as f:
        texts = f.read().split("\n")
    # halsampler is stopped by a signal after sampling was switched off: a last line cut
    # short is one of the idle samples after the end and is dropped.
    if texts and len(texts[-1].split()) != 7:
        texts.pop()
    for n, text in enumerate(texts, start=1):
        fields = text.split()
        if not fields:
            continue
        if fields[0] == "overrun":
            raise ValueError(f"{path}: the sampler FIFO overran")
        if len(fields) != 7:
            raise ValueError(f"{path}:{n}: {len(fields)} fields, expected 7")
        numbers.append(int(fields[0]))
        rows.append([float(x) for x in fields[1:6]])
        lines.append(int(fields[6]))
    for a, b in zip(numbers, numbers[1:]):
        if b != a + 1:
            raise ValueError(f"{path}: samples {a} and {b} are not consecutive")
    return numbers, rows, lines


def motion_span(rows, eps=1e-9):
    """Index of the first sample that differs from the first one, and of the last change."""
    first = next((i for i, r in enumerate(rows) if any(abs(a - b) > eps for a, b in zip(r, rows[0]))), None)
    if first is None:
        return None, None
    last = max(i for i in range(1, len(rows)) if any(abs(a - b) > eps for a, b in zip(rows[i], rows[i - 1])))
    return first, last


def read_trajectory(path):
    """Planned samples: times (s) and joints in the program's units (mm, degrees)."""
    times, rows = [], []
    with open(path) as f:
        reader = csv.reader(f)
        header = next(reader)
        if len(header) != 6 or header[0] != "t":
            raise SystemExit(f"{path}: unexpected header {header} (t and five joints)")
        for rec in reader:
            # Three linear joints (mm), then two rotary ones (rad), in the machine's order.
            t, l1, l2, l3, r1, r2 = (float(x) for x in rec[:6])
            times.append(t)
            rows.append([l1, l2, l3, math.degrees(r1), math.degrees(r2)])
    return times, rows


def compare(rows, period, first, times, planned, lag=0.0):
    """Largest joint difference at the planned sample times, LinuxCNC's first move aligned
    with the trajectory's first sample and then read `lag` seconds later; LinuxCNC held at its
    first sample before its start and at its last past its end."""
    t0 = times[0]
    # The sample before the first move is where LinuxCNC stood at the trajectory's start.
    start = max(first - 1, 0)
    worst = [0.0] * 5
    at = [None] * 5
    for t, q in zip(times, planned):
        x = (t - t0 + lag) / period
        i = start + int(math.floor(x))
        f = x - math.floor(x)
        if i < 0:
            lc = rows[0]
        elif i + 1 < len(rows):
            lc = [a + f * (b - a) for a, b in zip(rows[i], rows[i + 1])]
        else:
            lc = rows[-1]
        for j in range(5):
            d = abs(lc[j] - q[j])
            if d > worst[j]:
                worst[j], at[j] = d, round(t, 6)
    return worst, at


def best_lag(rows, period, first, times, planned, span=0.01):
    """The constant delay of LinuxCNC behind the trajectory, within +-span seconds, that makes
    the largest joint difference at the same time least (mm and degrees alike): a search in
    steps of 0.5 ms, then of 0.02 ms around the best."""
    def cost(lag):
        return max(compare(rows, period, first, times, planned, lag)[0])
    steps = [k * 0.0005 for k in range(-int(span / 0.0005), int(span / 0.0005) + 1)]
    coarse = min(steps, key=cost)
    return min((coarse + k * 0.00002 for k in range(-25, 26)), key=cost)


def path_deviation(rows, period, first, last, times, planned, window_s=0.5):
    """Largest difference of each joint between a LinuxCNC sample and the nearest point of
    the planned joint path (the polyline through the planned samples), searched within
    window_s of the aligned time: how far LinuxCNC leaves the path, whatever its timing.
    mm and degrees count alike in `nearest` (the tolerances are 0.01 of each)."""
    t0 = times[0]
    dt = times[1] - times[0] if len(times) > 1 else period
    w = max(1, int(round(window_s / dt)))
    worst = [0.0] * 5
    for i in range(max(first - 1, 0), min(last + 2, len(rows))):
        x = rows[i]
        k = int(round(((i - first + 1) * period) / dt))
        best, best_d = None, None
        for s in range(max(k - w, 0), min(k + w, len(planned) - 1)):
            a, b = planned[s], planned[s + 1]
            ab = [b[j] - a[j] for j in range(5)]
            den = sum(v * v for v in ab)
            f = 0.0 if den == 0.0 else max(0.0, min(1.0, sum((x[j] - a[j]) * ab[j] for j in range(5)) / den))
            d = [x[j] - (a[j] + f * ab[j]) for j in range(5)]
            n = sum(v * v for v in d)
            if best_d is None or n < best_d:
                best, best_d = d, n
        if best is not None:
            for j in range(5):
                worst[j] = max(worst[j], abs(best[j]))
    return worst


def peaks(rows, period, first, last):
    """Largest commanded speed and acceleration of each joint (finite differences)."""
    seg = rows[max(first - 1, 0) : last + 2]
    v = [[(b[j] - a[j]) / period for j in range(5)] for a, b in zip(seg, seg[1:])]
    acc = [[(b[j] - a[j]) / period for j in range(5)] for a, b in zip(v, v[1:])]
    vmax = [max((abs(r[j]) for r in v), default=0.0) for j in range(5)]
    amax = [max((abs(r[j]) for r in acc), default=0.0) for j in range(5)]
    return vmax, amax


def write_joints(path, rows, names):
    """The commanded joints as `trimule fk` reads them (the machine's joint names `names`; mm,
    rad), one row per servo period from the sample before the first move to the one after the
    last."""
    with open(path, "w") as f:
        f.write(names + "\n")
        for r in rows:
            f.write(f"{r[0]!r},{r[1]!r},{r[2]!r},{math.radians(r[3])!r},{math.radians(r[4])!r}\n")


# -- the run ----------------------------------------------------------------------------------
def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("config_dir")
    ap.add_argument("out_dir")
    what = ap.add_mutually_exclusive_group(required=True)
    what.add_argument("--program")
    what.add_argument("--poses")
    ap.add_argument("--feed", type=float, default=3000.0, help="mm/min of the moves to --poses")
    ap.add_argument("--names", default="q1,q2,q3,theta4,theta5",
                    help="the header of joints.csv: the machine's joint names, as `trimule fk` reads them")
    ap.add_argument("--trajectory")
    ap.add_argument("--stop", choices=("pause", "hold", "abort", "off"),
                    help="stop the playback of --program (hold: the signal feed-hold; off: Machine Off)")
    ap.add_argument("--stop-after", type=int, default=0, help="samples into the playback")
    ap.add_argument("--timeout", type=float, default=600.0, help="wall-clock seconds for the whole run")
    a = ap.parse_args()

    reason = skip_reason()
    if reason:
        print(f"skip: {reason}")
        return SKIP

    out = os.path.abspath(a.out_dir)
    if os.path.isdir(out):
        shutil.rmtree(out)
    os.makedirs(out)
    waiting = time.time()
    lock = open(LOCK, "a")
    while True:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
            break
        except BlockingIOError:
            # Other harness runs (other checkouts' tests) go first, each within its own
            # timeout: the wait is not this run's time.
            if time.time() - waiting > LOCK_WAIT_S:
                print("error: timed out waiting for another harness run to finish", file=sys.stderr)
                return 1
            time.sleep(0.5)
    started = time.time()
    foreign = foreign_linuxcnc()
    while foreign:
        # Another LinuxCNC (not started by this harness) is running: wait for it, never end it.
        if time.time() - started > a.timeout / 2:
            print(f"error: another LinuxCNC is running here ({foreign}); not touching it", file=sys.stderr)
            return 1
        time.sleep(2.0)
        foreign = foreign_linuxcnc()
    if os.path.exists(LINUXCNC_LOCK):
        os.remove(LINUXCNC_LOCK)  # stale: no LinuxCNC process is left

    ini_path, ini = prepare_config(os.path.abspath(a.config_dir), out)
    period = int(ini["EMCMOT"]["SERVO_PERIOD"]) * 1e-9
    token = uuid.uuid4().hex
    deadline = started + a.timeout
    mode = "program" if a.program else "poses"
    job = {"mode": mode, "out": out, "deadline": started + max(a.timeout - 30.0, 0.8 * a.timeout)}
    if a.program:
        job["program"] = os.path.abspath(a.program)
        if a.stop:
            with open(os.path.join(a.config_dir, "trimule.stream")) as f:
                samples = sum(1 for _ in f)
            job["stop"] = {"kind": a.stop, "after_samples": a.stop_after, "stream_samples": samples}
    else:
        job["poses"], job["feed"] = os.path.abspath(a.poses), a.feed
    with open(os.path.join(out, "job.json"), "w") as f:
        json.dump(job, f)

    env = dict(os.environ)
    env.pop("DISPLAY", None)  # no X server: keeps `linuxcnc` from asking questions in a window
    env["TRIMULE_LCNC_TOKEN"] = token
    env["TRIMULE_LCNC_JOB"] = os.path.join(out, "job.json")
    if os.geteuid() == 0:
        # rtapi_app refuses to run as root without an unprivileged uid to fall back to, and
        # that uid must be able to create its socket (RTAPI_FIFO_PATH names the socket file).
        fifo_dir = os.path.join(out, "rtapi")
        os.makedirs(fifo_dir)
        os.chown(fifo_dir, NOBODY, NOBODY)
        env["RTAPI_UID"] = str(NOBODY)
        env["RTAPI_FIFO_PATH"] = os.path.join(fifo_dir, "fifo")
    before = set(glob.glob("/tmp/linuxcnc.debug.*") + glob.glob("/tmp/linuxcnc.print.*"))

    result = {"config": os.path.abspath(a.config_dir), "servo_period_s": period}
    log = open(os.path.join(out, "linuxcnc.log"), "w")
    proc = subprocess.Popen(
        ["linuxcnc", "-r", ini_path],
        stdin=subprocess.DEVNULL,
        stdout=log,
        stderr=subprocess.STDOUT,
        env=env,
        cwd=out,
        start_new_session=True,
    )
    try:
        proc.wait(timeout=max(deadline - time.time(), 1.0))
        result["linuxcnc_exit"] = proc.returncode
    except subprocess.TimeoutExpired:
        result["timeout"] = True
        try:
            os.killpg(proc.pid, signal.SIGTERM)  # `linuxcnc` traps it and cleans up
            proc.wait(timeout=30)
        except (subprocess.TimeoutExpired, ProcessLookupError):
            pass
    finally:
        ended = end_processes(token)
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        log.close()
        if ended:
            result["ended_leftover_processes"] = ended
            # A killed rtapi_app leaves HAL's shared memory behind: clear it for the next run.
            # (Output to a file: a master rtapi_app started by it would hold a pipe open.)
            with open(os.path.join(out, "halrun-U.log"), "w") as ulog:
                unload = subprocess.Popen(["halrun", "-U"], env=env, stdin=subprocess.DEVNULL,
                                          stdout=ulog, stderr=subprocess.STDOUT, start_new_session=True)
                try:
                    unload.wait(timeout=60)
                except subprocess.TimeoutExpired:
                    pass
            end_processes(token)
        if os.path.exists(LINUXCNC_LOCK) and not foreign_linuxcnc():
            os.remove(LINUXCNC_LOCK)
        for path in set(glob.glob("/tmp/linuxcnc.debug.*") + glob.glob("/tmp/linuxcnc.print.*")) - before:
            shutil.move(path, os.path.join(out, os.path.basename(path)))
        fcntl.flock(lock, fcntl.LOCK_UN)

    result["wall_total_s"] = round(time.time() - started, 3)
    job_result = os.path.join(out, "result.json")
    if os.path.exists(job_result):
        with open(job_result) as f:
            result.update(json.load(f))
    else:
        result["ok"] = False
        result.setdefault("failure", "the display program wrote no result (see linuxcnc.log)")

    samples = os.path.join(out, "samples.txt")
    if os.path.exists(samples) and os.path.getsize(samples) > 0:
        try:
            numbers, rows, lines = read_samples(samples)
        except ValueError as exc:
            result["ok"] = False
            result["failure"] = str(exc)
            rows = []
        if rows:
            first, last = motion_span(rows)
            result["samples"] = len(rows)
            if first is not None:
                result["run_time_s"] = round((last - first + 1) * period, 6)
                vmax, amax = peaks(rows, period, first, last)
                write_joints(os.path.join(out, "joints.csv"), rows[max(first - 1, 0) : last + 2], a.names)
                result["peak_speed"] = vmax
                result["peak_accel"] = amax
                # At rest at the end: how many samples after the last change, and where.
                result["still_samples_at_end"] = len(rows) - 1 - last
                result["final_joints"] = rows[-1]
                if a.trajectory:
                    times, planned = read_trajectory(a.trajectory)
                    result["planned_time_s"] = round(times[-1] - times[0], 6)
                    result["time_ratio"] = round(result["run_time_s"] / result["planned_time_s"], 5)
                    worst, at = compare(rows, period, first, times, planned)
                    result["largest_joint_difference"] = worst
                    result["largest_joint_difference_at_s"] = at
                    lag = best_lag(rows, period, first, times, planned)
                    result["lag_s"] = round(lag, 6)
                    result["largest_joint_difference_after_lag"] = compare(rows, period, first, times, planned, lag)[0]
                    result["largest_path_deviation"] = path_deviation(rows, period, first, last, times, planned)
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(result, f, indent=1)
    print(json.dumps({k: v for k, v in result.items() if k not in ("messages", "steps")}, indent=1))
    return 0 if not result.get("timeout") and "failure" not in result else 1


if __name__ == "__main__":
    sys.exit(main())
