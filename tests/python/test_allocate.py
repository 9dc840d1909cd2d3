"""dodeca.allocate against `dodeca allocate --json`: every method on every built-in, sphere and
pinv on random configurations; the same errors."""
import numpy as np
import pytest

import dodeca
from conftest import respelled, assert_same, cli_error, cli_json

METHODS = ["pinv", "sphere", "ellipse", "power"]
AUTHORITY_KEYS = {"thrust_3d", "torque_3d", "fx", "fy", "fz", "tx", "ty", "tz"}


def compare(c, arg, method, *cli_options, **kwargs):
    """Python and CLI on the same request: equal results, or the same error."""
    try:
        a = dodeca.allocate(c, method, **kwargs)
    except dodeca.Error as e:
        code, message = cli_error("allocate", arg, "--method", method, *cli_options)
        assert str(e) == respelled(message)
        assert isinstance(e, {2: dodeca.InputError, 3: dodeca.Infeasible, 4: dodeca.SolverError}[code])
        return None
    ref = cli_json("allocate", arg, "--method", method, *cli_options)
    assert_same(a.json, ref)
    assert_same(a.C, ref["allocation_matrix"])
    assert_same(a.projector, ref["projector"])
    assert_same(a.hover_input, ref["hover_input"])
    assert_same(a.sigma, ref["sigma"])
    assert a.radius == ref["radius"]
    assert a.authority == ref["authority"]
    assert set(a.authority) == AUTHORITY_KEYS
    assert a.max_avg_power == ref["max_avg_power"]
    assert a.status == ref["solver"]["status"] and a.status in ("optimal", "feasible")
    assert a.dof == ref["dof"] and a.method == method
    assert_same(a.global_authority, ref["global_authority"])
    n = len(c)
    for array, shape in [(a.C, (n, 6)), (a.projector, (6, 6)), (a.hover_input, (n,)), (a.sigma, (6, 6))]:
        assert isinstance(array, np.ndarray) and array.dtype == np.float64 and array.shape == shape
    return a


def test_every_method(case):
    name, c, arg = case
    for method in METHODS if not name.startswith("random") else ["pinv", "sphere"]:
        compare(c, arg, method)


def test_options_reach_the_library():
    c = dodeca.Configuration.builtin("omni-12")
    m = dodeca.model(c)
    uh = 0.5 * (m.hover_input + m.hover_input_pinv)  # another hover input, strictly inside the box
    sigma = np.diag([40.0, 40.0, 50.0, 3.0, 3.0, 4.0])
    a = compare(c, "omni-12", "ellipse", "--s", "2.5", "--hover-input", ",".join(repr(float(x)) for x in uh),
                "--sigma", ",".join(repr(float(x)) for x in np.diag(sigma)),
                s=2.5, hover_input=uh, sigma=sigma)
    assert a.json["s"] == 2.5
    assert_same(a.hover_input, uh, tol=0)
    assert_same(a.sigma, sigma, tol=0)
    # six variances mean the same as their diagonal matrix
    b = dodeca.allocate(c, "ellipse", s=2.5, hover_input=uh, sigma=np.diag(sigma))
    assert_same(b.C, a.C)
    f = compare(c, "omni-12", "sphere", "--failures", failures=True)
    assert len(f.failures) == len(f.json["failures"]) > 0


def test_errors_are_the_clis():
    quad = dodeca.Configuration.builtin("quadrotor")
    compare(quad, "quadrotor", "circle")  # unknown method
    compare(quad, "quadrotor", "ellipse", "--s", "-1", s=-1.0)
    compare(quad, "quadrotor", "sphere", "--hover-input", "0.3,0.3", hover_input=[0.3, 0.3])
    with pytest.raises(dodeca.InputError, match=r"^sigma: expected 6 variances"):
        dodeca.allocate(quad, sigma=[1.0, 2.0, 3.0])
    one = dodeca.Configuration(modules=[{"lattice": (0, 0, 0), "rotor": "up", "spin": "cw"}])
    with pytest.raises(dodeca.Infeasible):
        dodeca.allocate(one)


def test_solver_error_carries_the_solver_status(tmp_path):
    c = dodeca.Configuration.builtin("omni-12")
    with pytest.raises(dodeca.SolverError) as e:
        dodeca.allocate(c, "sphere", solver="ipopt", max_iterations=2)
    assert e.value.status == "limit"
    assert e.value.solver_status == "Maximum_Iterations_Exceeded"
    code, message = cli_error("allocate", "omni-12", "--solver", "ipopt", "--max-iter", "2")
    assert code == 4 and str(e.value) == message
