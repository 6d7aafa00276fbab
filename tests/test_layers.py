"""The layers of the package import one way (issue 8, docs/architecture.md):
cli → experiments → {deck, plot, io, measure} → model → kernels, and no import
cycle anywhere in src/ (imports inside functions included)."""

from tests.experiments.test_imports import import_cycles, import_graph

GRAPH = import_graph("balldem")
BASE = {"balldem.errors", "balldem.atomic", "balldem._version"}  # below every layer
#: imports against the layers, each with its reason (and no cycle: test_no_import_cycles_in_src)
ALLOWED = {("balldem.model.model", "balldem.io.vtk"): "Model.write_vtk, the VTK entry point users expect",
           ("balldem.model.model", "balldem.plot.assembly"): "Model._repr_png_, the picture Jupyter shows"}


def _imports(package):
    out = set()
    for module, targets in GRAPH.items():
        if module == package or module.startswith(package + "."):
            out |= {(module, t) for t in targets}
    return out


def _outside(package, allowed):
    return sorted((m, t) for m, t in _imports(package)
                  if not any(t == a or t.startswith(a + ".") for a in allowed) and t not in BASE
                  and (m, t) not in ALLOWED)


def test_the_import_graph_is_read():
    assert "balldem.model.model" in GRAPH and "balldem.kernels.cycle2d" in GRAPH["balldem.model.stepper"]


def test_no_import_cycles_in_src():
    assert import_cycles(GRAPH) == []


def test_kernels_import_only_kernels():
    assert _outside("balldem.kernels", ["balldem.kernels"]) == []


def test_model_imports_only_model_and_kernels():
    assert _outside("balldem.model", ["balldem.model", "balldem.kernels"]) == []


def test_measure_plot_io_import_nothing_above_them():
    for package in ("balldem.measure", "balldem.plot", "balldem.io"):
        assert _outside(package, ["balldem.measure", "balldem.plot", "balldem.io", "balldem.model",
                                  "balldem.kernels"]) == [], package


def test_deck_imports_no_experiments_or_cli():
    # (the generators are a layer over the model, as the measurements are: GENERATE and COMPACT call them)
    assert _outside("balldem.deck", ["balldem.deck", "balldem.measure", "balldem.plot", "balldem.io",
                                     "balldem.model", "balldem.kernels", "balldem.generate"]) == []


def test_theory_stands_alone():
    assert _outside("balldem.theory", ["balldem.theory"]) == []
