"""Shared helpers of the Python package's tests: the CLI as the reference, random valid
configurations, and a comparison of nested JSON-like values.

Environment (set by ctest, tests/python/CMakeLists.txt): PYTHONPATH = <build>/python,
DODECA_CLI = the dodeca executable, DODECA_SOURCE_DIR = the source tree, DODECA_TEST_OUT = a
folder for files the tests write.
"""
import json
import math
import os
import pathlib
import random
import re
import subprocess

import numpy as np
import pytest

import dodeca

CLI = os.environ["DODECA_CLI"]
SOURCE_DIR = pathlib.Path(os.environ["DODECA_SOURCE_DIR"])
OUT = pathlib.Path(os.environ.get("DODECA_TEST_OUT", "."))

# Same inputs, same library calls: the binding and the CLI run the same code path, and the CLI's
# JSON writes doubles so that they read back exactly. Relative, floored at 1.
SAME_PATH_TOL = 1e-12

# Keys that measure wall-clock time, not results.
TIMING_KEYS = {"seconds", "time_to_best_s"}

# Prefixes main() puts before a library error message, per exit code.
CLI_PREFIX = {2: "dodeca: error: ", 3: "dodeca: infeasible: ", 4: "dodeca: solver failure: "}


def run_cli(*args):
    """(exit code, stdout, stderr) of `dodeca ARGS`."""
    r = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, check=False)
    return r.returncode, r.stdout, r.stderr


def cli_json(*args):
    """The object `dodeca ARGS --json` prints (the run must succeed)."""
    code, out, err = run_cli(*args, "--json")
    assert code == 0, f"dodeca {' '.join(map(str, args))}: exit {code}: {err}"
    return json.loads(out)


def cli_error(*args):
    """(exit code, the library's message) of a `dodeca ARGS` run that fails."""
    code, _, err = run_cli(*args)
    assert code in CLI_PREFIX, f"dodeca {' '.join(map(str, args))}: exit {code}: {err}"
    line = err.strip().splitlines()[-1]
    assert line.startswith(CLI_PREFIX[code]), line
    return code, line[len(CLI_PREFIX[code]):]


def assert_same(a, b, tol=SAME_PATH_TOL, path="$", skip=TIMING_KEYS):
    """Nested dicts / lists / numbers equal, numbers to `tol` relative (floored at 1)."""
    if isinstance(a, np.ndarray):
        a = a.tolist()
    if isinstance(b, np.ndarray):
        b = b.tolist()
    if isinstance(a, dict):
        assert isinstance(b, dict), f"{path}: {type(b)}"
        assert set(a) - skip == set(b) - skip, f"{path}: keys {sorted(set(a) ^ set(b))}"
        for k in set(a) - skip:
            assert_same(a[k], b[k], tol, f"{path}.{k}", skip)
    elif isinstance(a, (list, tuple)):
        assert isinstance(b, (list, tuple)) and len(a) == len(b), f"{path}: {a!r} vs {b!r}"
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same(x, y, tol, f"{path}[{i}]", skip)
    elif isinstance(a, bool) or isinstance(b, bool) or a is None or b is None or isinstance(a, str):
        assert a == b, f"{path}: {a!r} vs {b!r}"
    else:
        assert math.isclose(a, b, rel_tol=0, abs_tol=tol * max(1.0, abs(a), abs(b))), f"{path}: {a!r} vs {b!r}"


def random_configuration(seed, n):
    """A valid configuration of n modules grown from one module at the origin: each new module
    on a random free site, its rotor up or (40 %) tilted at most 45 degrees, in a random form of
    the file format, spins alternating."""
    rng = random.Random(seed)
    H = dodeca.rotor_directions()
    upper = [k for k in range(len(H)) if H[k][2] > 0.7]
    c = dodeca.Configuration(modules=[{"lattice": (0, 0, 0), "rotor": "up", "spin": "cw"}], name=f"random-{seed}")
    for i in range(1, n):
        k = 0 if rng.random() < 0.6 else rng.choice(upper)  # mostly upright, so that most can hover
        form = rng.randrange(3)
        if form == 0:
            rotor = H[k]  # a numpy row
        elif form == 1:
            rotor = [float(x) for x in H[k]]
        else:
            rotor = {"tilt_deg": math.degrees(math.acos(min(1.0, H[k][2]))),
                     "azimuth_deg": math.degrees(math.atan2(H[k][1], H[k][0]))}
        c = c.with_module(rng.choice(c.free_sites()), rotor, "ccw" if i % 2 else "cw")
    return c


# Seeds and sizes of the random configurations every capability is compared on, chosen to cover
# both outcomes: (3, 4) and (9, 8) fly with 4DOF, (13, 12) with 6DOF; (2, 4) has 3DOF and (5, 8)
# a minimum-norm hover input on the box's edge, so allocation and flight end in Infeasible.
RANDOM_CASES = [(3, 4), (2, 4), (9, 8), (5, 8), (13, 12)]


def configurations():
    """(id, Configuration, CLI argument) for every built-in and the random configurations (saved
    to files the CLI reads)."""
    cases = [(name, dodeca.Configuration.builtin(name), name) for name in dodeca.builtins()]
    folder = OUT / f"cases-{os.getpid()}"  # one per process: ctest runs the test files in parallel
    folder.mkdir(parents=True, exist_ok=True)
    for seed, n in RANDOM_CASES:
        c = random_configuration(seed, n)
        path = folder / f"random-{seed}-{n}.json"
        c.save(str(path))
        cases.append((f"random-{seed}-{n}", c, str(path)))
    return cases


CASES = configurations()


def pytest_generate_tests(metafunc):
    if "case" in metafunc.fixturenames:
        metafunc.parametrize("case", CASES, ids=[c[0] for c in CASES])


@pytest.fixture
def out_dir():
    OUT.mkdir(parents=True, exist_ok=True)
    return OUT


def respelled(message):
    """The CLI's error as Python gives it: a leading flag --x-y is named as the keyword x_y."""
    m = re.match(r"^--([a-z0-9-]+):", message)
    return message if not m else m.group(1).replace("-", "_") + message[m.end() - 1:]
