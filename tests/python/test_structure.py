"""dodeca.structure against `dodeca structure --json`; the frame's arrays against the VTK file the
CLI writes for the same load case."""
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import dodeca
from conftest import respelled, assert_same, cli_error, cli_json, run_cli


def vtu_arrays(path):
    """Points, cell connectivity and named data arrays of a VTK .vtu file."""
    root = ET.parse(path).getroot()
    out = {}
    for a in root.iter("DataArray"):
        out[a.get("Name")] = np.array(a.text.split(), dtype=float)
    return out


@pytest.mark.parametrize("load_case", ["worst", "hover"])
def test_structure_is_the_clis(case, load_case, out_dir):
    name, c, arg = case
    try:
        s = dodeca.structure(c, load_case=load_case)
    except dodeca.Error as e:  # e.g. a vehicle that cannot hover has no hover load case
        code, message = cli_error("structure", arg, "--load-case", load_case)
        assert str(e) == respelled(message)
        return
    ref = cli_json("structure", arg, "--load-case", load_case)
    assert_same(s.json, ref)
    for key in ["sigma1", "sigma2", "sigma1_rel_quadrotor", "sigma2_rel_quadrotor", "companions", "worst_member",
                "sigma2_method", "sigma2_certified", "section", "load_case"]:
        assert getattr(s, key) == ref[key], key
    assert s.forces_to_rotations == ref["companions"]["forces_to_rotations"]
    nj, nm = ref["joints"], ref["members"]
    assert s.joints.shape == (nj, 3) and s.joints.dtype == np.float64
    assert s.members.shape == (nm, 2) and s.members.dtype.kind == "i"
    assert s.member_module.shape == (nm,) and s.member_module.dtype.kind == "i"
    assert s.displacement.shape == (nj, 3) and s.force.shape == (nj, 3) and s.axial_load.shape == (nm,)
    assert s.worst_member["joints"] == s.members[s.worst_member["index"]].tolist()
    assert s.worst_member["module"] == s.member_module[s.worst_member["index"]]
    # The arrays are the fields the CLI writes into its VTK file (9 significant digits there).
    vtu = out_dir / f"{name}-{load_case}.vtu"
    code, _, err = run_cli("structure", arg, "--load-case", load_case, "--vtu", vtu)
    assert code == 0, err
    v = vtu_arrays(vtu)
    np.testing.assert_allclose(v["Points"].reshape(-1, 3), s.joints, rtol=1e-8, atol=1e-12)
    np.testing.assert_array_equal(v["connectivity"].reshape(-1, 2), s.members)
    np.testing.assert_allclose(v["displacement"].reshape(-1, 3), s.displacement, rtol=1e-8,
                               atol=1e-8 * np.abs(s.displacement).max())
    np.testing.assert_allclose(v["axial_load"], s.axial_load, rtol=1e-8, atol=1e-8 * np.abs(s.axial_load).max())


def test_sigma1_case_has_the_displacement_norm_of_sigma1():
    # eq. (28): σ1 is the largest displacement norm ‖u‖ under unit forces ‖f‖ = 1; its worst case
    # reaches it (an identity of the arrays, independent of the JSON).
    s = dodeca.structure(dodeca.Configuration.builtin("tetra-deca"), load_case="sigma1", relative=False)
    assert np.isclose(np.linalg.norm(s.force), 1.0, rtol=1e-12)
    assert np.isclose(np.linalg.norm(s.displacement), s.sigma1, rtol=1e-9)
    assert s.sigma1_rel_quadrotor is None


def test_options_and_files(out_dir):
    c = dodeca.Configuration.builtin("quadrotor")
    ref = cli_json("structure", "quadrotor", "--backend", "ldlt", "--balanced-only", "--modal")
    s = dodeca.structure(c, backend="ldlt", balanced_only=True, modal=True)
    assert_same(s.json, ref)
    assert s.modal == ref["modal"]
    picture = out_dir / "quadrotor-frame.svg"
    dodeca.structure(c, render=str(picture), frame3dd=str(out_dir / "quadrotor.3dd"))
    assert picture.read_text().lstrip().startswith("<?xml") and (out_dir / "quadrotor.3dd").stat().st_size > 0


def test_errors():
    c = dodeca.Configuration.builtin("quadrotor")
    # The schema's check, naming the keyword (the CLI names --load-case).
    with pytest.raises(dodeca.InputError,
                       match=r"^load_case: unknown load_case 'side' \(expected worst, sigma1, hover or full-thrust\)$"):
        dodeca.structure(c, load_case="side")
    with pytest.raises(dodeca.InputError, match=r"^backend: unknown backend 'lu' \(expected cholmod or ldlt\)$"):
        dodeca.structure(c, backend="lu")
    code, message = cli_error("structure", "quadrotor", "--backend", "lu")
    assert code == 2 and message == "--backend: unknown backend 'lu' (expected cholmod or ldlt)"
    with pytest.raises(TypeError):
        dodeca.structure(c, "worst")  # options are keywords
