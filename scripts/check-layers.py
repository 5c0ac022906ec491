#!/usr/bin/python3
"""Checks saco's layers (the ctest test layers_no_upward_includes).

The layer table is the comment block in CMakeLists.txt after "Layer table", up to the first
line that is not a row: one layer a row, lowest first, with its folders and the layers it may
use (each of those may use its own in turn). The check fails, printing file:line and the
include, on
  - an include (quoted or <saco/...>) of a file in a layer the including file's layer may not use;
  - a source or header under src/ or include/ in no layer's folder (a new folder gets a row);
and, printing CMakeLists.txt:line, on a layer target (saco_layer_<name>) that links one its
layer may not use.

    scripts/check-layers.py [SOURCE_DIR]
"""

import os
import re
import sys

TABLE_START = "Layer table"
ROW = re.compile(r"^#\s{2,}([a-z]+)\s+(.*?)\s*:\s*(.*?)\s*$")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^">]+)[">]')
SOURCE_SUFFIXES = (".cpp", ".hpp", ".h", ".cc", ".hh", ".ipp", ".inc")
SCANNED = ("src", "include", "apps", "python/src", "bench", "fuzz", "tests")


def read_table(cmake_file):
    """Returns [(layer, [folders], [uses])] in table order."""
    rows = []
    with open(cmake_file, encoding="utf-8") as f:
        lines = f.read().splitlines()
    try:
        start = next(i for i, line in enumerate(lines) if line.startswith("#") and TABLE_START in line)
    except StopIteration:
        sys.exit(f"{cmake_file}: no '{TABLE_START}' comment block")
    for line in lines[start + 1:]:
        if line.strip() in ("#", ""):
            if rows:
                break
            continue
        m = ROW.match(line)
        if not m:
            if rows:
                break
            continue  # the table's heading lines
        if m.group(1) != "layer":  # the heading row
            rows.append((m.group(1), m.group(2).split(), m.group(3).split()))
    if not rows:
        sys.exit(f"{cmake_file}: the layer table has no rows")
    return rows


def closures(rows):
    """Each layer's allowed layers: itself and, transitively, what it may use. A layer may only
    use layers listed above it, so the order is a total order of a DAG."""
    allowed = {}
    for name, _, uses in rows:
        for u in uses:
            if u not in allowed:
                sys.exit(f"layer table: {name} uses {u}, which is not a layer above it")
        allowed[name] = {name}.union(*(allowed[u] for u in uses))
    return allowed


def layer_of(path, folders):
    """The layer of a file (relative to the source dir): the row with the longest folder that
    contains it."""
    best, best_len = None, -1
    for folder, name in folders:
        if (path == folder or path.startswith(folder + "/")) and len(folder) > best_len:
            best, best_len = name, len(folder)
    return best


def resolve(root, including, kind, target):
    """The included file relative to root, or None (a system or generated header)."""
    candidates = []
    if kind == '"':
        candidates.append(os.path.join(os.path.dirname(including), target))
    candidates += [os.path.join("include", target), os.path.join("src", target)]
    for c in candidates:
        c = os.path.normpath(c)
        if os.path.isfile(os.path.join(root, c)):
            return c
    return None


def check_includes(root, folders, allowed):
    problems = []
    for top in SCANNED:
        for dirpath, dirnames, filenames in os.walk(os.path.join(root, top)):
            dirnames.sort()
            for fn in sorted(filenames):
                if not fn.endswith(SOURCE_SUFFIXES):
                    continue
                path = os.path.relpath(os.path.join(dirpath, fn), root)
                layer = layer_of(path, folders)
                if layer is None:
                    if top in ("src", "include"):
                        problems.append(f"{path}:1: in no layer (add its folder to the layer "
                                        "table in CMakeLists.txt)")
                    continue
                with open(os.path.join(root, path), encoding="utf-8", errors="replace") as f:
                    for lineno, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        target = resolve(root, path, m.group(1), m.group(2))
                        if target is None:
                            continue
                        to = layer_of(target, folders)
                        if to is None or to in allowed[layer]:
                            continue
                        problems.append(f"{path}:{lineno}: {layer} includes {to}: {line.strip()}")
    return problems


def check_links(cmake_file, rows, allowed):
    """Layer targets linking a layer their row does not allow: in saco_layer(<name> ...) and
    target_link_libraries(saco_layer_<name> ...) calls."""
    problems = []
    layers = {name for name, _, _ in rows}
    with open(cmake_file, encoding="utf-8") as f:
        text = f.read()
    call = re.compile(r"(saco_layer|target_link_libraries)\(\s*(?:saco_layer_)?([a-z]+)\b([^)]*)\)")
    for m in call.finditer(text):
        fn, name, args = m.group(1), m.group(2), m.group(3)
        if fn == "target_link_libraries" and not text[m.start():m.end()].startswith(
                "target_link_libraries(saco_layer_"):
            continue
        if name not in layers:
            continue
        lineno = text.count("\n", 0, m.start()) + 1
        for used in re.findall(r"\bsaco_layer_([a-z]+)\b", args):
            if used not in allowed[name]:
                problems.append(f"CMakeLists.txt:{lineno}: layer {name} links {used}, "
                                "above it in the layer table")
    return problems


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else
                           os.path.join(os.path.dirname(__file__), ".."))
    cmake_file = os.path.join(root, "CMakeLists.txt")
    rows = read_table(cmake_file)
    allowed = closures(rows)
    folders = [(folder.rstrip("/"), name) for name, fs, _ in rows for folder in fs]
    problems = check_includes(root, folders, allowed) + check_links(cmake_file, rows, allowed)
    for p in problems:
        print(p)
    print(f"{len(problems)} upward includes or links ({len(rows)} layers, lowest first: "
          f"{', '.join(name for name, _, _ in rows)})")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
