"""ik from Python against the command line and NumPy, in one run.

On N random poses within the TriMule's reach (default 10^5): the package's
``Machine.ik`` in the process (best of 7), ``trimule ik poses.npy --format npy`` as a
whole process with its .npy read and write (best of 7), the Rust batch in its own process
(``baseline_timings``: ``inverse_batch_parallel``, the same SIMD lanes on every core, and
``inverse_table``, the batch the package calls (``inverse_rows``, on the rows as they lie) on
ready-made columns, with the stroke check; best of 5), NumPy's vectorised IK of bench/baseline (best of 3), and a floor no implementation
that returns fresh arrays can beat: NumPy filling ten new ``(n,)`` arrays (best of 7).
Prints each time and the ratios; checks the package's columns against the command line's
bit for bit first.

    python bench.py TRIMULE BASELINE_TIMINGS [N]
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "baseline"))
from baseline import best, inverse  # noqa: E402  (the same Eqs. 4-15, vectorised with NumPy)

import trimule  # noqa: E402


def poses(n: int) -> np.ndarray:
    rng = np.random.default_rng(30)
    tip = np.column_stack(
        [rng.uniform(-100, 100, n), rng.uniform(-100, 100, n), rng.uniform(1320, 1400, n)]
    )
    tilt, turn = rng.uniform(0, 0.3, n), rng.uniform(-np.pi, np.pi, n)
    axis = np.column_stack(
        [np.sin(tilt) * np.cos(turn), np.sin(tilt) * np.sin(turn), np.cos(tilt)]
    )
    return np.ascontiguousarray(np.hstack([tip, axis]))


def main() -> None:
    cli, timings = sys.argv[1], sys.argv[2]
    n = int(float(sys.argv[3])) if len(sys.argv) > 3 else 100_000
    p = poses(n)
    machine = trimule.Machine.default()
    with tempfile.TemporaryDirectory() as d:
        src, out = Path(d) / "poses.npy", Path(d) / "joints.npy"
        np.save(src, p)

        def run_cli() -> None:
            with open(out, "wb") as f:
                subprocess.run([cli, "ik", str(src), "--format", "npy"], stdout=f, check=True)

        run_cli()
        theirs = np.load(out)
        ours = machine.ik(p)
        for name in theirs.dtype.names:
            assert ours[name].tobytes() == np.ascontiguousarray(theirs[name]).tobytes(), name
        t_py = best(7, lambda: machine.ik(p))
        t_cli = best(7, run_cli)
        # The Rust side reads columns one after the other (little-endian f64), tips first 3.
        cols_file, tips_file = Path(d) / "poses.f64", Path(d) / "tips.f64"
        np.ascontiguousarray(p.T).astype("<f8").tofile(cols_file)
        np.ascontiguousarray(p[:2000, :3].T).astype("<f8").tofile(tips_file)
        rust = json.loads(
            subprocess.run(
                [timings, str(cols_file), str(tips_file)], capture_output=True, check=True, text=True
            ).stdout
        )
    t_rust, t_table = rust["ik_batch_all_threads_s"], rust["ik_table_s"]
    cols = [p[:, k].copy() for k in range(6)]
    t_np = best(3, lambda: inverse(*cols))

    def fill_ten() -> list:
        out = [np.empty(n) for _ in range(10)]
        for a in out:
            a.fill(1.0)
        return out

    t_floor = best(7, fill_ten)
    print(f"ik on {n} poses (bit-identical to the CLI's .npy)")
    print(f"  Python package Machine.ik      {t_py * 1e3:9.2f} ms  ({t_py / n * 1e9:.0f} ns/pose)")
    print(f"  trimule ik --format npy (proc) {t_cli * 1e3:9.2f} ms")
    print(f"  Rust batch, all threads (proc) {t_rust * 1e3:9.2f} ms  ({rust['threads']} threads)")
    print(f"  Rust inverse_table (proc)      {t_table * 1e3:9.2f} ms  (the package's batch, on columns)")
    print(f"  NumPy vectorised IK            {t_np * 1e3:9.2f} ms")
    print(f"  floor: ten fresh (n,) arrays   {t_floor * 1e3:9.2f} ms")
    print(f"  package / Rust batch {t_py / t_rust:.2f}x, / Rust inverse_table {t_py / t_table:.2f}x")
    print(f"  CLI / package {t_cli / t_py:.2f}x")
    print(f"  NumPy / package {t_np / t_py:.1f}x (NumPy / floor {t_np / t_floor:.1f}x at most)")


if __name__ == "__main__":
    main()
