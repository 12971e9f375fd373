#!/usr/bin/env python3
"""Fails when a module includes a module it may not, or an installed header includes a third-party one.

Usage: check_module_graph.py GRAPH ROOT
  GRAPH  docs/architecture.md: the table after the line "<!-- module graph -->" lists, per module, the
         modules it may include ("all", or "-" for none).
  ROOT   the source tree to scan: each top-level folder named in the table is a module; a source file's
         #include <holoplan/X/...> or "holoplan/X/..." must name itself or an allowed module X.
Also: no header under ROOT/*/include/ includes OMPL, Ipopt, FCL or OctoMap (they stay in the .cpp files).
Prints one line per violation (file:line: what) and exits 1 if there is any, 2 on an unreadable graph.
"""
import os
import pathlib
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]holoplan/([A-Za-z0-9_]+)/')
THIRD_PARTY = re.compile(r'^\s*#\s*include\s*[<"](ompl/|fcl/|octomap/|coin-or/|coin/|Ip[A-Z][A-Za-z]*\.h)')
SOURCE_SUFFIXES = {".cpp", ".hpp", ".h", ".cc", ".hh", ".ipp", ".in"}
MARKER = "<!-- module graph -->"


def read_graph(path):
    """{module: set of allowed modules or None for all}, from the markdown table after MARKER."""
    lines = pathlib.Path(path).read_text(encoding="utf-8").splitlines()
    if MARKER not in lines:
        raise ValueError(f"{path}: no line '{MARKER}'")
    graph = {}
    for line in lines[lines.index(MARKER) + 1:]:
        if not line.strip():
            if graph:
                break
            continue
        cells = [c.strip().strip("`") for c in line.strip().strip("|").split("|")]
        if len(cells) < 2 or set(cells[0]) <= set("-: ") or cells[0] == "module":
            continue
        module, allowed = cells[0].rstrip("/"), cells[1]
        graph[module] = None if allowed == "all" else {m.strip().strip("`").rstrip("/")
                                                       for m in allowed.split(",") if m.strip() not in ("", "-")}
    if not graph:
        raise ValueError(f"{path}: the table after '{MARKER}' is empty")
    return graph


def module_of(path, graph):
    """The module a file belongs to: its top-level folder when the graph names it ("apps/holoplan/x.cpp" -> apps)."""
    return path.parts[0] if path.parts and path.parts[0] in graph else None


def source_files(root, graph):
    """Source files under the modules' folders (build folders and .git are never entered)."""
    for top in sorted(graph):
        for folder, dirs, files in os.walk(root / top):
            dirs[:] = sorted(d for d in dirs if not d.startswith((".", "build")))
            for name in sorted(files):
                if pathlib.Path(name).suffix in SOURCE_SUFFIXES:
                    yield pathlib.Path(folder) / name


def check(root, graph):
    problems = []
    for file in source_files(root, graph):
        rel = file.relative_to(root)
        module = module_of(rel, graph)
        if module is None:
            continue
        allowed = graph[module]
        installed = len(rel.parts) > 2 and rel.parts[1] == "include"
        for number, line in enumerate(file.read_text(encoding="utf-8", errors="replace").splitlines(), 1):
            m = INCLUDE.match(line)
            if m and allowed is not None:
                target = m.group(1)
                if target != module and target not in allowed:
                    problems.append(f"{rel}:{number}: {module} may not include {target} "
                                    f"(allowed: {', '.join(sorted(allowed)) or 'none'})")
            if installed and THIRD_PARTY.match(line):
                problems.append(f"{rel}:{number}: installed header includes a third-party header: {line.strip()}")
    return problems


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    try:
        graph = read_graph(argv[1])
    except (OSError, ValueError) as e:
        print(f"check_module_graph: {e}", file=sys.stderr)
        return 2
    problems = check(pathlib.Path(argv[2]), graph)
    for p in problems:
        print(p)
    if not problems:
        print(f"module graph holds ({len(graph)} modules)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
