"""`cmake --install` puts the package where the interpreter finds it: installed into a prefix in
the build tree, it imports from another directory with only that prefix's site folder on the
path; with the configured prefix, that folder is on the interpreter's own sys.path."""
import os
import pathlib
import shutil
import subprocess
import sys

import pytest

from conftest import OUT

BUILD_DIR = os.environ["DODECA_BUILD_DIR"]
SITE = os.environ["DODECA_PYTHON_INSTALL_DIR"]      # relative to the prefix
PREFIX = os.environ["DODECA_INSTALL_PREFIX"]        # CMAKE_INSTALL_PREFIX
CMAKE = os.environ["DODECA_CMAKE"]

pytestmark = pytest.mark.skipif(os.environ.get("DODECA_INSTALL") != "ON", reason="configured without install rules")


def test_install_layout_and_import(tmp_path_factory):
    prefix = OUT / f"install-prefix-{os.getpid()}"
    shutil.rmtree(prefix, ignore_errors=True)
    subprocess.run([CMAKE, "--install", BUILD_DIR, "--prefix", str(prefix), "--component", "python"], check=True,
                   capture_output=True)
    package = prefix / SITE / "dodeca"
    files = sorted(p.name for p in package.iterdir())
    assert files[0] == "__init__.py" and len(files) == 2
    assert files[1].startswith("_dodeca.") and files[1].endswith(".so")
    elsewhere = tmp_path_factory.mktemp("elsewhere")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(prefix / SITE)
    r = subprocess.run([sys.executable, "-c", "import dodeca; print(dodeca.__file__); "
                        "print(dodeca.model(dodeca.Configuration.builtin('omni-12')).dof)"],
                       cwd=elsewhere, env=env, capture_output=True, text=True, check=True)
    where, dof = r.stdout.split()
    assert pathlib.Path(where).is_relative_to(prefix) and dof == "6"


@pytest.mark.skipif(PREFIX not in ("/usr/local", "/usr"), reason="a custom prefix needs PYTHONPATH")
def test_install_folder_is_on_the_interpreters_path():
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    r = subprocess.run([sys.executable, "-c", "import sys; print('\\n'.join(sys.path))"], env=env,
                       capture_output=True, text=True, check=True)
    assert os.path.join(PREFIX, SITE) in r.stdout.split("\n")
