"""`trimule ik` on a million poses as CSV and as .npy, against NumPy doing the same job, in one
run: NumPy `loadtxt` + the vectorised inverse of bench/baseline + `savetxt`, and NumPy's
inverse alone from a binary file. Prints CPU and wall seconds of each, and the ratios.

    bench/io/run.sh [POSES]
"""

import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "baseline"))
from baseline import inverse  # noqa: E402  (the same Eqs. 4-15 as the baseline)

ROOT = Path(__file__).resolve().parents[2]


def poses(n):
    rng = np.random.default_rng(7)
    tilt, turn = rng.uniform(0.05, 0.3, n), rng.uniform(0, 2 * np.pi, n)
    return np.stack([
        rng.uniform(-100, 100, n), rng.uniform(-300, 0, n), rng.uniform(1380, 1450, n),
        np.sin(tilt) * np.cos(turn), np.sin(tilt) * np.sin(turn), np.cos(tilt),
    ], axis=1)


def child(cmd, stdin, stdout):
    """CPU (user + sys of the child) and wall seconds of one process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    with open(stdin, "rb") as i, open(stdout, "wb") as o:
        subprocess.run(cmd, stdin=i, stdout=o, check=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime), wall


def timed(f):
    c0, w0 = time.process_time(), time.perf_counter()
    f()
    return time.process_time() - c0, time.perf_counter() - w0


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    exe = ROOT / "target" / "release" / "trimule"
    p = poses(n)
    with tempfile.TemporaryDirectory() as tmp:
        csv, npy, binary = Path(tmp, "poses.csv"), Path(tmp, "poses.npy"), Path(tmp, "poses.f64")
        np.savetxt(csv, p, delimiter=",", header="x,y,z,wx,wy,wz", comments="", fmt="%.17g")
        structured = np.zeros(n, dtype=[(c, "<f8") for c in ["x", "y", "z", "wx", "wy", "wz"]])
        for k, c in enumerate(structured.dtype.names):
            structured[c] = p[:, k]
        np.save(npy, structured)
        p.T.astype("<f8").tofile(binary)
        out = Path(tmp, "out")
        rows = []
        for label, cmd, src in [
            ("trimule ik, CSV in and out", [str(exe), "-q", "ik"], csv),
            ("trimule ik, .npy in and out", [str(exe), "-q", "ik", "--format", "npy"], npy),
        ]:
            best = min((child(cmd, src, out) for _ in range(3)), key=lambda r: r[1])
            rows.append((label, *best))

        def numpy_text():
            a = np.loadtxt(csv, delimiter=",", skiprows=1)
            q = inverse(*a.T)
            np.savetxt(out, np.stack(q, axis=1), delimiter=",", fmt="%.17g")

        def numpy_binary():
            a = np.fromfile(binary, dtype="<f8").reshape(6, n)
            inverse(*a)

        rows.append(("NumPy loadtxt + inverse + savetxt", *timed(numpy_text)))
        rows.append(("NumPy inverse alone, from binary", *min((timed(numpy_binary) for _ in range(3)), key=lambda r: r[1])))
    print(f"{n} poses, {os.cpu_count()} cores")
    print(f"{'job':40} {'cpu s':>8} {'wall s':>8}")
    for label, cpu, wall in rows:
        print(f"{label:40} {cpu:8.3f} {wall:8.3f}")
    t_csv, t_npy, np_text, np_bin = rows
    print(f"NumPy text job / trimule CSV, wall: {np_text[2] / t_csv[2]:.1f}x")
    print(f"NumPy compute alone / trimule CSV, wall: {np_bin[2] / t_csv[2]:.2f}x")
    print(f"NumPy compute alone / trimule .npy, wall: {np_bin[2] / t_npy[2]:.2f}x")


if __name__ == "__main__":
    main()
