"""Independent check of trimule's feed schedule with the toppra package (Pham and Pham).

Reads a corrected path on trimule's grid (s, q1..q5, from the `schedule_grid` example: the
paper's arc by default, or `hard:K`, stretch K of the generated 2000-GOTO program), gives toppra the same path as a cubic spline of the joints over s, with the arc
length s itself as a sixth coordinate so that the feed F and path acceleration A become its
velocity and acceleration limits, and the same joint limits. Prints both traversal times and
both compute times.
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


def main() -> int:
    which = sys.argv[1] if len(sys.argv) > 1 else "paper"
    grid_csv = Path(f"/tmp/trimule-schedule-grid-{which.replace(':', '-')}.csv")
    ours = json.loads(
        subprocess.run(
            ["cargo", "run", "--quiet", "--release", "-p", "trimule", "--example", "schedule_grid", "--", str(grid_csv), which],
            cwd=ROOT, check=True, capture_output=True, text=True,
        ).stdout
    )
    with grid_csv.open() as f:
        rows = [[float(v) for v in row] for row in list(csv.reader(f))[1:]]
    data = np.array(rows)
    s, q = data[:, 0], data[:, 1:]
    # The sixth coordinate is s itself: |ds/dt| <= F, |d2s/dt2| <= A.
    qs = np.column_stack([q, s])
    frac = ours["limit_fraction"]
    vmax = np.array([v * frac for v in ours["speed"]] + [ours["feed"]])
    amax = np.array([a * frac for a in ours["accel"]] + [ours["path_accel"]])

    def solve():
        path = ta.SplineInterpolator(s, qs)
        velocity = constraint.JointVelocityConstraint(np.column_stack([-vmax, vmax]))
        accel = constraint.JointAccelerationConstraint(np.column_stack([-amax, amax]))
        instance = algo.TOPPRA([velocity, accel], path, gridpoints=s, parametrizer="ParametrizeConstAccel")
        return instance.compute_trajectory(0, 0), instance

    best, trajectory = float("inf"), None
    for _ in range(3):
        start = time.perf_counter()
        trajectory, instance = solve()
        best = min(best, time.perf_counter() - start)
    theirs = trajectory.duration
    # Where toppra's schedule comes to rest inside the path (a grid point at under 1 um/s away
    # from the ends): the stops at dynamic singularities that trimule's schedule does not make.
    sd = instance.compute_parameterization(0, 0)[1]
    inside = sd[len(sd) // 20 : -(len(sd) // 20) or None]
    rests = int(np.sum(inside < 1e-3))
    over, worst = over_limits(trajectory, np.array(ours["speed"]), np.array(ours["accel"]))
    # toppra's schedule made to pass the same check by the least uniform slow-down
    # (speeds scale by 1/k, accelerations by 1/k^2): what it would take to run it as it is.
    slow = max(1.0, worst["speed"], np.sqrt(worst["accel"]))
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
    }, indent=2))
    ok = abs(ours["duration_s"] / theirs - 1.0) <= 0.01 and best / ours["compute_s"] >= 10.0
    return 0 if ok else 1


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
