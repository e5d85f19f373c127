#!/usr/bin/env python3
"""Checks every #include of the project against the folder graph (docs/architecture.md).

Usage: check_layers.py LAYERS_TXT [ROOT]
       check_layers.py --dot LAYERS_TXT      the declared graph in Graphviz DOT (docs/architecture.md)

LAYERS_TXT is what cmake/labanseg_layers.cmake writes into the build folder (`NAME uses ...`,
`NAME dirs ...`, `NAME include_roots ...`, `NAME forbid ...`, one line each); ROOT is the source
tree (default: the current folder). A file belongs to the layer whose DIRS entry is the longest
prefix of its path; files in no layer (tests, tools) are not checked. A quoted include is
resolved next to the including file, then under every layer's include roots; it may name a file
of its own layer or of a layer its layer uses, directly or through others. Angle includes are
checked against the layer's FORBID patterns only.

Fails (exit 1), one line per finding, with FILE:LINE, when
  - an include points up the graph (the included layer uses the including one),
  - an include crosses it sideways (neither layer uses the other),
  - a layer includes a library it is forbidden to see,
  - the graph itself has a cycle or names a layer nobody declared.
Exit 2 on a usage or input error. Prints a one-line summary when everything holds.
"""
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^">]+)[">]')
SOURCE_SUFFIXES = ('.c', '.cc', '.cpp', '.h', '.hpp')


def read_layers(path):
    layers = {}
    order = []
    with open(path, encoding='utf-8') as f:
        for number, line in enumerate(f, 1):
            line = line.strip()
            if not line or line.startswith('#'):
                continue
            words = line.split()
            if len(words) < 2 or words[1] not in ('uses', 'dirs', 'include_roots', 'forbid'):
                raise ValueError(f'{path}:{number}: expected "NAME uses|dirs|include_roots|forbid ..."')
            name, field, values = words[0], words[1], words[2:]
            if name not in layers:
                layers[name] = {'uses': [], 'dirs': [], 'include_roots': [], 'forbid': []}
                order.append(name)
            layers[name][field] = values
    return layers, order


def graph_errors(layers):
    """Unknown layers and cycles in the declared graph."""
    errors = []
    for name, layer in layers.items():
        for used in layer['uses']:
            if used not in layers:
                errors.append(f'layer {name} uses {used}, which no CMakeLists declares')
    state = {}

    def visit(name, path):
        state[name] = 'open'
        for used in layers[name]['uses']:
            if used not in layers:
                continue
            if state.get(used) == 'open':
                cycle = path[path.index(used):] + [used]
                errors.append('the graph has a cycle: ' + ' -> '.join(cycle))
            elif used not in state:
                visit(used, path + [used])
        state[name] = 'done'

    for name in layers:
        if name not in state:
            visit(name, [name])
    return errors


def reachable(layers):
    """For each layer, every layer it may include: itself and what it uses, transitively."""
    closure = {}
    for name in layers:
        seen = {name}
        stack = [name]
        while stack:
            for used in layers[stack.pop()]['uses']:
                if used in layers and used not in seen:
                    seen.add(used)
                    stack.append(used)
        closure[name] = seen
    return closure


def layer_of(path, prefixes):
    best = None
    for prefix, name in prefixes:
        if path == prefix or path.startswith(prefix + '/'):
            if best is None or len(prefix) > len(best[0]):
                best = (prefix, name)
    return best[1] if best else None


def source_files(root, prefixes):
    for prefix, _ in prefixes:
        full = os.path.join(root, prefix)
        if os.path.isfile(full):
            yield prefix
            continue
        for folder, _, files in os.walk(full):
            for file in sorted(files):
                if file.endswith(SOURCE_SUFFIXES):
                    yield os.path.relpath(os.path.join(folder, file), root).replace(os.sep, '/')


def check(root, layers):
    errors = graph_errors(layers)
    if errors:
        return errors, 0, 0
    closure = reachable(layers)
    prefixes = [(d.rstrip('/'), name) for name, layer in layers.items() for d in layer['dirs']]
    roots = [r for layer in layers.values() for r in layer['include_roots']]
    forbid = {name: [re.compile(p) for p in layer['forbid']] for name, layer in layers.items()}
    files = sorted(set(source_files(root, prefixes)))
    includes = 0
    for path in files:
        own = layer_of(path, prefixes)
        with open(os.path.join(root, path), encoding='utf-8', errors='replace') as f:
            lines = f.read().split('\n')
        for number, line in enumerate(lines, 1):
            match = INCLUDE.match(line)
            if not match:
                continue
            includes += 1
            kind, name = match.groups()
            where = f'{path}:{number}'
            if kind == '<':
                for pattern in forbid[own]:
                    if pattern.search(name):
                        errors.append(f'{where}: layer {own} must not include <{name}> '
                                      f'(forbidden: {pattern.pattern})')
                continue
            candidates = [os.path.normpath(os.path.join(os.path.dirname(path), name))]
            candidates += [os.path.normpath(os.path.join(r, name)) for r in roots]
            target = next((c.replace(os.sep, '/') for c in candidates
                           if os.path.isfile(os.path.join(root, c))), None)
            if target is None:
                continue  # a generated or system header: not ours to place
            other = layer_of(target, prefixes)
            if other is None or other in closure[own]:
                continue
            if own in closure[other]:
                errors.append(f'{where}: "{name}" points up the graph: {own} is below {other} '
                              f'({other} uses {own}), so {own} may not include it')
            else:
                errors.append(f'{where}: "{name}" crosses the graph: {own} does not use {other} '
                              f'(add {other} to USES of {own} in CMake if it belongs below)')
    return errors, len(files), includes


def dot(layers, order):
    """The declared graph as DOT: an arrow from each layer to each layer it uses directly, less
    the arrows another path already implies (the transitive reduction), so the picture reads."""
    closure = reachable(layers)
    lines = ['digraph labanseg {',
             '  node [shape=box, style="rounded,filled", fillcolor="#eef3fb", '
             'fontname="DejaVu Sans"]; edge [color="#555555"];']
    for name in order:
        where = layers[name]['dirs'][0] if layers[name]['dirs'] else ''
        lines.append(f'  "{name}" [label="{name}\\n{where}", fontsize=11];')
    for name in order:
        for used in layers[name]['uses']:
            implied = any(used in closure[other] for other in layers[name]['uses'] if other != used)
            if not implied:
                lines.append(f'  "{name}" -> "{used}";')
    lines.append('}')
    return '\n'.join(lines)


def main(argv):
    if len(argv) == 3 and argv[1] == '--dot':
        layers, order = read_layers(argv[2])
        print(dot(layers, order))
        return 0
    if len(argv) not in (2, 3):
        print(__doc__.strip().split('\n\n')[1], file=sys.stderr)
        return 2
    root = argv[2] if len(argv) == 3 else '.'
    try:
        layers, order = read_layers(argv[1])
    except (OSError, ValueError) as error:
        print(f'check_layers: {error}', file=sys.stderr)
        return 2
    errors, files, includes = check(root, layers)
    for error in errors:
        print(error)
    if errors:
        print(f'check_layers: {len(errors)} include(s) break the folder graph (docs/architecture.md)')
        return 1
    print(f'check_layers: {includes} includes in {files} files keep to the graph of '
          f'{len(order)} layers ({", ".join(order)})')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
