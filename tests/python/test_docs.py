"""The Python shown in README.md and docs/python_api.md, run: its output is what the pages say."""
import contextlib
import doctest
import io
import re

from conftest import SOURCE_DIR


def fenced_blocks(text, language):
    return re.findall(rf"```{language}\n(.*?)```", text, flags=re.S)


def test_readme_session():
    (session,) = fenced_blocks((SOURCE_DIR / "README.md").read_text(), "pycon")
    test = doctest.DocTestParser().get_doctest(session, {}, "README.md", "README.md", 0)
    assert len(test.examples) >= 6
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    out = io.StringIO()
    runner.run(test, out=out.write)
    assert runner.failures == 0, out.getvalue()


def test_python_api_minimal_example():
    text = (SOURCE_DIR / "docs" / "python_api.md").read_text()
    section = text.split("## A minimal example", 1)[1]
    (code,) = fenced_blocks(section.split("\nprints\n", 1)[0], "python")
    printed = fenced_blocks(section.split("\nprints\n", 1)[1], "")[0]
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "docs/python_api.md", "exec"), {})
    assert out.getvalue() == printed
