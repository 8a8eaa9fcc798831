#!/usr/bin/env python3
"""The structure doc/design.md promises, checked on the source tree.

1. Layers: every `#include <vbe/MODULE/...>` under src/ and include/ points
   to the including file's own module or to one below it in the layer
   table of doc/design.md (section "## Layers").
2. Sizes: no function in src/ longer than --max-function-lines and no file
   in src/ or include/ longer than --max-file-lines, except those listed
   with a reason in doc/design.md (section "## Long functions and files").

Each violation is printed as one line naming the file (and the include or
the function); the exit code is 1 if there is any. Standard library only.
"""

import argparse
import pathlib
import re
import sys

INCLUDE = re.compile(r'^[ \t]*#[ \t]*include[ \t]*<vbe/([^/>]+)/[^>]*>', re.M)


def markdown_section(text, heading):
    """The lines of the '## heading' section of a markdown text."""
    lines, inside = [], False
    for line in text.splitlines():
        if line.startswith('## '):
            inside = line[3:].strip().lower() == heading.lower()
            continue
        if inside:
            lines.append(line)
    return lines


def table_rows(lines):
    """The cells of each body row of the first markdown table in lines."""
    rows = [l for l in lines if l.strip().startswith('|')]
    cells = [[c.strip().strip('`') for c in r.strip().strip('|').split('|')]
             for r in rows]
    return [c for c in cells[2:]]  # header and separator dropped


def layer_order(design_text):
    """{module: layer number} from the table 'layer | module | ...'."""
    rows = table_rows(markdown_section(design_text, 'Layers'))
    if not rows:
        sys.exit('doc/design.md: no table in section "## Layers"')
    return {row[1]: int(row[0]) for row in rows}


def allowed_long(design_text):
    """Names (functions or files) excused from the size limits."""
    rows = table_rows(markdown_section(design_text, 'Long functions and files'))
    return {row[0] for row in rows if row and row[0]}


def module_of(path, root):
    """The module of a source file: src/M/... or include/vbe/M/..."""
    parts = path.relative_to(root).parts
    return parts[2] if parts[0] == 'include' else parts[1]


def layer_violations(root, layers):
    found = []
    for top in ('src', 'include/vbe'):
        for path in sorted((root / top).rglob('*')):
            if path.suffix not in ('.h', '.cc'):
                continue
            module = module_of(path, root)
            rel = path.relative_to(root)
            if module not in layers:
                found.append(f'{rel}: module "{module}" is not in the layer '
                             'table of doc/design.md')
                continue
            text = path.read_text()
            for match in INCLUDE.finditer(text):
                target = match.group(1)
                line = text.count('\n', 0, match.start()) + 1
                if target not in layers:
                    found.append(f'{rel}:{line}: includes <vbe/{target}/...>, '
                                 'a module not in the layer table')
                elif layers[target] > layers[module]:
                    found.append(
                        f'{rel}:{line}: {match.group(0).strip()} goes up from '
                        f'{module} (layer {layers[module]}) to {target} '
                        f'(layer {layers[target]})')
    return found


def strip_comments_and_strings(text):
    """Comments, string and character literals blanked, lines kept."""
    pattern = re.compile(
        r'^[ \t]*#[^\n]*|//[^\n]*|/\*.*?\*/|R"(?P<d>[^(\s]*)\(.*?\)(?P=d)"'
        r"|\"(?:\\.|[^\"\\\n])*\"|'(?:\\.|[^'\\\n])*'", re.S | re.M)
    return pattern.sub(lambda m: re.sub(r'[^\n]', ' ', m.group(0)), text)


SCOPE = re.compile(r'\b(namespace|class|struct|union|enum)\b')


def function_name(header):
    """The qualified name before the parameter list of a definition."""
    depth, end = 0, None
    for i in range(len(header) - 1, -1, -1):
        if header[i] == ')':
            depth += 1
        elif header[i] == '(':
            depth -= 1
            if depth == 0:
                end = i
    if end is None:
        return None
    name = header[:end]
    while re.search(r'<[^<>]*>', name):  # template arguments dropped
        name = re.sub(r'<[^<>]*>', '', name)
    words = re.findall(r'[~\w:]+', name)
    return words[-1] if words else None


def functions(text):
    """(name, first line, last line) of each function body at namespace or
    class scope; lambdas and blocks inside a body belong to it."""
    code = strip_comments_and_strings(text)
    found, scopes, header_start = [], [], 0
    i = 0
    while i < len(code):
        c = code[i]
        if c in ';}':
            if c == '}' and scopes:
                scopes.pop()
            header_start = i + 1
        elif c == '{':
            header = code[header_start:i]
            is_function = (')' in header and not SCOPE.search(header.split('(')[0])
                           and not re.search(r'=\s*$', header))
            if is_function and re.search(r'\)\s*:', header) and \
                    re.search(r'[\w>]\s*$', header):
                i = matching_brace(code, i)  # a member's brace initializer
                i += 1
                continue
            if is_function:
                end = matching_brace(code, i)
                name = function_name(' '.join(header.split())) or '?'
                first = code.count('\n', 0, header_start +
                                   len(header) - len(header.lstrip())) + 1
                found.append((name, first, code.count('\n', 0, end) + 1))
                i, header_start = end + 1, end + 1
                continue
            scopes.append(header)
            header_start = i + 1
        i += 1
    return found


def matching_brace(code, open_index):
    depth = 0
    for j in range(open_index, len(code)):
        if code[j] == '{':
            depth += 1
        elif code[j] == '}':
            depth -= 1
            if depth == 0:
                return j
    return len(code) - 1


def size_violations(root, max_function, max_file, excused):
    found = []
    for top in ('src', 'include/vbe'):
        for path in sorted((root / top).rglob('*')):
            if path.suffix not in ('.h', '.cc'):
                continue
            rel = str(path.relative_to(root))
            text = path.read_text()
            n_lines = text.count('\n')
            if n_lines > max_file and rel not in excused:
                found.append(f'{rel}: {n_lines} lines, more than {max_file}')
            if top != 'src':
                continue
            for name, first, last in functions(text):
                length = last - first + 1
                if length > max_function and name not in excused:
                    found.append(f'{rel}:{first}: function {name} has '
                                 f'{length} lines, more than {max_function}')
    return found


def self_test():
    """The checker must catch a wrong include and a long function in a
    tree made for it, or its silence on the real tree would mean nothing."""
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        (root / 'doc').mkdir()
        (root / 'doc' / 'design.md').write_text(
            '## Layers\n\n| layer | module |\n|---|---|\n| 0 | base |\n'
            '| 1 | fem |\n\n## Long functions and files\n\n| name | why |\n'
            '|---|---|\n| excused | a reason |\n')
        for d in ('src/base', 'src/fem', 'include/vbe/base'):
            (root / d).mkdir(parents=True)
        (root / 'src/base/up.cc').write_text(
            '#include <vbe/base/ok.h>\n#include <vbe/fem/mesh.h>\n')
        body = 'int\nlong_one()\n{\n' + '  f();\n' * 80 + '}\n'
        excused = body.replace('long_one', 'excused')
        short = 'namespace x {\nstruct S { S() : a{1} {} int a; };\n' \
                'int\nshort_one(int b)\n{\n  return b;\n}\n}\n'
        (root / 'src/fem/sizes.cc').write_text(
            '#include <vbe/base/ok.h>\n' + body + excused + short)
        design = (root / 'doc' / 'design.md').read_text()
        layers = layer_violations(root, layer_order(design))
        sizes = size_violations(root, 80, 800, allowed_long(design))
    expected_layers = ['src/base/up.cc:2: #include <vbe/fem/mesh.h> goes up '
                       'from base (layer 0) to fem (layer 1)']
    expected_sizes = ['src/fem/sizes.cc:2: function long_one has 84 lines, '
                      'more than 80']
    if layers != expected_layers or sizes != expected_sizes:
        sys.exit(f'self-test of the checker failed: {layers} {sizes}')


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--root', default=pathlib.Path(__file__).resolve()
                        .parents[2], type=pathlib.Path)
    parser.add_argument('--max-function-lines', type=int, default=80)
    parser.add_argument('--max-file-lines', type=int, default=800)
    parser.add_argument('--list-functions', action='store_true',
                        help='print every function of src/ with its length')
    args = parser.parse_args()
    root = args.root.resolve()
    design = (root / 'doc' / 'design.md').read_text()

    if args.list_functions:
        for path in sorted((root / 'src').rglob('*.cc')):
            for name, first, last in functions(path.read_text()):
                print(f'{last - first + 1:5d} {path.relative_to(root)}:{first} {name}')
        return 0

    self_test()
    problems = layer_violations(root, layer_order(design))
    problems += size_violations(root, args.max_function_lines,
                                args.max_file_lines, allowed_long(design))
    for p in problems:
        print(p)
    if problems:
        print(f'{len(problems)} structure violations (doc/design.md, '
              'sections "Layers" and "Long functions and files")')
        return 1
    print('structure: every include points down the layers; sizes within limits')
    return 0


if __name__ == '__main__':
    sys.exit(main())
