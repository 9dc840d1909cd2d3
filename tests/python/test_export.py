"""dodeca.export against `dodeca export`: the same bytes in every format, the same JSON."""
import pytest

import dodeca
from conftest import assert_same, cli_error, cli_json, respelled


def test_every_format_is_the_clis_file(case, out_dir):
    name, c, arg = case
    assert dodeca.export_formats() == ["ardupilot-lua", "ardupilot-params", "px4-params", "urdf", "gltf", "mjcf", "sdf"]
    for fmt in dodeca.export_formats():
        cli_file = out_dir / f"{name}.cli.{fmt}"
        py_file = out_dir / f"{name}.py.{fmt}"
        try:
            e = dodeca.export(c, fmt, str(py_file))
        except dodeca.Error as err:
            code, message = cli_error("export", arg, "--format", fmt, "-o", cli_file)
            assert str(err) == message
            continue
        ref = cli_json("export", arg, "--format", fmt, "-o", cli_file)
        assert py_file.read_bytes() == cli_file.read_bytes()
        assert e.text.encode() == cli_file.read_bytes()
        assert_same(e.json, dict(ref, file=str(py_file)))
        assert e.validation == ref["validation"] and e.warnings == ref["warnings"] and e.dof == ref["dof"]
        assert e.bytes == len(e.text.encode())
        assert e.filename.startswith(c.name.replace(" ", "_"))
        assert dodeca.export(c, fmt).text == e.text  # without a path: the text only


def test_ardupilot_with_another_allocation(out_dir):
    c = dodeca.Configuration.builtin("omni-12")
    cli_file = out_dir / "omni-12.sphere.lua"
    cli_json("export", "omni-12", "--format", "ardupilot-lua", "--allocation", "sphere", "-o", cli_file)
    assert dodeca.export(c, "ardupilot-lua", allocation="sphere").text == cli_file.read_text()


def test_errors_are_the_clis(out_dir):
    c = dodeca.Configuration.builtin("quadrotor")
    code, message = cli_error("export", "quadrotor", "--format", "obj", "-o", out_dir / "x.obj")
    assert code == 2
    with pytest.raises(dodeca.InputError) as e:
        dodeca.export(c, "obj")
    assert str(e.value) == respelled(message)
    code, message = cli_error("export", "quadrotor", "--format", "urdf", "-o", "/no/such/dir/x.urdf")
    with pytest.raises(dodeca.InputError) as e:
        dodeca.export(c, "urdf", "/no/such/dir/x.urdf")
    assert str(e.value) == respelled(message)


def test_the_c_allocator_is_the_clis_directory(out_dir):
    assert dodeca.directory_export_formats() == ["c"]
    c = dodeca.Configuration.builtin("omni-12")
    cli_dir, py_dir = out_dir / "c.cli", out_dir / "c.py"
    ref = cli_json("export", "omni-12", "--format", "c", "--precision", "double", "-o", cli_dir)
    e = dodeca.export(c, "c", str(py_dir), precision="double")
    assert sorted(e.files) == ["dodeca_allocator.c", "dodeca_allocator.h"]
    for name, text in e.files.items():
        assert (py_dir / name).read_text() == text == (cli_dir / name).read_text()
    assert e.text == e.files["dodeca_allocator.c"]
    assert e.json["config_hash"] == ref["config_hash"] and e.json["precision"] == "double"
    assert e.bytes == ref["bytes"]
