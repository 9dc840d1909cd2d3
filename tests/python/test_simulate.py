"""dodeca.simulate against `dodeca simulate --json` (summary) and `--csv` (the time series)."""
import csv

import numpy as np
import pytest

import dodeca
from conftest import respelled, assert_same, cli_error, cli_json

# The CSV has 9 significant digits.
CSV_TOL = 1e-8


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], dtype=float)


def rotation_zyx(rpy_deg):
    r, p, y = np.radians(rpy_deg)
    Rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    Ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    Rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    return Rz @ Ry @ Rx


def rotation_of_quaternion(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


@pytest.mark.parametrize("scenario", ["hover", "step"])
def test_simulate_is_the_clis(case, scenario, out_dir):
    name, c, arg = case
    try:
        r = dodeca.simulate(c, scenario, duration=3.0)
    except dodeca.Error as e:
        code, message = cli_error("simulate", arg, "--scenario", scenario, "--duration", "3")
        assert str(e) == respelled(message)
        return
    path = out_dir / f"{name}-{scenario}.csv"
    ref = cli_json("simulate", arg, "--scenario", scenario, "--duration", "3", "--csv", path)
    del ref["csv"]
    assert_same(r.json, ref)
    for key in ["stable", "mean_motor_input", "motor_input_std", "max_position_error_m", "max_attitude_error_deg",
                "saturated_fraction", "failed_rotors", "dof", "settling_time_s", "gains", "duration_s"]:
        assert getattr(r, key) == ref[key], key
    header, data = read_csv(path)
    k, n = len(data), len(c)
    assert r.t.shape == (k,) and r.position.shape == (k, 3) and r.attitude.shape == (k, 4)
    assert r.inputs.shape == (k, n) and r.rpy_deg.shape == (k, 3) and r.saturated.shape == (k,)
    assert all(a.dtype == np.float64 for a in (r.t, r.position, r.attitude, r.inputs, r.rpy_deg))
    assert r.saturated.dtype == np.bool_
    column = {h: i for i, h in enumerate(header)}

    def close(a, b):
        np.testing.assert_allclose(a, b, rtol=CSV_TOL, atol=CSV_TOL * max(1.0, np.abs(b).max()))

    close(r.t, data[:, column["t"]])
    close(r.position, data[:, [column["x"], column["y"], column["z"]]])
    close(r.rpy_deg, data[:, [column["roll_deg"], column["pitch_deg"], column["yaw_deg"]]])
    close(r.inputs, data[:, [column[f"u{i}"] for i in range(n)]])
    np.testing.assert_array_equal(r.saturated, data[:, column["saturated"]] == 1)
    # attitude: unit quaternions of the recorded Z-Y-X angles (an independent construction)
    np.testing.assert_allclose(np.linalg.norm(r.attitude, axis=1), 1.0, atol=1e-12)
    for i in range(0, k, max(1, k // 10)):
        np.testing.assert_allclose(rotation_of_quaternion(r.attitude[i]), rotation_zyx(r.rpy_deg[i]), atol=1e-12)


def test_options_reach_the_library(out_dir):
    c = dodeca.Configuration.builtin("hexarotor-6dof")
    ref = cli_json("simulate", "hexarotor-6dof", "--scenario", "failure", "--failed-rotor", "2", "--duration", "3",
                   "--wind", "1,0.5,0", "--payload", "0.5", "--allocation", "sphere", "--allocator", "wls",
                   "--noise", "--seed", "7", "--wake")
    r = dodeca.simulate(c, "failure", 3.0, failed_rotor=2, wind=[1, 0.5, 0], payload=0.5, allocation="sphere",
                        allocator="wls", noise=True, seed=7, wake=True)
    assert_same(r.json, ref)
    assert r.failed_rotors == [2]
    series = r.series_json(50)
    assert len(series["t"]) == 50 and series["t"][0] == r.t[0] and series["t"][-1] == r.t[-1]
    plot = out_dir / "hexarotor-failure.png"
    dodeca.simulate(c, duration=1.0, plot=str(plot))
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_mujoco_engine_is_the_clis():
    # Every option the rk4 test above passes, through MuJoCo: wind, payload, noise, wake, failure.
    c = dodeca.Configuration.builtin("hexarotor-6dof")
    ref = cli_json("simulate", "hexarotor-6dof", "--scenario", "failure", "--failed-rotor", "2", "--duration", "3",
                   "--wind", "1,0.5,0", "--payload", "0.5", "--noise", "--seed", "7", "--wake", "--engine", "mujoco")
    r = dodeca.simulate(c, "failure", 3.0, failed_rotor=2, wind=[1, 0.5, 0], payload=0.5, noise=True, seed=7,
                        wake=True, engine="mujoco")
    assert_same(r.json, ref)
    assert r.json["engine"] == "mujoco"
    assert dodeca.simulate(c, "hover", 1.0).json["engine"] == "rk4"
    # Errors name the keyword as it was typed (the CLI names the flag).
    with pytest.raises(dodeca.InputError, match=r"^engine: unknown engine 'ode' \(expected rk4 or mujoco\)$"):
        dodeca.simulate(c, "hover", 1.0, engine="ode")
    with pytest.raises(dodeca.InputError, match=r"^payload: 500 is out of range \(allowed -100 to 100 kg\)$"):
        dodeca.simulate(c, "hover", 1.0, payload=500)
    with pytest.raises(TypeError, match="unexpected keyword argument 'speed'"):
        dodeca.simulate(c, "hover", 1.0, speed=3)
    with pytest.raises(TypeError, match="multiple values for argument 'scenario'"):
        dodeca.simulate(c, "hover", scenario="step")


def test_older_spellings_are_aliases():
    c = dodeca.Configuration.builtin("quadrotor")
    assert dodeca.simulate(c, duration=1.0, payload_kg=0.5).json == dodeca.simulate(c, duration=1.0, payload=0.5).json


def test_errors_are_the_clis():
    c = dodeca.Configuration.builtin("quadrotor")
    for args, kwargs in [(["--scenario", "loop"], {"scenario": "loop"}),
                         (["--duration", "-1"], {"duration": -1.0}),
                         (["--scenario", "failure", "--failed-rotor", "9"], {"scenario": "failure", "failed_rotor": 9})]:
        code, message = cli_error("simulate", "quadrotor", *args)
        assert code == 2
        with pytest.raises(dodeca.InputError) as e:
            dodeca.simulate(c, **kwargs)
        # The same message, naming the keyword where the CLI names the flag.
        flag = args[-2]
        assert str(e.value) == message.replace(flag + ":", flag[2:].replace("-", "_") + ":", 1)


def test_csv_streams_every_sample_while_the_arrays_are_thinned(out_dir):
    # 700 s sampled every 10 ms is 70,001 samples, more than the 65,536 the result keeps in memory:
    # the CSV is written as the run goes and holds every one of them, as the CLI's --csv does.
    c = dodeca.Configuration.builtin("quadrotor")
    path = out_dir / "quadrotor-long.csv"
    r = dodeca.simulate(c, duration=700.0, csv=str(path))
    header, data = read_csv(path)
    assert len(data) == 70001
    np.testing.assert_allclose(data[:, header.index("t")], np.arange(70001) * 1e-2, atol=1e-9)
    assert len(r.t) <= 65536 < len(data)
    assert r.json["samples_recorded"] == len(data)  # samples taken, kept or not
    # the kept samples are samples of the stream
    kept = np.searchsorted(data[:, 0], r.t - 1e-9)
    np.testing.assert_allclose(data[kept, 0], r.t, atol=1e-9)
