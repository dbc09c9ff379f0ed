#!/usr/bin/env python3
"""Fails when an engine module includes a header of a module it does not link (likewise a server
layer, tauex_server_layer in server/CMakeLists.txt), or when the module graph of
docs/architecture.md is not the one engine/CMakeLists.txt declares.

    tests/lint/module_layers.py [REPO]            check
    tests/lint/module_layers.py --write [REPO]    rewrite the module graph of docs/architecture.md

Reads every tauex_add_module(NAME ... DEPENDS ... [PRIVATE_DEPENDS ...]) of engine/CMakeLists.txt,
takes the transitive closure of its tauex::* dependencies, and checks each #include "tauex/M/..."
in engine/src/NAME/ and engine/include/tauex/NAME/ against it. Also fails on a dependency cycle.
The first mermaid block of docs/architecture.md is generated from the same file: a node per
module, labelled by the comment above its tauex_add_module ("# NAME: label", continued on "#  "
lines), and an arrow per link of the transitive reduction of the declared links (each link, less
those implied by a longer path); the check fails when the block is not the generated one.
Prints one line per offending include, and one for the diagram, and exits 1.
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


def labels(cmake: str) -> dict:
    out = {}
    for m in re.finditer(r"((?:^#.*\n)+)tauex_add_module\((\w+)", cmake, re.M):
        text = " ".join(line.lstrip("#").strip() for line in m.group(1).splitlines())
        if text.startswith(m.group(2) + ": "):
            out[m.group(2)] = text[len(m.group(2)) + 2:]
    return out


def mermaid(cmake: str, edges: set) -> str:
    """The module graph as a mermaid block body, modules in the order the file declares them."""
    names = list(modules(cmake))
    label = labels(cmake)
    lines = ["graph BT"]
    for name in names:
        node = f'{name}["{name}: {label[name]}"]' if name in label else name
        targets = sorted(b for a, b in edges if a == name)
        if not targets:
            lines.append(f"  {node}")
        for i, b in enumerate(targets):
            lines.append(f"  {node if i == 0 else name} --> {b}")
    return "\n".join(lines) + "\n"


MERMAID = re.compile(r"```mermaid\n(.*?)```", re.S)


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
    args = [a for a in sys.argv[1:] if a != "--write"]
    repo = pathlib.Path(args[0] if args else ".")
    cmake = (repo / "engine/CMakeLists.txt").read_text()
    deps = modules(cmake)
    reach = closure(deps)
    edges = reduction(deps, reach)
    doc = repo / "docs/architecture.md"
    text = doc.read_text()
    graph = mermaid(cmake, edges)
    if "--write" in sys.argv:
        doc.write_text(MERMAID.sub(lambda m: "```mermaid\n" + graph + "```", text, count=1))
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
    block = MERMAID.search(text)
    if not block or block.group(1) != graph:
        print("docs/architecture.md: the module graph is not the one engine/CMakeLists.txt declares "
              "(tests/lint/module_layers.py --write rewrites it)")
        bad += 1
    if bad:
        return 1
    print(f"{len(deps)} engine modules and {len(layers)} server layers include only what they "
          f"link; docs/architecture.md draws the modules' {len(edges)} links")
    return 0


if __name__ == "__main__":
    sys.exit(main())
