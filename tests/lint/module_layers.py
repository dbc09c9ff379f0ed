#!/usr/bin/env python3
"""Fails when an engine module includes a header of a module it does not link (likewise a server
layer, tauex_server_layer in server/CMakeLists.txt), or when the module graph of
docs/architecture.md is not the one engine/CMakeLists.txt declares.

    tests/lint/module_layers.py [REPO]            check
    tests/lint/module_layers.py --graph [REPO]    print the graph's edges as Mermaid lines

Reads every tauex_add_module(NAME ... DEPENDS ... [PRIVATE_DEPENDS ...]) of engine/CMakeLists.txt,
takes the transitive closure of its tauex::* dependencies, and checks each #include "tauex/M/..."
in engine/src/NAME/ and engine/include/tauex/NAME/ against it. Also fails on a dependency cycle.
The diagram's arrows ("a --> b" in the mermaid block of docs/architecture.md) must be the
transitive reduction of the declared links: each link, less those implied by a longer path.
Prints one line per offending include or arrow and exits 1.
"""
import pathlib
import re
import sys


def modules(cmake: str) -> dict:
    deps = {}
    for m in re.finditer(r"tauex_add_module\((\w+)(.*?)\)", cmake, re.S):
        name, body = m.group(1), m.group(2)
        deps[name] = set(re.findall(r"tauex::(\w+)", body))
    return deps


def closure(deps: dict) -> dict:
    out = {}

    def visit(name, path):
        if name in path:
            raise SystemExit("module_layers: dependency cycle: " + " -> ".join(path + [name]))
        if name in out:
            return out[name]
        reach = set()
        for d in deps.get(name, ()):
            reach |= {d} | visit(d, path + [name])
        out[name] = reach
        return reach

    for name in deps:
        visit(name, [])
    return out


def reduction(deps: dict, reach: dict) -> set:
    """The links a -> b not implied by a path a -> c -> ... -> b through another link."""
    edges = set()
    for a, ds in deps.items():
        for b in ds:
            if not any(b in reach.get(c, ()) for c in ds if c != b):
                edges.add((a, b))
    return edges


def diagram_edges(text: str) -> set:
    block = re.search(r"```mermaid\n(.*?)```", text, re.S)
    if not block:
        return set()
    edges = set()
    for line in block.group(1).splitlines():
        m = re.match(r"\s*(\w+)(?:\[.*\])?\s*-->\s*(\w+)\s*$", line)
        if m:
            edges.add((m.group(1), m.group(2)))
    return edges


def check_includes(repo, deps, reach, include, folders, message) -> int:
    """Prints and counts the includes of each unit's folders that name a unit it does not reach."""
    bad = 0
    for name in sorted(deps):
        allowed = reach[name] | {name}
        for top in folders(name):
            for f in sorted(top.rglob("*")) if top.is_dir() else []:
                if f.suffix not in (".cpp", ".hpp", ".h"):
                    continue
                for n, line in enumerate(f.read_text().splitlines(), 1):
                    m = include.match(line)
                    if m and m.group(1) in deps and m.group(1) not in allowed:
                        print(f"{f.relative_to(repo)}:{n}: " + message.format(name=name, other=m.group(1)))
                        bad += 1
    return bad


def main() -> int:
    args = [a for a in sys.argv[1:] if a != "--graph"]
    repo = pathlib.Path(args[0] if args else ".")
    deps = modules((repo / "engine/CMakeLists.txt").read_text())
    reach = closure(deps)
    edges = reduction(deps, reach)
    if "--graph" in sys.argv:
        for a, b in sorted(edges):
            print(f"  {a} --> {b}")
        return 0
    bad = check_includes(repo, deps, reach, re.compile(r'^\s*#\s*include\s+"tauex/(\w+)/'),
                         lambda name: [repo / "engine/src" / name, repo / "engine/include/tauex" / name],
                         "module {name} includes tauex/{other}/ but does not link tauex::{other}")
    # The server's layers: server/src/NAME/ includes only the layers tauex_server_NAME links.
    layers = {}
    server_cmake = (repo / "server/CMakeLists.txt").read_text()
    for m in re.finditer(r"tauex_server_layer\((\w+)(.*?)\)\n", server_cmake, re.S):
        layers[m.group(1)] = set(re.findall(r"tauex_server_(\w+)", m.group(2)))
    bad += check_includes(repo, layers, closure(layers), re.compile(r'^\s*#\s*include\s+"(\w+)/'),
                          lambda name: [repo / "server/src" / name],
                          "server layer {name} includes {other}/ but does not link "
                          "tauex_server_{other}")
    drawn = diagram_edges((repo / "docs/architecture.md").read_text())
    for a, b in sorted(edges - drawn):
        print(f"docs/architecture.md: the module graph lacks {a} --> {b} (engine/CMakeLists.txt)")
        bad += 1
    for a, b in sorted(drawn - edges):
        print(f"docs/architecture.md: the module graph draws {a} --> {b}, which engine/CMakeLists.txt "
              "does not declare (or a longer path implies)")
        bad += 1
    if bad:
        return 1
    print(f"{len(deps)} engine modules and {len(layers)} server layers include only what they "
          f"link; docs/architecture.md draws the modules' {len(edges)} links")
    return 0


if __name__ == "__main__":
    sys.exit(main())
