#!/usr/bin/env python3
"""Checks the includes of the source tree against the module graph of the top-level CMakeLists.txt.

The graph is read from the `dodeca_module(<m> DEPS dodeca_<d>...)` calls; a module may include the
public headers (include/dodeca/<d>/) of itself and of every module it depends on, directly or
transitively. The rules (docs/architecture.md, "Which module may call which"):

- src/<m>/ and include/dodeca/<m>/: `dodeca/<d>/...` only for d = m or a dependency of m.
- include/dodeca/*.hpp (types, status, tolerances, ...): allowed everywhere; they include only
  each other.
- tests/<m>/ (one executable that links dodeca_<m>): as src/<m>/.
- python/: api and what api depends on.
- apps/, bench/, examples/, and the tests that link every module (tests/cli/, tests/exports/,
  ...): any public header.
- Private headers (src/<m>/**/*.hpp) are included by src/<m>/ and tests/<m>/ only; an installed
  header includes no private one.
- Every `dodeca/...` include names a header that exists in include/.

Prints one line per violation and exits 1 if there is any. `--self-test` runs the checker on a
small generated tree with known violations and checks it finds exactly those.
"""
import argparse
import pathlib
import re
import sys
import tempfile

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)
MODULE_CALL = re.compile(r'dodeca_module\(\s*(\w+)((?:\s+\w+)*)\s*\)')
SOURCE_SUFFIXES = {'.cpp', '.hpp', '.h', '.cc'}


def declared_modules(cmakelists: pathlib.Path):
    """Module name -> set of direct dependencies, from the dodeca_module() calls, in order."""
    text = re.sub(r'#[^\n]*', '', cmakelists.read_text())
    graph = {}
    for name, args in MODULE_CALL.findall(text):
        words = args.split()
        if not words or words[0] != 'DEPS':
            raise SystemExit(f'{cmakelists}: dodeca_module({name} ...) without DEPS')
        deps = set()
        for w in words[1:]:
            if not w.startswith('dodeca_') or w[len('dodeca_'):] not in graph:
                raise SystemExit(f'{cmakelists}: dodeca_module({name}) depends on {w}, '
                                 'which is not a module declared before it')
            deps.add(w[len('dodeca_'):])
        graph[name] = deps
    if not graph:
        raise SystemExit(f'{cmakelists}: no dodeca_module() call found')
    return graph


def closure(graph):
    """Module -> itself and every module it depends on, transitively."""
    reach = {}
    for m in graph:  # declared in dependency order, so every dependency is already closed
        reach[m] = {m}.union(*(reach[d] for d in graph[m]))
    return reach


def sources(folder: pathlib.Path):
    if not folder.is_dir():
        return []
    return sorted(p for p in folder.rglob('*') if p.suffix in SOURCE_SUFFIXES and p.is_file())


class Checker:
    def __init__(self, root: pathlib.Path):
        self.root = root
        self.graph = declared_modules(root / 'CMakeLists.txt')
        self.reach = closure(self.graph)
        self.public = root / 'include' / 'dodeca'
        self.src = root / 'src'
        self.violations = []
        self.checked = 0

    def rel(self, p: pathlib.Path) -> str:
        return p.relative_to(self.root).as_posix()

    def report(self, path, line, what):
        self.violations.append(f'{self.rel(path)}:{line}: {what}')

    def private_owner(self, target: pathlib.Path):
        """The module whose src/ folder holds `target`, or None if it is not a private header."""
        try:
            parts = target.resolve().relative_to(self.src.resolve()).parts
        except ValueError:
            return None
        return parts[0] if len(parts) > 1 else None

    def check_file(self, path: pathlib.Path, allowed, private_of, search_dirs=()):
        """`allowed`: modules whose public headers `path` may include (None: all);
        `private_of`: the module whose private headers it may include (None: none)."""
        text = path.read_text(encoding='utf-8', errors='replace')
        for m in INCLUDE.finditer(text):
            line = text.count('\n', 0, m.start()) + 1
            delim, name = m.group(1), m.group(2)
            self.checked += 1
            if name.startswith('dodeca/'):
                self.check_public(path, line, name, allowed)
            elif delim == '"':
                for base in (path.parent, *search_dirs):
                    target = base / name
                    if target.is_file():
                        owner = self.private_owner(target)
                        if owner is not None and owner != private_of:
                            self.report(path, line, f'includes "{name}", a private header of module {owner}'
                                        + ('' if private_of is None else f' (this file belongs to {private_of})'))
                        break

    def check_public(self, path, line, name, allowed):
        if not (self.root / 'include' / name).is_file():
            self.report(path, line, f'includes "{name}", which is not a header of include/')
            return
        parts = pathlib.PurePosixPath(name).parts
        if len(parts) == 2:
            return  # include/dodeca/*.hpp: allowed everywhere
        module = parts[1]
        if module not in self.graph:
            self.report(path, line, f'includes "{name}" of include/dodeca/{module}/, which is not a declared module')
        elif allowed is not None and module not in allowed:
            self.report(path, line, f'includes "{name}": module {module} is not among the allowed '
                        f'{{{", ".join(sorted(allowed))}}}')

    def run(self):
        # Top-level headers: each other only.
        for h in sorted(self.public.glob('*.hpp')):
            self.check_file(h, allowed=set(), private_of=None)
        for folder in sorted(p for p in self.public.iterdir() if p.is_dir()):
            if folder.name not in self.graph:
                self.report(folder, 0, 'public headers of a module no dodeca_module() call declares')
        for folder in sorted(p for p in self.src.iterdir() if p.is_dir()):
            if folder.name not in self.graph:
                self.report(folder, 0, 'sources of a module no dodeca_module() call declares')
        for m in self.graph:
            for f in sources(self.public / m):
                self.check_file(f, self.reach[m], private_of=None)
            for f in sources(self.src / m):
                self.check_file(f, self.reach[m], private_of=m)
        tests = self.root / 'tests'
        for folder in sorted(p for p in tests.iterdir() if p.is_dir()) if tests.is_dir() else []:
            if folder.name in self.graph:
                for f in sources(folder):
                    self.check_file(f, self.reach[folder.name], private_of=folder.name, search_dirs=(self.src,))
            else:
                for f in sources(folder):
                    self.check_file(f, None, private_of=None, search_dirs=(self.src,))
        if 'api' in self.reach:
            for f in sources(self.root / 'python'):
                self.check_file(f, self.reach['api'], private_of=None)
        for front in ('apps', 'bench', 'examples'):
            for f in sources(self.root / front):
                self.check_file(f, None, private_of=None, search_dirs=(self.root / 'apps' / 'dodeca',))
        return self.violations


def planted_violations_found(files, expected, run):
    """Writes `files` ({path: text}) into a temporary tree and runs `run(root)`, which returns the
    violations found as "path:line: why"; 0 if they are exactly at `expected` ("path:line"), else 1.
    The self-test of every checker of this folder that reads a source tree."""
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        for name, content in files.items():
            (root / name).parent.mkdir(parents=True, exist_ok=True)
            (root / name).write_text(content)
        found = run(root)
    where = sorted(v.split(': ', 1)[0] for v in found)
    if where != sorted(expected):
        print('self-test failed: expected violations at', sorted(expected), 'found:', *found, sep='\n  ')
        return 1
    print(f'self-test: the {len(expected)} planted violations found, nothing else')
    return 0


def self_test():
    """A tree of three modules with one violation of each kind; the checker must find exactly them."""
    files = {
        'CMakeLists.txt': 'dodeca_module(a DEPS)\ndodeca_module(b DEPS dodeca_a)\n'
                          '# dodeca_module(commented DEPS)\ndodeca_module(c DEPS dodeca_b)\n',
        'include/dodeca/types.hpp': '#pragma once\n#include <vector>\n',
        'include/dodeca/status.hpp': '#pragma once\n#include "dodeca/a/x.hpp"\n',           # 1 top-level
        'include/dodeca/a/x.hpp': '#pragma once\n#include "dodeca/types.hpp"\n',
        'include/dodeca/b/y.hpp': '#pragma once\n#include "dodeca/a/x.hpp"\n',
        'include/dodeca/c/z.hpp': '#pragma once\n#include "dodeca/a/x.hpp"\n'              # transitive: ok
                                  '#include "../../../src/c/secret.hpp"\n',                  # 2 private
        'src/a/x.cpp': '#include "dodeca/a/x.hpp"\n#include "dodeca/b/y.hpp"\n',             # 3 upwards
        'src/b/y.cpp': '#include "dodeca/b/y.hpp"\n#include "own.hpp"\n'
                       '#include "../c/secret.hpp"\n'                                         # 4 other's private
                       '#include "dodeca/b/missing.hpp"\n',                                   # 5 missing
        'src/b/own.hpp': '#pragma once\n',
        'src/c/z.cpp': '#include "dodeca/c/z.hpp"\n#include "secret.hpp"\n#include "dodeca/types.hpp"\n',
        'src/c/secret.hpp': '#pragma once\n',
        'tests/a/x_test.cpp': '#include "dodeca/c/z.hpp"\n',                                  # 6 test upwards
        'tests/c/z_test.cpp': '#include "c/secret.hpp"\n#include "dodeca/a/x.hpp"\n',
        'tests/cli/cli_test.cpp': '#include "dodeca/c/z.hpp"\n#include "b/own.hpp"\n',        # 7 private
        'apps/tool/main.cpp': '#include "dodeca/c/z.hpp"\n',
    }
    expected = [
        'include/dodeca/status.hpp:2', 'include/dodeca/c/z.hpp:3', 'src/a/x.cpp:2', 'src/b/y.cpp:3',
        'src/b/y.cpp:4', 'tests/a/x_test.cpp:1', 'tests/cli/cli_test.cpp:2',
    ]
    return planted_violations_found(files, expected, lambda root: Checker(root).run())


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--source', type=pathlib.Path, default=pathlib.Path(__file__).resolve().parents[2],
                    help='the dodeca source tree (default: the one holding this script)')
    ap.add_argument('--self-test', action='store_true', help='check the checker on a generated tree')
    args = ap.parse_args()
    if args.self_test:
        return self_test()
    checker = Checker(args.source)
    violations = checker.run()
    for v in violations:
        print(v)
    if violations:
        print(f'{len(violations)} include(s) the module graph of CMakeLists.txt does not allow '
              '(docs/architecture.md)')
        return 1
    edges = sum(len(d) for d in checker.graph.values())
    print(f'module graph: {len(checker.graph)} modules, {edges} declared dependencies; '
          f'{checker.checked} includes checked, every one allowed')
    return 0


if __name__ == '__main__':
    sys.exit(main())
