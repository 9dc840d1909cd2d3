#!/usr/bin/env python3
"""Checks that no function of src/, apps/ or python/src/ is longer than a limit (120 lines by default).

A function's length is counted from the first line of its signature (a `template <...>` line
included) to the line of its closing brace, so its doc comment does not count and its blank lines
do. Every body is measured: free functions, member functions defined in a class body, lambdas.
Blocks of control statements (if, for, while, switch, try, catch, do, else) and the bodies of
namespaces, classes, structs, unions and enums are not functions.

Prints one line per function over the limit, longest first, and exits 1 if there is any;
otherwise prints the longest. `--self-test` checks the counting on a generated file.
"""
import argparse
import pathlib
import re
import sys
import tempfile

NOT_FUNCTION = re.compile(r'\b(namespace|class|struct|union|enum)\b')
CONTROL = re.compile(r'^\s*(\}\s*)?(if|for|while|switch|try|catch|do|else)\b')
HEAD_END = re.compile(r'[;{}]\s*$')


def blank_literals(text):
    """Comments, string and character literals replaced by spaces, line breaks kept."""
    out, i, n = [], 0, len(text)
    while i < n:
        if text.startswith('//', i):
            j = text.find('\n', i)
            j = n if j < 0 else j
        elif text.startswith('/*', i):
            j = text.find('*/', i + 2)
            j = n if j < 0 else j + 2
        elif text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == '_')):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if not m:
                out.append(text[i])
                i += 1
                continue
            end = text.find(')' + m.group(1) + '"', i)
            j = n if end < 0 else end + len(m.group(1)) + 2
        elif text[i] in '"\'':
            if text[i] == "'" and i > 0 and text[i - 1].isalnum():  # digit separator: 1'000
                out.append(text[i])
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != text[i] and text[j] != '\n':
                j += 2 if text[j] == '\\' else 1
            j = min(j + 1, n)
        else:
            out.append(text[i])
            i += 1
            continue
        out.append(re.sub(r'[^\n]', ' ', text[i:j]))
        i = j
    return ''.join(out)


def functions(text):
    """(first line, last line, signature) of every function body of a C++ source text, 1-based."""
    code = blank_literals(text).split('\n')
    raw = text.split('\n')
    found = []
    opened = []  # (row, column) of the braces not yet closed
    for row, line in enumerate(code):
        for col, ch in enumerate(line):
            if ch == '{':
                opened.append((row, col))
            elif ch == '}' and opened:
                open_row, open_col = opened.pop()
                first = open_row
                while first > 0 and code[first - 1].strip() and not HEAD_END.search(code[first - 1]) \
                        and not code[first - 1].lstrip().startswith('#'):
                    first -= 1
                head = ' '.join(code[first:open_row] + [code[open_row][:open_col]])
                if '(' not in head or CONTROL.match(head) or NOT_FUNCTION.search(head.split('(')[0]):
                    continue
                found.append((first + 1, row + 1, raw[first].strip()))
    return found


def check(files, limit, root):
    over, longest = [], None
    for f in files:
        for a, b, signature in functions(f.read_text(encoding='utf-8', errors='replace')):
            entry = (b - a + 1, f'{f.relative_to(root).as_posix()}:{a}-{b}', signature)
            if longest is None or entry[0] > longest[0]:
                longest = entry
            if entry[0] > limit:
                over.append(entry)
    return sorted(over, reverse=True), longest


def self_test():
    text = '\n'.join([
        'namespace dodeca::x {',                       # 1
        'namespace {',                                  # 2
        '/// doc',                                      # 3
        'template <int R>',                             # 4  f: 4-11 (8 lines)
        'int f(int a,',                                 # 5
        '      int b) {',                               # 6
        '  const char* s = "}";  // }',                 # 7
        '  for (int i = 0; i < a; ++i) {',              # 8
        '    b += i;',                                  # 9
        '  }',                                          # 10
        '  return b; }',                                # 11
        '}  // namespace',                              # 12
        'struct S {',                                   # 13
        '  int g() const {',                            # 14  g: 14-16
        '    return 1;',                                # 15
        '  }',                                          # 16
        '};',                                           # 17
        'int h() {',                                    # 18  h: 18-23
        '  auto l = [](int v) {',                       # 19  lambda: 19-21
        '    return v;',                                # 20
        '  };',                                         # 21
        '  return l(1);',                               # 22
        '}',                                            # 23
        '}  // namespace dodeca::x',                    # 24
    ])
    got = sorted((a, b) for a, b, _ in functions(text))
    expected = [(4, 11), (14, 16), (18, 23), (19, 21)]
    if got != expected:
        print(f'self-test failed: expected bodies {expected}, found {got}')
        return 1
    with tempfile.TemporaryDirectory() as tmp:
        f = pathlib.Path(tmp) / 'long.cpp'
        f.write_text('int long_one() {\n' + '  ++x;\n' * 119 + '}\nint short_one() {\n' + '  ++x;\n' * 118 + '}\n')
        over, _ = check([f], 120, pathlib.Path(tmp))
    if [e[1] for e in over] != ['long.cpp:1-121']:
        print(f'self-test failed: expected long.cpp:1-121 over 120 lines, found {over}')
        return 1
    print('self-test: function bodies found and measured as expected')
    return 0


# The library, the front ends (the CLI, dodeca-mpi) and the Python binding.
SOURCE_FOLDERS = ('src', 'apps', 'python/src')


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--source', type=pathlib.Path, default=pathlib.Path(__file__).resolve().parents[2],
                    help='the dodeca source tree (default: the one holding this script)')
    ap.add_argument('--max-lines', type=int, default=120)
    ap.add_argument('--self-test', action='store_true', help='check the counting on a generated file')
    args = ap.parse_args()
    if args.self_test:
        return self_test()
    files = sorted(p for folder in SOURCE_FOLDERS for p in (args.source / folder).rglob('*')
                   if p.suffix in ('.cpp', '.hpp'))
    over, longest = check(files, args.max_lines, args.source)
    for length, where, signature in over:
        print(f'{where}: {length} lines: {signature}')
    if over:
        print(f'{len(over)} function(s) over {args.max_lines} lines: split them into named steps')
        return 1
    if longest:
        print(f'longest function: {longest[0]} lines ({longest[1]}: {longest[2]}), limit {args.max_lines}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
