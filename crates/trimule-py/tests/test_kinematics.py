"""``Machine``: its configuration, and batch kinematics bit for bit the command line's."""

from __future__ import annotations

import sys
import threading

import numpy as np
import pytest

import trimule
from conftest import ROOT


def npy_fields(path) -> dict:
    table = np.load(path)
    return {name: table[name] for name in table.dtype.names}


def assert_bits_equal(ours: dict, theirs: dict) -> None:
    assert list(ours) == list(theirs)
    for name in ours:
        a, b = np.ascontiguousarray(ours[name]), np.ascontiguousarray(theirs[name])
        assert a.dtype == np.float64 and a.shape == b.shape, name
        assert a.tobytes() == b.tobytes(), f"{name}: not bit-identical"


def test_ik_is_bit_identical_to_the_cli_npy(cli, poses, tmp_path):
    np.save(tmp_path / "poses.npy", poses)
    done = cli("ik", tmp_path / "poses.npy", "--format", "npy")
    (tmp_path / "joints.npy").write_bytes(done.stdout)
    ours = trimule.Machine.default().ik(poses)
    assert_bits_equal(ours, npy_fields(tmp_path / "joints.npy"))
    assert list(ours) == ["q1", "q2", "q3", "q4", "theta1", "theta2", "theta4", "theta5", "eps", "mu"]


def test_fk_is_bit_identical_to_the_cli_npy(cli, poses, tmp_path):
    machine = trimule.Machine.default()
    ik = machine.ik(poses[:2000])
    joints = np.column_stack([ik[name] for name in machine.joints])
    np.save(tmp_path / "joints.npy", joints)
    done = cli("fk", tmp_path / "joints.npy", "--format", "npy")
    (tmp_path / "poses.npy").write_bytes(done.stdout)
    ours = machine.fk(joints)
    assert_bits_equal(ours, npy_fields(tmp_path / "poses.npy"))
    # And fk undoes ik: the tip within 1e-6 mm, the axis (normalised) within 1e-9.
    tips = np.column_stack([ours[c] for c in ("x", "y", "z")])
    assert np.abs(tips - poses[:2000, :3]).max() < 1e-6
    axes = poses[:2000, 3:] / np.linalg.norm(poses[:2000, 3:], axis=1, keepdims=True)
    assert np.abs(np.column_stack([ours[c] for c in ("wx", "wy", "wz")]) - axes).max() < 1e-9


def test_ik_agrees_with_an_independent_numpy_implementation(poses):
    """bench/baseline's NumPy IK (Eqs. 4-15 written again, vectorised) within 1e-9 mm and
    1e-12 rad: a check of the solve itself, not of code shared with the command line."""
    pytest.importorskip("scipy")  # bench/baseline imports it
    sys.path.insert(0, str(ROOT / "bench" / "baseline"))
    try:
        from baseline import inverse
    finally:
        sys.path.pop(0)
    ours = trimule.Machine.default().ik(poses)
    theirs = inverse(*(poses[:, k] for k in range(6)))
    for name, column in zip(ours, theirs):
        tolerance = 1e-9 if name.startswith("q") else 1e-12
        assert np.abs(ours[name] - column).max() < tolerance, name


def test_layouts_give_the_same_bits(poses):
    machine = trimule.Machine.default()
    c_order = machine.ik(poses[:500])
    fortran = machine.ik(np.asfortranarray(poses[:500]))
    wide = np.zeros((500, 12))
    wide[:, ::2] = poses[:500]
    strided = machine.ik(wide[:, ::2])
    reversed_rows = machine.ik(poses[:500][::-1])
    for name in c_order:
        assert c_order[name].tobytes() == fortran[name].tobytes()
        assert c_order[name].tobytes() == strided[name].tobytes()
        assert c_order[name].tobytes() == reversed_rows[name][::-1].tobytes()


@pytest.mark.parametrize(
    "bad, error, words",
    [
        ([[0.0, 10.0, 1350.0, 0.0, 0.0, 1.0]], TypeError, "not list"),
        (np.zeros((3, 6)).astype(">f8"), TypeError, "in the machine's byte order"),
        (np.zeros((3, 5)), ValueError, "not shape (3, 5)"),
        (np.zeros(6), ValueError, "not shape (6,)"),
        (np.zeros((3, 6), dtype=np.float32), TypeError, "not dtype float32"),
        (np.zeros((3, 6), dtype=np.int64), TypeError, "not dtype int64"),
    ],
)
def test_wrong_arrays_are_refused_clearly(bad, error, words):
    with pytest.raises(error, match="poses must be a NumPy array of float64 with shape") as e:
        trimule.Machine.default().ik(bad)
    assert words in str(e.value)


def test_an_unreachable_pose_names_its_row(poses):
    bad = poses[:10].copy()
    bad[7, 2] = 5000.0
    with pytest.raises(trimule.InputError) as e:
        trimule.Machine.default().ik(bad)
    assert e.value.row == 7 and isinstance(e.value, ValueError)
    assert "row 7" in str(e.value)
    nan = poses[:4].copy()
    nan[2, 4] = np.nan
    with pytest.raises(trimule.InputError) as e:
        trimule.Machine.default().ik(nan)
    assert e.value.row == 2


def test_ik_columns_are_contiguous_arrays_that_outlive_their_dict(poses):
    out = trimule.Machine.default().ik(poses[:100])
    expected = out["mu"].copy()
    mu = out.pop("mu")
    del out
    assert mu.shape == (100,) and mu.dtype == np.float64 and mu.flags.c_contiguous
    assert mu.flags.writeable and mu.tobytes() == expected.tobytes()


def test_empty_batches_give_empty_columns():
    out = trimule.Machine.default().ik(np.zeros((0, 6)))
    assert all(v.shape == (0,) for v in out.values())


def test_the_gil_is_released_during_the_batch(poses):
    """Another thread runs while ik works: its counter moves during a long batch."""
    machine = trimule.Machine.default()
    big = np.tile(poses, (30, 1))
    ticks, done = [0], threading.Event()

    def count():
        while not done.is_set():
            ticks[0] += 1

    worker = threading.Thread(target=count)
    worker.start()
    try:
        before = ticks[0]
        machine.ik(big)
        during = ticks[0] - before
    finally:
        done.set()
        worker.join()
    assert during > 1000


def test_configuration_from_text_path_and_its_dict(tmp_path):
    default = trimule.Machine.default()
    text = default.to_toml()
    from_text = trimule.Machine.from_toml(text)
    (tmp_path / "robot.toml").write_text(text)
    from_path = trimule.Machine.from_toml(tmp_path / "robot.toml")
    assert from_text.config == from_path.config == default.config
    assert default.config["kind"] == "trimule" and default.kind == "trimule"
    assert default.joints == ["q1", "q2", "q3", "theta4", "theta5"]


def test_a_bad_configuration_raises_input_error_with_its_file(tmp_path):
    bad = tmp_path / "robot.toml"
    bad.write_text('kind = "gantry"\n')
    with pytest.raises(trimule.InputError) as e:
        trimule.Machine.from_toml(bad)
    assert e.value.path == str(bad) and str(bad) in str(e.value)
    with pytest.raises(OSError):
        trimule.Machine.from_toml(tmp_path / "missing.toml")
    with pytest.raises(TypeError):
        trimule.Machine.from_toml(3)


def test_table_machines_are_bit_identical_too(cli, tmp_path):
    cli("config", "init", tmp_path / "table.toml", "--kind", "table-ac")
    machine = trimule.Machine.from_toml(tmp_path / "table.toml")
    assert machine.kind == "table-ac"
    rng = np.random.default_rng(7)
    tilt, turn = rng.uniform(0.05, 0.8, 200), rng.uniform(-np.pi, np.pi, 200)
    poses = np.column_stack(
        [
            rng.uniform(-50, 50, (200, 3)),
            np.sin(tilt) * np.cos(turn),
            np.sin(tilt) * np.sin(turn),
            -np.cos(tilt),
        ]
    )
    np.save(tmp_path / "poses.npy", poses)
    done = cli("--robot", tmp_path / "table.toml", "ik", tmp_path / "poses.npy", "--format", "npy")
    (tmp_path / "joints.npy").write_bytes(done.stdout)
    ours = machine.ik(poses)
    assert_bits_equal(ours, npy_fields(tmp_path / "joints.npy"))
    joints = np.column_stack([ours[name] for name in machine.joints])
    back = machine.fk(joints)
    assert np.abs(back["x"] - poses[:, 0]).max() < 1e-6


def test_the_readme_example():
    import numpy as np
    import trimule

    machine = trimule.Machine.default()
    joints = machine.ik(np.array([[0.0, 10.0, 1350.0, 0.0, 0.0, 1.0]]))
    assert round(float(joints["q1"][0]), 3) == 738.048
