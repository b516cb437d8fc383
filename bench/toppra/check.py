"""Independent check of trimule's feed schedule with the toppra package (Pham and Pham).

Reads a corrected path on trimule's grid (s, q1..q5, from the `schedule_grid` example: the
paper's arc by default, or `hard:K`, stretch K of the generated 2000-GOTO program), gives toppra
the same path as a cubic spline of the joints over s, with the arc length s itself as a sixth
coordinate so that the feed F and path acceleration A become its velocity and acceleration
limits, and the same joint limits. Prints both traversal times and both compute times.

Every toppra trajectory is sampled at plan's 10 ms control period and checked as
`motion::check_joint_limits` checks ours (ours has no sample over a limit there by
construction). toppra holds the limits at its grid points only, so on trimule's grid it can be
over them between (`toppra_samples_over_a_limit_at_10ms`). The fair reference is toppra within
the limits at 10 ms, two ways, each solved again from scratch:

- `denser_grid`: trimule's grid with each segment cut into 1, 2, 4, 8 equal parts, on the
  path written at every cut by inverse kinematics (the spline through the 8-fold samples is
  within about 1e-6 mm of the path), with both of toppra's parametrizers
  (`ParametrizeConstAccel`, the constant path acceleration per segment that TOPP-RA assumes,
  and `ParametrizeSpline`); the finer its grid, the nearer toppra comes to the time optimum;
- `tightened`: trimule's grid, toppra's joint acceleration limits multiplied by the largest
  factor (bisection, 12 steps) that leaves no sample over a limit.

The check passes when ours is within 1 % of the fastest of these toppra trajectories that is
within the limits (`fair_reference`), either way. The compute times are those of the same grid (toppra's
best of 3, ours best of 10) and are reported, not checked: on a loaded machine they vary.
The figures without the check (`toppra_duration_s`, `duration_ratio`: toppra on trimule's grid,
the path a spline through the grid alone; and its uniform slow-down until within the limits)
are kept beside them.
"""

import csv
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import toppra as ta
import toppra.algorithm as algo
import toppra.constraint as constraint

ROOT = Path(__file__).resolve().parents[2]
# `trimule plan`'s default control period, s: the period its schedule is checked at.
PERIOD = 0.01
# The finest subdivision of trimule's grid tried, and the path's samples (one per cut).
FINEST = 8
PARAMETRIZERS = ("ParametrizeConstAccel", "ParametrizeSpline")


def main() -> int:
    which = sys.argv[1] if len(sys.argv) > 1 else "paper"
    grid_csv = Path(f"/tmp/trimule-schedule-grid-{which.replace(':', '-')}.csv")
    ours = json.loads(
        subprocess.run(
            ["cargo", "run", "--quiet", "--release", "-p", "trimule", "--example", "schedule_grid", "--",
             str(grid_csv), which, str(FINEST)],
            cwd=ROOT, check=True, capture_output=True, text=True,
        ).stdout
    )
    with grid_csv.open() as f:
        rows = [[float(v) for v in row] for row in list(csv.reader(f))[1:]]
    data = np.array(rows)
    # Rows 0, FINEST, 2 FINEST, ... are trimule's grid.
    s_all, q_all = data[:, 0], data[:, 1:]
    s, q = s_all[::FINEST], q_all[::FINEST]
    speed, accel = np.array(ours["speed"]), np.array(ours["accel"])
    frac = ours["limit_fraction"]
    vmax = np.append(speed * frac, ours["feed"])
    amax = np.append(accel * frac, ours["path_accel"])

    # toppra on trimule's grid, the path the spline through the grid alone.
    coarse_path = ta.SplineInterpolator(s, np.column_stack([q, s]))
    best, trajectory, instance = float("inf"), None, None
    for _ in range(3):
        start = time.perf_counter()
        trajectory, instance = solve(coarse_path, s, vmax, amax, PARAMETRIZERS[0])
        best = min(best, time.perf_counter() - start)
    theirs = trajectory.duration
    # Where toppra's schedule comes to rest inside the path (a grid point at under 1 um/s away
    # from the ends): the stops at dynamic singularities that trimule's schedule does not make.
    sd = instance.compute_parameterization(0, 0)[1]
    inside = sd[len(sd) // 20 : -(len(sd) // 20) or None]
    rests = int(np.sum(inside < 1e-3))
    over, worst = over_limits(trajectory, speed, accel)
    # toppra's schedule made to pass the same check by the least uniform slow-down
    # (speeds scale by 1/k, accelerations by 1/k^2): what it would take to run it as it is.
    slow = max(1.0, worst["speed"], np.sqrt(worst["accel"]))

    # The fair reference: toppra solved again until within the limits at 10 ms.
    path = ta.SplineInterpolator(s_all, np.column_stack([q_all, s_all]))
    denser = []
    cuts = 1
    while cuts <= FINEST:
        grid = s_all[:: FINEST // cuts]
        for parametrizer in PARAMETRIZERS:
            run, _ = solve(path, grid, vmax, amax, parametrizer)
            denser.append(variant(run, speed, accel, cuts=cuts, grid_points=len(grid), parametrizer=parametrizer))
        cuts *= 2
    tightened = [tighten(path, s, vmax, amax, speed, accel, parametrizer) for parametrizer in PARAMETRIZERS]
    within = [v for v in denser + tightened if v["samples_over_a_limit_at_10ms"] == 0]
    reference = min(within, key=lambda v: v["duration_s"]) if within else None
    ratio = ours["duration_s"] / reference["duration_s"] if reference else float("nan")

    print(json.dumps({
        "path": which,
        "grid_points": len(s),
        "trimule_duration_s": ours["duration_s"],
        "toppra_duration_s": theirs,
        "duration_ratio": ours["duration_s"] / theirs,
        "trimule_compute_s": ours["compute_s"],
        "toppra_compute_s": best,
        "speedup": best / ours["compute_s"],
        "toppra_rests_inside": rests,
        "toppra_lowest_feed_inside_mm_s": float(inside.min()),
        "toppra_samples_over_a_limit_at_10ms": over,
        "toppra_worst_use_of_a_limit_at_10ms": worst,
        "toppra_duration_within_limits_s": theirs * slow,
        "duration_ratio_within_limits": ours["duration_s"] / (theirs * slow),
        "denser_grid": denser,
        "tightened": tightened,
        "fair_reference": reference,
        "duration_ratio_fair": ratio,
    }, indent=2))
    return 0 if abs(ratio - 1.0) <= 0.01 else 1


def solve(path, gridpoints, vmax, amax, parametrizer):
    """toppra's time-optimal trajectory from rest to rest on `gridpoints`, and its instance."""
    velocity = constraint.JointVelocityConstraint(np.column_stack([-vmax, vmax]))
    accel = constraint.JointAccelerationConstraint(np.column_stack([-amax, amax]))
    instance = algo.TOPPRA([velocity, accel], path, gridpoints=gridpoints, parametrizer=parametrizer)
    return instance.compute_trajectory(0, 0), instance


def variant(trajectory, speed, accel, **what):
    """A toppra trajectory's duration and its check at the control period, with `what` it is."""
    over, worst = over_limits(trajectory, speed, accel)
    return {**what, "duration_s": trajectory.duration, "samples_over_a_limit_at_10ms": over,
            "worst_use_of_a_limit_at_10ms": worst}


def tighten(path, gridpoints, vmax, amax, speed, accel, parametrizer, steps=12):
    """toppra on `gridpoints` with its joint acceleration limits at the largest factor that
    leaves no sample over a limit at 10 ms (bisection; the factor halved from 1 until one
    passes, then `steps` bisections between it and the last that failed)."""
    def run(factor):
        tight = np.append(amax[:-1] * factor, amax[-1])
        trajectory, _ = solve(path, gridpoints, vmax, tight, parametrizer)
        return variant(trajectory, speed, accel, accel_factor=factor, grid_points=len(gridpoints),
                       parametrizer=parametrizer)

    first = run(1.0)
    if first["samples_over_a_limit_at_10ms"] == 0:
        return first
    failed, passed = 1.0, None
    factor = 0.5
    while passed is None and factor > 1e-3:
        v = run(factor)
        if v["samples_over_a_limit_at_10ms"] == 0:
            passed = v
        else:
            failed, factor = factor, factor / 2
    if passed is None:
        return first
    for _ in range(steps):
        mid = 0.5 * (failed + passed["accel_factor"])
        v = run(mid)
        if v["samples_over_a_limit_at_10ms"] == 0:
            passed = v
        else:
            failed = mid
    return passed


def over_limits(trajectory, speed, accel, period=PERIOD):
    """Samples of a toppra trajectory at `period` (plan's default control period) whose joint
    speed or acceleration, by trimule's finite differences (`motion::check_joint_limits`: at
    rest before the first sample and after the last), is over the robot's own limits, and the
    largest ratio of each to its limit."""
    ts = np.append(np.arange(0.0, trajectory.duration, period), trajectory.duration)
    q = trajectory(ts)[:, :5]
    q = np.vstack([q[:1], q, q[-1:]])
    v = np.diff(q, axis=0)[1:] / period
    a = (q[2:] - 2.0 * q[1:-1] + q[:-2]) / period**2
    v_use, a_use = np.abs(v) / speed, np.abs(a) / accel
    bad = (v_use > 1.0 + 1e-9).any(axis=1) | (a_use > 1.0 + 1e-9).any(axis=1)
    return int(bad.sum()), {"speed": float(v_use.max()), "accel": float(a_use.max())}


if __name__ == "__main__":
    sys.exit(main())
