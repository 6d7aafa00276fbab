"""The documentation builds with warnings treated as errors: the API reference from
the docstrings (numpydoc, docs/api) and the markdown guides of docs/ (myst-parser).

This is ``make docs`` into a temporary folder, from scratch (about 15 s on two cores).
A docstring that docutils cannot parse (``|x|`` read as a substitution, a list
without its blank line, a module that no longer imports) fails this test with the
build's own warning, which names the module and the line.

``PENDING`` lists, one by one, the warnings of modules being reshaped (issue 8) that
are still to be fixed there; any other warning fails the test, and so does a pending
one that has gone (delete its line).  When ``PENDING`` is empty the build must exit 0.
"""

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ["model", "kernels", "measure", "deck", "io", "plot", "experiments", "theory", "cli", "spheres"]

# (where: the object whose docstring it is, or the file; the message) of each warning
# still to be fixed in a module under reshaping.  Nothing else may warn.
PENDING = set()

WARNING = re.compile(r"^(?P<where>.+?):(?:(?P<line>\d+):)? (?P<level>WARNING|ERROR|SEVERE|CRITICAL): (?P<msg>.*?)"
                     r"(?: \[[\w.]+\])?$")


def warnings_of(stderr):
    """The build's warnings as (where, message): where is the object of a docstring
    (``path:docstring of balldem.x.y``) or the file relative to the repository."""
    found = set()
    for line in stderr.splitlines():
        m = WARNING.match(line)
        if m:
            where = m["where"]
            if ":docstring of " in where:
                where = where.split(":docstring of ", 1)[1]
            else:
                where = where.removeprefix(str(ROOT) + "/")
            found.add((where, m["msg"]))
    return found


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    pytest.importorskip("sphinx", reason="the docs need the test extra: pip install -e '.[test]'")
    out = tmp_path_factory.mktemp("docs")
    cmd = [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html",
           "-d", str(out / ".doctrees"), "-c", str(ROOT / "docs" / "api"), str(ROOT / "docs"), str(out / "html")]
    run = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    log = f"{run.stderr}{run.stdout}"
    assert "Traceback" not in log and "Exception occurred" not in log, log
    found = warnings_of(run.stderr)
    new = sorted(found - PENDING)
    assert not new, "sphinx-build -W: new warnings:\n" + "\n".join(f"{w}: {m}" for w, m in new) + f"\n\n{log}"
    gone = sorted(PENDING - found)
    assert not gone, "fixed, delete from PENDING in tests/test_docs.py:\n" + "\n".join(map(repr, gone))
    if not PENDING:
        assert run.returncode == 0, f"sphinx-build -W failed:\n{log}"
    else:
        assert run.returncode == 1, log  # -W: the pending warnings, and nothing else, fail the build
    return out / "html"


def page(built, name):
    path = built / name
    assert path.is_file(), f"{name} was not built"
    return path.read_text(encoding="utf-8")


def test_model_page_documents_the_engine(built):
    html = page(built, "api/balldem.html")
    for anchor in ("balldem.Model", "balldem.Model.cycle", "balldem.run_deck", "balldem.errors.DeckError"):
        assert f'id="{anchor}"' in html, anchor
    for py in (ROOT / "src" / "balldem").glob("*.py"):  # the modules beside the subpackages
        if not py.stem.startswith("_"):
            assert f'id="module-balldem.{py.stem}"' in html, py.stem


@pytest.mark.parametrize("package", PACKAGES)
def test_every_package_has_its_page(built, package):
    html = page(built, f"api/balldem.{package}.html")
    assert f'id="module-balldem.{package}"' in html
    # every submodule of the package gets its own section on the page
    pkg_dir = ROOT / "src" / "balldem" / package
    for py in pkg_dir.rglob("*.py"):
        parts = py.relative_to(pkg_dir).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        if parts and not any(p.startswith("_") for p in parts):
            name = ".".join(("balldem", package) + parts)
            assert f'id="module-{name}"' in html, name


def test_theory_functions_are_documented(built):
    html = page(built, "api/balldem.theory.html")
    for anchor in ("balldem.theory.classical.strength", "balldem.theory.orthorhombic.strength.strength",
                   "balldem.theory.classical.plane_strain.leussink_wittke_cph_plane_strain"):
        assert f'id="{anchor}"' in html, anchor


def test_guides_are_reachable_from_the_reference(built):
    index = page(built, "api/index.html")
    for guide in ("index", "engine", "performance", "deck/commands", "deck/outputs", "experiments/chapter8",
                  "theory/index", "theory/chapter3", "theory/chapter4"):
        page(built, f"{guide}.html")
        assert re.search(rf'href="\.\./{re.escape(guide)}\.html"', index), guide
