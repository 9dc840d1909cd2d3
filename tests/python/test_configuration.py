"""dodeca.Configuration against the CLI's reading and writing of the same configurations."""
import json
import math

import numpy as np
import pytest

import dodeca
from conftest import SOURCE_DIR, cli_error, cli_json, run_cli


def cli_config_text(arg, *options):
    """`dodeca info ARG --config`: the configuration in file format as the CLI writes it."""
    code, out, err = run_cli("info", arg, "--config", *options)
    assert code == 0, err
    return out.strip()


def test_builtins_are_the_cli_list():
    listed = cli_json("list")["configurations"]
    assert dodeca.builtins() == [b["name"] for b in listed]
    assert dodeca.builtins_info() == listed


def test_text_and_modules_are_the_files(case):
    _, c, arg = case
    assert c.to_json() == cli_config_text(arg)
    written = json.loads(c.to_json())
    assert c.modules == written["modules"]
    assert c.module == written["module"]
    assert c.name == written["name"]
    assert len(c) == len(written["modules"])
    assert c.layers == cli_json("info", arg)["layers"]


def test_round_trips_are_exact(case, out_dir):
    _, c, _ = case
    assert dodeca.Configuration.from_json(c.to_json()).to_json() == c.to_json()
    path = out_dir / f"roundtrip-{c.name}.json"
    c.save(str(path))
    assert dodeca.Configuration.load(str(path)).to_json() == c.to_json()
    again = dodeca.Configuration(modules=c.modules, module=c.module, name=c.name)
    assert again.to_json() == c.to_json()


def test_keywords_take_every_rotor_form_of_the_file():
    H = dodeca.rotor_directions()
    assert H.shape == (20, 3) and H.dtype == np.float64
    np.testing.assert_allclose(np.linalg.norm(H, axis=1), 1.0, rtol=0, atol=1e-15)
    base = [{"lattice": (0, 0, 0), "rotor": "up", "spin": "cw"}]
    forms = [H[5], H[5].tolist(), {"tilt_deg": float(np.degrees(np.arccos(H[5][2]))),
                                   "azimuth_deg": float(np.degrees(np.arctan2(H[5][1], H[5][0])))}]
    texts = {dodeca.Configuration(modules=base + [{"lattice": np.array([1, 1, 0]), "rotor": f, "spin": "ccw"}]).to_json()
             for f in forms}
    assert len(texts) == 1
    c = dodeca.Configuration.from_json(texts.pop())
    assert c.modules[1]["rotor"] == H[5].tolist()
    assert c.name == "unnamed"


def test_free_sites_and_adding_modules(case):
    _, c, _ = case
    sites = c.free_sites()
    assert sites == sorted(set(sites)) and all(isinstance(p, tuple) and len(p) == 3 for p in sites)
    occupied = {tuple(m["lattice"]) for m in c.modules}
    assert not occupied & set(sites)
    for site in sites:
        grown = c.with_module(site, "up", "ccw")
        assert len(grown) == len(c) + 1
        assert grown.modules[-1] == {"lattice": list(site), "rotor": "up", "spin": "ccw"}
        assert grown.without_module(len(c)).to_json() == c.to_json()
    with pytest.raises(dodeca.InputError, match=rf"modules\[{len(c)}\]\.lattice: .* already occupied by modules\[0\]"):
        c.with_module(tuple(c.modules[0]["lattice"]), "up", "cw")


def test_with_module_errors_are_the_files():
    c = dodeca.Configuration.builtin("quadrotor")
    with pytest.raises(dodeca.InputError) as e:
        c.with_module(c.free_sites()[0], "sideways", "cw")
    assert str(e.value).startswith("modules[4].rotor: unknown rotor name 'sideways'")
    with pytest.raises(dodeca.InputError, match=r"^modules\[4\]\.spin: unknown spin 'left'"):
        c.with_module(c.free_sites()[0], "up", "left")
    with pytest.raises(dodeca.InputError, match=r"^modules\[4\]\.lattice: \[1, 0, 0\] has odd parity"):
        c.with_module((1, 0, 0), "up", "cw")
    with pytest.raises(dodeca.InputError, match=r"^modules\[4\]\.rotor: expected a JSON value"):
        c.with_module(c.free_sites()[0], object(), "cw")
    with pytest.raises(dodeca.InputError, match=r"^without_module: index 9 out of range"):
        c.without_module(9)


@pytest.mark.parametrize("override", ["tube.wall_m=0.0015", "mass_kg=2.1", "preset=prototype", "u_max=0.9"])
def test_overrides_are_the_cli_set(override):
    c = dodeca.Configuration.builtin("omni-12").with_overrides([override])
    assert c.to_json() == cli_config_text("omni-12", "--set", override)


def test_module_params_are_the_files_module_object():
    c = dodeca.Configuration.builtin("tetra-quad").with_module_params({"tube": {"wall_m": 0.002}, "mass_kg": 2.0})
    assert c.module["tube"]["wall_m"] == 0.002 and c.module["mass_kg"] == 2.0
    assert c.to_json() == cli_config_text("tetra-quad", "--set", "tube.wall_m=0.002", "--set", "mass_kg=2.0")


@pytest.mark.parametrize("override", ["nothing=1", "tube.colour=red", "mass_kg=-1", "novalue"])
def test_override_errors_are_the_clis(override):
    code, message = cli_error("info", "omni-12", "--set", override)
    assert code == 2
    with pytest.raises(dodeca.InputError) as e:
        dodeca.Configuration.builtin("omni-12").with_overrides([override])
    assert str(e.value) == message


def not_json(text):
    raise ValueError(text)


def finite_float(text):
    x = float(text)
    if not math.isfinite(x):
        raise ValueError(text)
    return x


BAD = sorted((SOURCE_DIR / "tests" / "data" / "bad").glob("*.json"))


@pytest.mark.parametrize("path", BAD, ids=[p.stem for p in BAD])
def test_bad_files_give_the_clis_messages(path):
    code, message = cli_error("info", str(path))
    assert code == 2
    with pytest.raises(dodeca.InputError) as e:
        dodeca.Configuration.load(str(path))
    assert str(e.value) == message
    if path.is_dir():
        return  # a directory where a file is expected: there is no text to give
    try:
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError:
        return  # not UTF-8: Python cannot hold it as text either
    # The same text, not read from a file: the same message without the file's name.
    with pytest.raises(dodeca.InputError) as e:
        dodeca.Configuration.from_json(text)
    assert f"{path}: {e.value}" == message
    if "duplicate key" in message or "nested deeper" in message or path.stem == "lattice-huge":
        return  # properties of the text that Python's json module does not keep (last key wins, any depth,
        # a 21-digit integer that is no JSON value for the binding): no keywords to compare
    try:
        content = json.loads(text.removeprefix("\ufeff"), parse_constant=not_json, parse_float=finite_float)
    except ValueError:
        return  # not JSON for the CLI's reader (NaN, a number beyond double): no keywords to give
    if isinstance(content, dict) and set(content) <= {"format", "version", "name", "module", "modules"} \
            and content.get("format") == "dodeca-config" and content.get("version") == 1 and "modules" in content:
        with pytest.raises(dodeca.InputError) as e:
            dodeca.Configuration(modules=content.get("modules"), module=content.get("module"), name=content.get("name"))
        assert f"{path}: {e.value}" == message


def test_builtin_and_load_errors():
    with pytest.raises(dodeca.InputError, match=r"^configuration: unknown built-in 'octo' \(built-ins: quadrotor"):
        dodeca.Configuration.builtin("octo")
    with pytest.raises(dodeca.InputError, match=r"^/no/such\.json: cannot open file \(No such file or directory\)$"):
        dodeca.Configuration.load("/no/such.json")
    with pytest.raises(dodeca.InputError, match=r"^/no/such/dir/x\.json: cannot write configuration file$"):
        dodeca.Configuration.builtin("quadrotor").save("/no/such/dir/x.json")
