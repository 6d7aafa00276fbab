"""Imports inside balldem.experiments run one way (issue 8): no module imports,
directly or through others, a module that imports it back.  Every ``import`` and
``from ... import`` is read from the source (those inside functions included),
and the cycles are the strongly connected components of the import graph
(scipy.sparse.csgraph)."""

import ast
from pathlib import Path

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

import balldem

SRC = Path(balldem.__file__).parent.parent  # the folder holding the balldem package


def _module(path):
    parts = path.relative_to(SRC).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _is_module(name):
    base = SRC.joinpath(*name.split("."))
    return base.with_suffix(".py").is_file() or (base / "__init__.py").is_file()


def import_graph(package="balldem"):
    """{module: {balldem module it imports}} for every module under ``package``."""
    root = SRC.joinpath(*package.split("."))
    graph = {}
    for path in sorted(root.rglob("*.py")):
        name = _module(path)
        is_pkg = path.name == "__init__.py"
        targets = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
            if isinstance(node, ast.Import):
                targets |= {a.name for a in node.names}
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:  # relative: from the package of this module
                    pkg = name.split(".") if is_pkg else name.split(".")[:-1]
                    pkg = pkg[:len(pkg) - node.level + 1]
                    base = ".".join(pkg + ([base] if base else []))
                for a in node.names:
                    full = f"{base}.{a.name}" if base else a.name
                    targets.add(full if _is_module(full) else base)
        graph[name] = {t for t in targets if t.split(".")[0] == "balldem" and t != name}
    return graph


def import_cycles(graph):
    """The groups of two or more modules that import each other (directly or not)."""
    names = sorted(graph)
    index = {n: i for i, n in enumerate(names)}
    rows, cols = [], []
    for n, targets in graph.items():
        for t in targets:
            if t in index:
                rows.append(index[n])
                cols.append(index[t])
    adjacency = csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(len(names), len(names)))
    _, label = connected_components(adjacency, directed=True, connection="strong")
    groups = {}
    for n, k in zip(names, label):
        groups.setdefault(k, []).append(n)
    return sorted(g for g in groups.values() if len(g) > 1)


def test_the_graph_sees_imports_inside_functions():
    graph = import_graph("balldem.experiments")
    assert "balldem.experiments.pictures" in graph["balldem.experiments.series"]  # imported in run_test
    assert "balldem.experiments.series" in graph["balldem.experiments.report"]


def test_cycles_are_found():
    assert import_cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_no_import_cycles_in_experiments():
    assert import_cycles(import_graph("balldem.experiments")) == []


def test_series_and_pictures_do_not_import_the_report():
    graph = import_graph("balldem.experiments")
    for name in ("balldem.experiments.series", "balldem.experiments.pictures"):
        assert "balldem.experiments.report" not in graph[name]
