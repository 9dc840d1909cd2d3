#!/usr/bin/env python3
"""Checks that the namespaces of the library follow its folders (docs/architecture.md, "Namespaces").

For a file of module m (include/dodeca/<m>/ or src/<m>/), every `namespace dodeca::<a>[::<b>...]`
it opens has a = m, and b, when present, is the file's sub-folder (src/optimize/mip/ ->
optimize::mip) or `detail`; a file in the module's own folder does not open the namespace of one
of its sub-folders. `namespace dodeca {` holds the vocabulary: it is open to the top-level headers,
to the config module and to dynamics/vehicle_model; elsewhere it may only forward-declare
(`class Configuration;`). Nested unqualified namespaces (`namespace mip {`, `namespace {`) are the
enclosing namespace's business and not checked.

Prints one line per violation and exits 1 if there is any. `--self-test` runs the checker on a
small generated tree with known violations and checks it finds exactly those.
"""
import argparse
import pathlib
import re
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from check_module_graph import declared_modules, planted_violations_found, sources  # noqa: E402

OPEN = re.compile(r'^[ \t]*namespace[ \t]+(dodeca(?:::\w+)*)[ \t]*\{', re.M)
FORWARD_DECLARATION = re.compile(r'^\s*(?:class|struct|enum\s+class|enum)\s+\w+(?:\s*:\s*\w+)?\s*;\s*$')
# Files of the vocabulary every module speaks, declared in dodeca:: directly (module/stem).
VOCABULARY = {'dynamics/vehicle_model'}
VOCABULARY_MODULES = {'config'}


def strip_comments(text):
    text = re.sub(r'/\*.*?\*/', lambda m: re.sub(r'[^\n]', ' ', m.group(0)), text, flags=re.S)
    return re.sub(r'//[^\n]*', '', text)


def block_body(text, open_brace):
    """The text between the brace at `open_brace` and its match."""
    depth = 0
    for i in range(open_brace, len(text)):
        if text[i] == '{':
            depth += 1
        elif text[i] == '}':
            depth -= 1
            if depth == 0:
                return text[open_brace + 1:i]
    return text[open_brace + 1:]


class Checker:
    def __init__(self, root: pathlib.Path):
        self.root = root
        self.modules = declared_modules(root / 'CMakeLists.txt')
        self.violations = []

    def report(self, path, line, what):
        self.violations.append(f'{path.relative_to(self.root).as_posix()}:{line}: {what}')

    def check_file(self, path, module, subfolder, subfolders, vocabulary):
        text = strip_comments(path.read_text(encoding='utf-8', errors='replace'))
        for m in OPEN.finditer(text):
            line = text.count('\n', 0, m.start()) + 1
            parts = m.group(1).split('::')
            if len(parts) == 1:
                if vocabulary:
                    continue
                body = block_body(text, m.end() - 1)
                if all(FORWARD_DECLARATION.match(l) or not l.strip() for l in body.split('\n')):
                    continue
                self.report(path, line, f'declares in dodeca:: directly; a file of module {module} declares in '
                            f'dodeca::{module} (dodeca:: holds the vocabulary: config, dynamics/vehicle_model)')
                continue
            if module is None:
                if parts[1] in self.modules:
                    self.report(path, line, f'a top-level header opens namespace {m.group(1)} of a module')
                continue
            if parts[1] != module:
                self.report(path, line, f'opens namespace {m.group(1)} in the folder of module {module}')
            elif len(parts) > 2 and parts[2] != 'detail':
                if subfolder is not None and parts[2] != subfolder:
                    self.report(path, line, f'opens namespace {m.group(1)} in the folder {module}/{subfolder}/')
                elif subfolder is None and parts[2] in subfolders:
                    self.report(path, line, f'opens namespace {m.group(1)} of the folder {module}/{parts[2]}/ '
                                'outside it')

    def run(self):
        public = self.root / 'include' / 'dodeca'
        for h in sorted(public.glob('*.hpp')):
            self.check_file(h, None, None, set(), vocabulary=True)
        for module in self.modules:
            for base in (public / module, self.root / 'src' / module):
                subfolders = {p.name for p in base.iterdir() if p.is_dir()} if base.is_dir() else set()
                for f in sources(base):
                    rel = f.relative_to(base).parts
                    subfolder = rel[0] if len(rel) > 1 else None
                    vocabulary = module in VOCABULARY_MODULES or f'{module}/{f.stem}' in VOCABULARY
                    self.check_file(f, module, subfolder, subfolders, vocabulary)
        return self.violations


def self_test():
    files = {
        'CMakeLists.txt': 'dodeca_module(config DEPS)\ndodeca_module(dynamics DEPS dodeca_config)\n'
                          'dodeca_module(optimize DEPS dodeca_dynamics)\n',
        'include/dodeca/types.hpp': 'namespace dodeca {\nusing X = int;\n}\nnamespace dodeca::tol {}\n',
        'include/dodeca/status.hpp': 'namespace dodeca::optimize {}\n',                       # 1 top-level
        'include/dodeca/config/configuration.hpp': 'namespace dodeca {\nclass Configuration {};\n}\n',
        'include/dodeca/dynamics/vehicle_model.hpp': 'namespace dodeca {\nint dof();\n}\n',
        'include/dodeca/dynamics/pseudo_inverse.hpp': 'namespace dodeca::optimize {\nint p();\n}\n',  # 2 module
        'include/dodeca/optimize/scoring.hpp': 'namespace dodeca {\nclass Configuration;\nstruct B;\n}\n'
                                              'namespace dodeca::optimize {\nint s();\n}\n',
        'src/optimize/scoring.cpp': '// namespace dodeca::config { in a comment\n'
                                    'namespace dodeca {\nint leaked() { return 1; }\n}\n',  # 3 plain dodeca
        'src/optimize/mip/sites.cpp': 'namespace dodeca::optimize {\nnamespace mip {\n}\n}\n',
        'src/optimize/mip/rows.hpp': 'namespace dodeca::optimize::mip {}\nnamespace dodeca::optimize::detail {}\n',
        'src/optimize/search/chain.hpp': 'namespace dodeca::optimize::annealing {}\n',      # 4 other folder
        'src/optimize/stray.cpp': 'namespace dodeca::optimize::mip {}\n',                  # 5 part outside
        'src/optimize/detail.hpp': 'namespace dodeca::optimize::detail {}\n',
    }
    expected = ['include/dodeca/status.hpp:1', 'include/dodeca/dynamics/pseudo_inverse.hpp:1',
                'src/optimize/scoring.cpp:2', 'src/optimize/search/chain.hpp:1', 'src/optimize/stray.cpp:1']
    return planted_violations_found(files, expected, lambda root: Checker(root).run())


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--source', type=pathlib.Path, default=pathlib.Path(__file__).resolve().parents[2],
                    help='the dodeca source tree (default: the one holding this script)')
    ap.add_argument('--self-test', action='store_true', help='check the checker on a generated tree')
    args = ap.parse_args()
    if args.self_test:
        return self_test()
    violations = Checker(args.source).run()
    for v in violations:
        print(v)
    if violations:
        print(f'{len(violations)} namespace(s) that do not follow their folder (docs/architecture.md)')
        return 1
    print('namespaces: every module file declares its module\'s namespace, every part its folder\'s')
    return 0


if __name__ == '__main__':
    sys.exit(main())
