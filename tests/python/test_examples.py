"""The scripts of examples/python run as a user runs them, and what they print is checked: against
the CLI, and against the property each one shows."""
import os
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR, cli_json

EXAMPLES = SOURCE_DIR / "examples" / "python"


def run_example(name, *args):
    r = subprocess.run([sys.executable, str(EXAMPLES / name), *map(str, args)], capture_output=True, text=True,
                       env=dict(os.environ, MPLBACKEND="Agg"), check=False)
    assert r.returncode == 0, r.stderr
    return r.stdout.strip().splitlines()



def test_design_vehicle():
    lines = run_example("design_vehicle.py")
    rows = lines[1:-1]
    assert lines[-1] == "the result is the built-in hexarotor-6dof: yes"
    dofs = [int(r.split()[-5]) for r in rows]
    assert dofs[:6] == [1, 2, 3, 4, 4, 4]  # upright modules: at most 4DOF (Section III)
    assert dofs[-1] == 6
    final = cli_json("allocate", "hexarotor-6dof", "--method", "sphere")["authority"]
    assert rows[-1].split()[-2:] == [f"{final['thrust_3d']:.4f}", f"{final['torque_3d']:.4f}"]
    info = cli_json("info", "hexarotor-6dof")
    assert float(rows[-1].split()[-3]) == pytest.approx(info["hover"]["thrust_to_weight"], abs=5e-4)


def test_compare_allocation(out_dir):
    picture = out_dir / "allocation_methods.png"
    lines = run_example("compare_allocation.py", picture)
    assert lines[-1] == f"plot written to {picture}"
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rows = {r.split()[0]: [float(x) for x in r.split()[1:]] for r in lines[1:-1]}
    assert list(rows) == ["pinv", "sphere", "ellipse", "power"]
    for method, (radius, thrust, torque, power) in rows.items():
        ref = cli_json("allocate", "omni-12", "--method", method)
        assert (radius, thrust, torque, power) == pytest.approx(
            (ref["radius"], ref["authority"]["thrust_3d"], ref["authority"]["torque_3d"], ref["max_avg_power"]),
            abs=5e-5)
    # sphere maximises the radius (Program III.2), power minimises the maximum average power (III.4)
    assert rows["sphere"][0] == max(r[0] for r in rows.values())
    assert rows["power"][3] == min(r[3] for r in rows.values())


def test_wall_sweep():
    lines = run_example("wall_sweep.py")
    rows = [[float(x) for x in r.split()] for r in lines[1:]]
    walls = [r[0] for r in rows]
    sigma1 = [r[1] for r in rows]
    assert walls == sorted(walls) and len(walls) >= 4
    assert all(a > b for a, b in zip(sigma1, sigma1[1:])), sigma1  # a thicker wall, a stiffer frame
    ref = cli_json("structure", "tetra-deca", "--set", "tube.wall_m=0.001")
    assert sigma1[walls.index(1.0)] == pytest.approx(ref["sigma1"] * 1000, abs=5e-7)
