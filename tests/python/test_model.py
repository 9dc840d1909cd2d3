"""dodeca.model against `dodeca info --json` on every built-in and on random configurations."""
import numpy as np

import dodeca
from conftest import assert_same, cli_json


def test_model_is_the_clis_info(case):
    _, c, arg = case
    ref = cli_json("info", arg)
    m = dodeca.model(c)
    n = len(c)
    assert m.json == ref or assert_same(m.json, ref) is None
    assert m.mass == ref["mass_kg"]
    assert_same(m.inertia, ref["inertia_kgm2"])
    assert_same(m.M_tt, ref["actuation_matrix"])
    assert_same(m.center_of_mass, ref["center_of_mass"])
    assert m.dof == ref["dof"]
    assert_same(m.singular_values, ref["singular_values"])
    assert m.hover_feasible == ref["hover_feasible"]
    assert_same(m.hover_input_pinv, ref["hover_input_pinv"])
    assert m.thrust_to_weight == ref["hover"]["thrust_to_weight"]
    assert m.layers == ref["layers"]
    assert_same(m.rotor_tilts_deg, ref["rotor_tilts_deg"])
    assert m.hover == ref["hover"] or assert_same(m.hover, ref["hover"]) is None
    if m.hover_feasible:
        assert_same(m.hover_input, ref["hover"]["input"])
    else:
        assert m.hover_input is None
    assert m.module_list == ref["module_list"] or assert_same(m.module_list, ref["module_list"]) is None
    assert m.configuration.to_json() == c.to_json()
    # numpy arrays of the documented shapes, float64
    for array, shape in [(m.M_tt, (6, n)), (m.inertia, (3, 3)), (m.center_of_mass, (3,)),
                         (m.hover_input_pinv, (n,)), (m.singular_values, (min(6, n),)), (m.rotor_tilts_deg, (n,))]:
        assert isinstance(array, np.ndarray) and array.dtype == np.float64 and array.shape == shape


def test_model_is_the_library_not_a_copy():
    # The arrays are results, not views of the model: writing into one changes nothing.
    m = dodeca.model(dodeca.Configuration.builtin("quadrotor"))
    a = m.M_tt
    a[:] = 0.0
    assert np.abs(m.M_tt).max() > 0.0
