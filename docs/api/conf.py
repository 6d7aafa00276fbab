"""Sphinx configuration of balldem's documentation: the API reference built from the
docstrings (numpydoc style) and the markdown guides of docs/ (through myst-parser).

The source folder is docs/ and this folder holds the configuration::

    sphinx-build -W --keep-going -b html -c docs/api docs out/docs

(``make docs``; ``tests/test_docs.py`` runs the same build with warnings as errors).
"""

import importlib
import pkgutil
import sys
from pathlib import Path

from docutils.parsers.rst import directives
from sphinx.util.docutils import SphinxDirective

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "src"))  # document the working tree, installed or not

import balldem  # noqa: E402

project = "balldem"
author = "balldem contributors"
copyright = "balldem contributors"
version = release = balldem.__version__

root_doc = "api/index"
extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_parser",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build"]

# autodoc: members in source order; the class docstring and __init__'s together
autodoc_default_options = {"members": True, "member-order": "bysource", "show-inheritance": True}
autoclass_content = "class"
autodoc_typehints = "none"  # numpydoc's Parameters sections say the types
# numpydoc: autodoc's :members: already lists the methods, so no second table of them
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False

# myst: the guides link to their own headings (#syntax, #record, ...)
myst_heading_anchors = 3
myst_enable_extensions = ["dollarmath"]

html_theme = "alabaster"
html_title = f"balldem {release}"
html_static_path = []


def public_modules(package, top_level=False):
    """The package and every module under it whose dotted name has no part
    beginning with an underscore, sorted by name; with ``top_level``, only the
    modules directly in the package that are not packages themselves."""
    pkg = importlib.import_module(package)
    if top_level:
        found = [info.name for info in pkgutil.iter_modules(pkg.__path__, package + ".") if not info.ispkg]
    else:
        found = [package] + [info.name for info in pkgutil.walk_packages(pkg.__path__, package + ".")]
    return sorted(name for name in found
                  if not any(part.startswith("_") for part in name[len(package):].split(".")))


class PackageModules(SphinxDirective):
    """``.. package-modules:: balldem.model``: a section with ``automodule`` for each
    public module of the package, found by walking it, so that a module added, renamed
    or removed needs no edit of the reference.  ``:exclude-members: module.Name ...``
    leaves out members documented elsewhere (as ``balldem.Model``); ``:top-level:``
    takes only the package's own modules, not its subpackages (for ``balldem``)."""

    required_arguments = 1
    option_spec = {"exclude-members": directives.unchanged, "top-level": directives.flag}

    def run(self):
        package = self.arguments[0]
        excluded = {}
        for dotted in self.options.get("exclude-members", "").split():
            module, _, name = dotted.rpartition(".")
            excluded.setdefault(module, []).append(name)
        lines = []
        for name in public_modules(package, top_level="top-level" in self.options):
            if name != package:
                lines += [f"``{name}``", "-" * (len(name) + 4), ""]
            lines += [f".. automodule:: {name}"]
            if name in excluded:
                lines += [f"   :exclude-members: {', '.join(excluded[name])}"]
            lines += [""]
        return self.parse_text_to_nodes("\n".join(lines), allow_section_headings=True)


def reread_reference(app, env, added, changed, removed):
    """An incremental build (``make docs`` again) reads the reference's pages again
    every time: which modules a package has is found on disk, where Sphinx does not
    look for changes (it does notice an edited docstring)."""
    return [doc for doc in env.found_docs if doc.startswith("api/")]


def setup(app):
    app.add_directive("package-modules", PackageModules)
    app.connect("env-get-outdated", reread_reference)
    return {"parallel_read_safe": True}
