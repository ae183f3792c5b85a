#!/usr/bin/env python3
"""The layering the libraries must keep, checked on a build's own target graph.

    pipeline -> format <- runtime; runtime never links Embree or OpenSubdiv

Rules, each over everything a library links, directly or through what it links:
  - a format library links no pipeline and no runtime target;
  - a runtime library links no pipeline target, no Embree and no OpenSubdiv;
  - a pipeline library links no runtime target.

The graph is the file cmake writes at the end of the configuration (tests/layering/
target_graph.cmake): one line per target, "name|layer|direct items|interface items". A library
links its direct items and, through every target it reaches, that target's interface items
(what CMake puts on the link line). Exit status 1 and one line per violation, naming the path
from the library to the offending target, when a rule is broken.

    check_layering.py GRAPH_FILE
"""
import re
import sys
from collections import deque

# Names that stand for Embree or OpenSubdiv, whether an imported target or a library file.
FORBIDDEN_IN_RUNTIME = re.compile(r"embree|opensubdiv|(^|[/:_-])osd|libosd", re.IGNORECASE)

# layer of the library -> layers of targets it must not reach
FORBIDDEN_LAYERS = {
    "format": {"pipeline", "runtime"},
    "runtime": {"pipeline"},
    "pipeline": {"runtime"},
}


class Target:
    def __init__(self, name, layer, direct, interface):
        self.name, self.layer, self.direct, self.interface = name, layer, direct, interface


def parse_graph(text):
    """Targets by name from the graph file's text."""
    targets = {}
    for number, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        fields = line.split("|")
        if len(fields) != 4:
            raise ValueError(f"line {number}: expected name|layer|direct|interface: {line!r}")
        name, layer, direct, interface = fields
        split = lambda items: [i for i in items.split(";") if i]
        targets[name] = Target(name, layer, split(direct), split(interface))
    return targets


def link_paths(targets, library):
    """Every item the library links, each with the shortest path that brings it in."""
    start = targets[library]
    paths = {}
    queue = deque()
    for item in start.direct + start.interface:
        if item not in paths:
            paths[item] = [library, item]
            queue.append(item)
    while queue:
        item = queue.popleft()
        target = targets.get(item)
        if target is None:
            continue
        for next_item in target.interface:
            if next_item not in paths and next_item != library:
                paths[next_item] = paths[item] + [next_item]
                queue.append(next_item)
    return paths


def is_library(target):
    return target.layer in FORBIDDEN_LAYERS


def violations(targets):
    """One message per (library, offending item)."""
    found = []
    for name in sorted(targets):
        library = targets[name]
        if not is_library(library):
            continue
        forbidden = FORBIDDEN_LAYERS[library.layer]
        for item, path in sorted(link_paths(targets, name).items()):
            reached = targets.get(item)
            why = None
            if reached is not None and reached.layer in forbidden:
                why = f"a {library.layer} library links the {reached.layer} target {item}"
            elif library.layer == "runtime" and FORBIDDEN_IN_RUNTIME.search(item):
                why = f"a runtime library links {item} (no Embree or OpenSubdiv in runtime/)"
            if why:
                found.append(f"{name}: {why}: {' -> '.join(path)}")
    return found


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[-1].strip(), file=sys.stderr)
        return 2
    with open(argv[1], encoding="utf-8") as f:
        targets = parse_graph(f.read())
    libraries = [t for t in targets.values() if is_library(t)]
    found = violations(targets)
    for line in found:
        print(line)
    counts = {layer: sum(t.layer == layer for t in libraries) for layer in FORBIDDEN_LAYERS}
    summary = ", ".join(f"{n} {layer}" for layer, n in counts.items())
    if found:
        print(f"layering: {len(found)} violations among {summary} targets")
        return 1
    print(f"layering: no violations among {summary} targets ({len(targets)} in the graph)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
