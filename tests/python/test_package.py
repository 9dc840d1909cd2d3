"""The package itself: its public surface, the exception classes, and docstrings that are the
library's own doc comments."""
import re

import pytest

import dodeca
from conftest import SOURCE_DIR


def test_public_surface():
    for name in ["builtins", "Configuration", "model", "allocate", "structure", "optimize", "simulate", "export",
                 "InputError", "Infeasible", "SolverError"]:
        assert name in dodeca.__all__ and hasattr(dodeca, name), name
    assert dodeca.__version__ == re.search(r"project\(dodeca VERSION ([0-9.]+)",
                                           (SOURCE_DIR / "CMakeLists.txt").read_text()).group(1)


def test_exception_classes():
    assert issubclass(dodeca.InputError, ValueError) and issubclass(dodeca.InputError, dodeca.Error)
    assert issubclass(dodeca.Infeasible, dodeca.Error) and issubclass(dodeca.SolverError, dodeca.Error)
    assert not issubclass(dodeca.Infeasible, ValueError)
    assert dodeca.InputError.__module__ == "dodeca"
    with pytest.raises(ValueError):  # callers that only know ValueError catch bad input
        dodeca.Configuration.builtin("octo")


def doc_comment(header, declaration):
    """The `///<` comment on the line of `declaration` in a header."""
    for line in (SOURCE_DIR / "include" / "dodeca" / header).read_text().splitlines():
        if declaration in line and "///<" in line:
            return line.split("///<", 1)[1].strip()
    raise AssertionError(f"{declaration} not in {header}")


@pytest.mark.parametrize("attribute,header,declaration", [
    (dodeca.Optimization.status, "api/optimize.hpp", "SolveStatus status = SolveStatus::kFailure;"),
    (dodeca.Export.text, "api/export.hpp", "std::string text;"),
])
def test_docstrings_are_the_doc_comments(attribute, header, declaration):
    assert doc_comment(header, declaration) in attribute.__doc__


@pytest.mark.parametrize("function", [dodeca.allocate, dodeca.simulate, dodeca.structure, dodeca.optimize,
                                      dodeca.export])
def test_schema_docstrings_are_the_cli_tables(function):
    # A function built from a request schema documents every keyword as docs/cli.md's table of the
    # verb does (both come from the schema; a C++ test keeps the table current).
    verb = function.__name__
    table = (SOURCE_DIR / "docs" / "cli.md").read_text().split(f"<!-- options: {verb} -->", 1)[1]
    rows = [r for r in table.split("<!-- end options -->", 1)[0].splitlines() if r.startswith("| `--")]
    assert len(rows) >= 3
    doc = function.__doc__
    assert doc.startswith(f"{verb}(cfg, " if verb != "optimize" else "optimize(modules=")
    for row in rows:
        cells = [c.strip() for c in row.strip("|").split("|")]
        keyword = cells[1].split("`")[1]
        assert f"\n  {keyword}: " in doc, keyword
        assert cells[-1] in doc, keyword


def test_every_public_name_is_documented():
    for name in dodeca.__all__:
        doc = getattr(dodeca, name).__doc__
        assert doc and len(doc.strip()) > 20, name
