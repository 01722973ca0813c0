#!/usr/bin/env python3
"""The include graph of quadsim's sources, by layer, with its cycles and its
upward includes.

Usage: scripts/include_graph.py [SOURCE_DIR] [--json] [--allow MODULE ...]

A module is a header and its .cc (app/sweep/sweep_run.h + app/sweep/sweep_run.cc); an edge
A -> B says some file of A includes a header of B. Layers, bottom up:

  include/quadsim   the public API's vocabulary (its headers include only each other)
  core              the shared vocabulary
  sim, controllers  the simulator and the controllers (never each other)
  app               the application, in rooms (app/README.md), bottom up:
    app/outputs       checked files, the CSV log, the summary type
    app/render        the off-screen renderer and video
    app/config        the config structs, their YAML reading and checks, data paths
    app/report, app/plant   the run report; the plant, sensors and estimator (apart)
    app/run           one run's shared pieces: out directory, provenance, outcome
    app/scenarios     the scenario kinds, their evaluators, logs and summary keys
    app/simulation    the steppable quadsim::Simulation and the figure strips
    app/sweep         studies: the plan, the backends, aggregation, the sweep report
    app/bench         the benchmark programs
    app/cli           the command line; then app/main.cc
  app/python        the Python module

A file may include its own layer and those below. Exit 1 when an upward
include exists or a module cycle that contains none of the --allow modules
(the known cycles, while they last), else 0; the listing says which.
"""
import json
import os
import re
import sys

LAYERS = [("include", 0), ("core", 1), ("sim", 2), ("controllers", 2), ("app/python", 4),
          ("app/outputs", 3.0), ("app/render", 3.1), ("app/config", 3.2), ("app/report", 3.3), ("app/plant", 3.3),
          ("app/run", 3.4), ("app/scenarios", 3.5), ("app/simulation", 3.6), ("app/sweep", 3.7), ("app/bench", 3.8),
          ("app/cli", 3.9), ("app", 3.95)]
# Layers of the same level that may not include each other, like sim and controllers.
APART = [{"sim", "controllers"}, {"app/report", "app/plant"}]
SOURCE_DIRS = ["include", "core", "sim", "controllers", "app"]
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def layer_of(path):
    for prefix, level in LAYERS:
        if path == prefix or path.startswith(prefix + "/"):
            return prefix, level
    return None, None


def module_of(path):
    return os.path.splitext(path)[0]


def resolve(include, source_dir):
    """The project file an include names: from the source root, or from include/."""
    for root in ("", "include"):
        candidate = os.path.normpath(os.path.join(root, include))
        if os.path.isfile(os.path.join(source_dir, candidate)):
            return candidate
    return None


def read_graph(source_dir):
    files = {}
    for top in SOURCE_DIRS:
        for dirpath, _, names in os.walk(os.path.join(source_dir, top)):
            for n in names:
                if n.endswith((".h", ".cc")):
                    rel = os.path.relpath(os.path.join(dirpath, n), source_dir)
                    with open(os.path.join(source_dir, rel), encoding="utf-8") as f:
                        text = f.read()
                    files[rel] = {"lines": text.count("\n"), "includes": [r for r in (resolve(i, source_dir) for i in INCLUDE.findall(text)) if r]}
    return files


def cycles(edges):
    """Strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(edges):
        if v not in index:
            visit(v)
    return sorted(out)


def main():
    argv = sys.argv[1:]
    allowed = {argv[i + 1] for i, a in enumerate(argv) if a == "--allow" and i + 1 < len(argv)}
    args = [a for i, a in enumerate(argv) if not a.startswith("--") and (i == 0 or argv[i - 1] != "--allow")]
    source_dir = args[0] if args else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    files = read_graph(source_dir)
    edges, upward = {}, []
    for f, info in sorted(files.items()):
        a = module_of(f)
        la, lev_a = layer_of(f)
        for inc in info["includes"]:
            b = module_of(inc)
            if b != a:
                edges.setdefault(a, set()).add(b)
            lb, lev_b = layer_of(inc)
            sideways = {la, lb} in APART
            if lev_b is not None and lev_a is not None and (lev_b > lev_a or sideways):
                upward.append((f, inc))
    found = cycles(edges)
    sizes = {}
    for f, info in files.items():
        sizes[module_of(f)] = sizes.get(module_of(f), 0) + info["lines"]
    report = {
        "modules": len(sizes),
        "edges": sum(len(v) for v in edges.values()),
        "cycles": found,
        "upward_includes": [f"{a} -> {b}" for a, b in upward],
        "scenario_lines": {m: n for m, n in sorted(sizes.items()) if os.path.basename(m).startswith("scenario_")},
    }
    if "--json" in sys.argv:
        print(json.dumps(report, indent=2))
    else:
        print(f"{report['modules']} modules, {report['edges']} include edges between them")
        print(f"cycles: {len(found)}" + "".join("\n  " + " <-> ".join(c) for c in found))
        print(f"upward includes: {len(upward)}" + "".join(f"\n  {a} -> {b}" for a, b in upward))
        print("scenario modules (lines): " + ", ".join(f"{m} {n}" for m, n in report["scenario_lines"].items()))
    new_cycles = [c for c in found if not allowed.intersection(c)]
    if allowed:
        print(f"cycles not allowed: {len(new_cycles)}")
    return 1 if new_cycles or upward else 0


if __name__ == "__main__":
    sys.exit(main())
