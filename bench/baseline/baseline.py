"""A NumPy/SciPy baseline for trimule's inverse kinematics and B-spline fit, run side by side.

The same TriMule inverse kinematics (Eqs. 4-15, vectorised over the poses) and the same
global cubic interpolation (centripetal parameters, averaged knots: Eqs. 19-21, solved by
scipy.interpolate.make_interp_spline with those knots) on the same inputs, timed in the same
run as trimule's `baseline_timings` example; prints both, the ratios, and checks that the
results agree.

    bench/baseline/run.sh [POSES] [POINTS]
"""

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.interpolate import make_interp_spline

ROOT = Path(__file__).resolve().parents[2]
AX, AY, BX, BY, E, DV, DW = 135.0, 135.0, 320.0, 570.0, 345.0, 120.0, 350.0


def inverse(x, y, z, wx, wy, wz):
    """Eqs. 4-15 over arrays of poses (tool axis from spindle to tip, normalised here)."""
    w = np.stack([wx, wy, wz])
    w = w / np.linalg.norm(w, axis=0)
    r_c = np.stack([x, y, z])
    r_q = r_c - DW * w
    rq = np.linalg.norm(r_q, axis=0)
    n = r_q / rq
    cos_eps = np.sum(n * w, axis=0)
    n_perp = n - cos_eps * w
    sin_eps = np.linalg.norm(n_perp, axis=0)
    v = n_perp / sin_eps
    u = np.cross(v, w, axis=0)
    r_p = r_q - DV * v
    rp = np.linalg.norm(r_p, axis=0)
    q4 = rp - E
    l, m, nn = r_p / rp
    c2 = np.sqrt(m * m + nn * nn)
    s1, c1 = -m / c2, nn / c2
    theta1 = np.arctan2(-m, nn)
    theta2 = np.arctan2(l, c2)
    s24 = np.stack([np.zeros_like(c1), c1, s1])
    s34 = np.stack([l, m, nn])
    x34 = np.stack([c2, s1 * l, -c1 * l])
    theta4 = np.arctan2(np.sum(s24 * u, axis=0), np.sum(x34 * u, axis=0))
    theta5 = np.arctan2(np.sum(s34 * v, axis=0), np.sum(s34 * w, axis=0))
    a4 = q4 * s34
    q1 = np.linalg.norm(a4 - AY * s24 + np.array([[0.0], [BY], [0.0]]), axis=0)
    q2 = np.linalg.norm(a4 + AX * x34 - np.array([[BX], [0.0], [0.0]]), axis=0)
    q3 = np.linalg.norm(a4 - AX * x34 + np.array([[BX], [0.0], [0.0]]), axis=0)
    return q1, q2, q3, q4, theta1, theta2, theta4, theta5, np.arctan2(sin_eps, cos_eps), DW / rq


def fit(points, degree=3):
    """Centripetal parameters (Eq. 20), averaged knots (Eq. 19), interpolation (Eq. 21)."""
    chords = np.sqrt(np.linalg.norm(np.diff(points, axis=0), axis=1))
    params = np.concatenate([[0.0], np.cumsum(chords)]) / chords.sum()
    params[-1] = 1.0
    inner = np.convolve(params[1:-1], np.ones(degree) / degree, mode="valid")
    knots = np.concatenate([np.zeros(degree + 1), inner, np.ones(degree + 1)])
    return make_interp_spline(params, points, k=degree, t=knots)


def best(runs, f):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    count = int(sys.argv[1]) if len(sys.argv) > 1 else 200_000
    points = int(sys.argv[2]) if len(sys.argv) > 2 else 1_000_000
    rng = np.random.default_rng(7)
    # Poses over the task workspace, the tool 1 to 30 degrees off vertical.
    t = rng.random(count)
    x = 400 * np.sin(7 * t)
    y = -190 + 400 * np.cos(5 * t)
    z = 1400 + 200 * t
    tilt = np.radians(1 + 29 * rng.random(count))
    phi = 2 * np.pi * rng.random(count)
    wx, wy, wz = np.sin(tilt) * np.cos(phi), np.sin(tilt) * np.sin(phi), np.cos(tilt)
    s = np.linspace(0, 1, points)
    tips = np.stack([500 * s, 20 * np.sin(40 * s), 1400 + 5 * np.cos(90 * s)], axis=1)

    with tempfile.TemporaryDirectory() as tmp:
        poses_file, tips_file = Path(tmp, "poses.f64"), Path(tmp, "tips.f64")
        np.concatenate([x, y, z, wx, wy, wz]).astype("<f8").tofile(poses_file)
        tips.T.reshape(-1).astype("<f8").tofile(tips_file)
        control_file = Path(tmp, "control.f64")
        ours = json.loads(subprocess.run(
            ["cargo", "run", "--quiet", "--release", "-p", "trimule", "--example", "baseline_timings", "--",
             str(poses_file), str(tips_file), str(control_file)],
            cwd=ROOT, check=True, capture_output=True, text=True).stdout)
        control = np.fromfile(control_file, dtype="<f8").reshape(-1, 3)

    ik_numpy = best(5, lambda: inverse(x, y, z, wx, wy, wz))
    fit_scipy = best(3, lambda: fit(tips))
    q1, _, _, _, _, _, theta4, *_ = inverse(x, y, z, wx, wy, wz)
    spline = fit(tips)
    # Agreement: the same equations and the same spline.
    ik_error = max(abs(ours["q1"][k] - q1[i]) for k, i in enumerate([0, count // 2, count - 1]))
    # Every control point against SciPy's.
    fit_error = float(np.max(np.abs(control - spline.c)))
    result = {
        "poses": count,
        "ik_numpy_ns_per_pose": 1e9 * ik_numpy / count,
        "ik_trimule_scalar_ns_per_pose": 1e9 * ours["ik_scalar_s"] / count,
        "ik_trimule_batch_ns_per_pose_one_thread": 1e9 * ours["ik_batch_one_thread_s"] / count,
        "ik_trimule_batch_ns_per_pose_all_threads": 1e9 * ours["ik_batch_all_threads_s"] / count,
        "threads": ours["threads"],
        "ik_speedup_batch_one_thread_vs_numpy": ik_numpy / ours["ik_batch_one_thread_s"],
        "ik_speedup_scalar_vs_numpy": ik_numpy / ours["ik_scalar_s"],
        "ik_max_difference_mm": ik_error,
        "points": points,
        "fit_scipy_s": fit_scipy,
        "fit_trimule_s": ours["fit_s"],
        "fit_speedup_vs_scipy": fit_scipy / ours["fit_s"],
        "fit_max_control_point_difference_mm": fit_error,
    }
    print(json.dumps(result, indent=2))
    ok = ik_error < 1e-9 and fit_error <= 1e-9 and result["ik_speedup_batch_one_thread_vs_numpy"] >= 20 \
        and result["fit_speedup_vs_scipy"] > 1
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
