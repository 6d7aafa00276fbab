"""Pictures of a disc assembly, as BALL's plotting subroutine drew them (thesis
7.3.5, fig 7.5): every disc as a circle with its number inside, the walls, the
working-space grid in another colour, and the cycle number in the title; the
area drawn is a window (BALL's WINDOW), initially the whole working space.
Optionally the contact forces as lines between disc centres, their width
proportional to the normal force (as in thesis fig 8.57).

A periodic model (``Model(..., periodic=True)``) is drawn with its cell: the
cell's parallelogram as a closed outline (label ``"periodic cell"``), the grid
(if asked) along the cell vectors, the discs at their centres (inside the cell
after each neighbour rebuild, a little outside between rebuilds) and, with
``images`` (the default for a periodic model), their periodic copies h·k away,
faded, wherever they show in the window — by default the cell's bounding box
widened by ``image_margin`` (two of the largest radii), so the discs that stick
out of the cell, and the neighbours across each side, are seen.  Contact forces
and force chains follow the branch vector: a contact across the cell's edge is
drawn from disc1 to the image of disc2 that touches it (disc1 + l, l =
``model.contacts["lx"], ["ly"]``) and again from disc2 to the image of disc1
(disc2 − l), so it shows at both of its discs and never across the cell.

Matplotlib's object API with the Agg canvas is used (no pyplot, no display), so
it is safe in scripts, tests and worker processes.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon

from balldem.errors import InputError

FORMATS = ("png", "pdf", "svg")


def grid_shape(width, height, nbox):
    """(nx, ny) of about ``nbox`` square-ish boxes over a width × height space
    (BALL's NBOX grid boxes)."""
    nbox = max(int(nbox or 1), 1)
    nx = max(1, int(round(math.sqrt(nbox * width / height))))
    ny = max(1, int(round(nbox / nx)))
    return nx, ny


#: the label (and gid) of the periodic cell's outline and of the faded disc images
CELL_LABEL = "periodic cell"
IMAGES_LABEL = "periodic images"
#: the default margin drawn around a periodic cell, in largest radii
IMAGE_MARGIN_RADII = 2.0


def _cell_corners(h):
    return np.array([[0.0, 0.0], h[:, 0], h[:, 0] + h[:, 1], h[:, 1]])


def periodic_window(model, margin=None):
    """(xl, xu, yl, yu): the bounding box of a periodic model's cell widened by
    ``margin`` (default :data:`IMAGE_MARGIN_RADII` largest radii)."""
    h = np.array(model.cell.h, float)
    corners = _cell_corners(h)
    if margin is None:
        r = model.discs["radius"]
        margin = IMAGE_MARGIN_RADII * (float(r.max()) if r.size else 0.0)
    lo, hi = corners.min(0) - margin, corners.max(0) + margin
    return float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1])


def image_shifts(h, x, y, r, window):
    """The periodic images of discs (x, y, r) through the cell ``h`` that show in
    ``window`` (xl, xu, yl, yu), the discs themselves left out: (disc index (M,),
    shift (M, 2)), the image of disc ``index`` being at its centre + shift."""
    x, y, r = (np.asarray(v, float).ravel() for v in (x, y, r))
    if x.size == 0:
        return np.zeros(0, np.int64), np.zeros((0, 2))
    xl, xu, yl, yu = window
    inv = np.linalg.inv(h)
    box = np.array([[xl, yl], [xu, yl], [xu, yu], [xl, yu]])
    sb = box @ inv.T  # the window's corners in fractional coordinates
    sd = np.c_[x, y] @ inv.T
    pad = float(r.max()) * np.hypot(inv[:, 0], inv[:, 1]).max() + 1.0
    k1, k2 = (np.arange(int(np.floor(sb[:, c].min() - sd[:, c].max() - pad)),
                        int(np.ceil(sb[:, c].max() - sd[:, c].min() + pad)) + 1) for c in (0, 1))
    a, b = np.meshgrid(k1, k2, indexing="ij")
    k = np.stack([a.ravel(), b.ravel()], 1)
    k = k[np.any(k != 0, axis=1)].astype(float)
    shift = k @ h.T  # (K, 2)
    ix = x[:, None] + shift[None, :, 0]
    iy = y[:, None] + shift[None, :, 1]
    rr = r[:, None]
    show = (ix + rr > xl) & (ix - rr < xu) & (iy + rr > yl) & (iy - rr < yu)
    disc, which = np.nonzero(show)
    return disc, shift[which]


def _link_segments(model, pairs):
    """Segments of links (P, 2) of disc numbers along their branch vectors: in a
    periodic cell the minimum image of the centre difference (the branch vector of
    a contact), drawn from each end (module docstring); else centre to centre."""
    from balldem.measure.particle_stress import minimum_image, model_cell

    d = model.discs
    i, j = pairs[:, 0] - 1, pairs[:, 1] - 1
    a, b = np.c_[d["x"][i], d["y"][i]], np.c_[d["x"][j], d["y"][j]]
    h = model_cell(model)
    if h is None:
        return np.stack([a, b], 1), np.arange(a.shape[0])
    lx, ly = minimum_image(b[:, 0] - a[:, 0], b[:, 1] - a[:, 1], h)
    return _both_ends(a, b, np.c_[lx, ly])


def _both_ends(a, b, l):
    """Segments a → a + l for every pair and, where a + l is not b (across the cell's
    edge), b − l → b as well; (S, 2, 2) and the index of the pair of each."""
    seg = np.stack([a, a + l], 1)
    cross = np.hypot(*(b - a - l).T) > 1e-9 * max(1.0, float(np.abs(l).max()) if l.size else 1.0)
    if cross.any():
        seg = np.concatenate([seg, np.stack([b[cross] - l[cross], b[cross]], 1)])
    return seg, np.r_[np.arange(a.shape[0]), np.flatnonzero(cross)]


def draw_assembly(model, *, window=None, grid=None, title=None, heading=None, numbers=True,
                  contact_forces=False, force_chains=False, ax=None, figsize=(7.0, 7.0), dpi=100,
                  length_unit=None, images=None, image_margin=None):
    """Draw ``model`` as thesis fig 7.5 does and return the :class:`matplotlib.figure.Figure`:
    discs as circles with a radius line marking their rotation, walls, the grid.

    Parameters
    ----------
    window : tuple of float, optional
        (xl, xu, yl, yu), the area drawn; default the working space.
    grid : tuple of int, optional
        (nx, ny) grid boxes drawn over the working space (BALL's NBOX); None for none.
    title : str, optional
        Title text; default "cycle N" (with ``heading`` above it if given).
    heading : str, optional
        A line above the title (BALL's heading).
    numbers : bool
        Write each disc's number inside it (default True).
    contact_forces : bool
        Draw the disc–disc contact normal forces as lines between centres, their
        width proportional to the force (default False).
    force_chains : bool or ForceChains
        Draw the force chains (:mod:`balldem.measure.force_chains`, Peters et al.
        2005) as wide purple lines along their links: True finds them with the
        defaults, or pass the result of ``force_chains(model, ...)`` (default False).
    ax : matplotlib.axes.Axes, optional
        An existing Axes to draw into (its figure is returned).
    figsize, dpi
        Size of a new figure.
    length_unit : str, optional
        The model's length unit for the axis labels ("x [m]"); default "x [length]"
        (balldem's units are whatever the model's inputs used).
    images : bool, optional
        Periodic models: draw the discs' periodic images that show in the window,
        faded (module docstring); default True for a periodic model.  A bounded
        model has none (True is refused).
    image_margin : float, optional
        Periodic models: the default window is the cell's bounding box widened by
        this length (default two of the largest radii).

    In a periodic model the cell is drawn as a closed outline (a
    :class:`matplotlib.patches.Polygon` labelled ``"periodic cell"``), the images
    as a :class:`~matplotlib.collections.PatchCollection` labelled ``"periodic
    images"``.
    """
    periodic = bool(getattr(model, "periodic", False))
    if images is None:
        images = periodic
    elif not isinstance(images, (bool, np.bool_)):
        raise InputError(f"images must be True or False, got {images!r}")
    elif images and not periodic:
        raise InputError("images=True draws the periodic images of a periodic model; this model is bounded "
                         "(make it with Model(..., periodic=True))")
    if image_margin is not None:
        if isinstance(image_margin, bool) or not isinstance(image_margin, (int, float, np.floating, np.integer)) \
                or not math.isfinite(image_margin) or image_margin < 0:
            raise InputError(f"image_margin must be a non-negative length, got {image_margin!r}")
    if ax is None:
        fig = Figure(figsize=figsize, dpi=dpi)
        FigureCanvasAgg(fig)
        ax = fig.add_subplot(1, 1, 1)
    else:
        fig = ax.figure
    W, H = float(model.width), float(model.height)
    full = periodic_window(model, image_margin) if periodic else (0.0, W, 0.0, H)
    xl, xu, yl, yu = window if window is not None else full
    if not (xu > xl and yu > yl):
        xl, xu, yl, yu = full
    ax.set_xlim(xl, xu)
    ax.set_ylim(yl, yu)
    ax.set_aspect("equal")
    unit = length_unit or "length"
    ax.set_xlabel(f"x [{unit}]")
    ax.set_ylabel(f"y [{unit}]")
    h = np.array(model.cell.h, float) if periodic else None
    if grid is not None:
        nx, ny = grid
        if periodic:  # lines of constant fractional coordinate, along the cell vectors
            a1, a2 = h[:, 0], h[:, 1]
            segs = [[tuple(t * a1), tuple(t * a1 + a2)] for t in np.linspace(0.0, 1.0, int(nx) + 1)] + \
                   [[tuple(t * a2), tuple(t * a2 + a1)] for t in np.linspace(0.0, 1.0, int(ny) + 1)]
        else:
            xs = np.linspace(0.0, W, int(nx) + 1)
            ys = np.linspace(0.0, H, int(ny) + 1)
            segs = [[(x, 0.0), (x, H)] for x in xs] + [[(0.0, y), (W, y)] for y in ys]
        ax.add_collection(LineCollection(segs, colors="tab:green", linewidths=0.4, alpha=0.6, zorder=0))
    d = model.discs
    if periodic:
        ax.add_patch(Polygon(_cell_corners(h), closed=True, fill=False, edgecolor="tab:orange", linewidth=1.5,
                             linestyle="--", zorder=5, label=CELL_LABEL, gid=CELL_LABEL))
    if images and d.size:
        k, shift = image_shifts(h, d["x"], d["y"], d["radius"], (xl, xu, yl, yu))
        ghosts = [Circle((float(d["x"][i] + sx), float(d["y"][i] + sy)), float(d["radius"][i]))
                  for i, (sx, sy) in zip(k.tolist(), shift)]
        ax.add_collection(PatchCollection(ghosts, facecolor="0.92", edgecolor="0.55", linewidth=0.6, alpha=0.6,
                                          zorder=1.8, label=IMAGES_LABEL, gid=IMAGES_LABEL))
    if d.size:
        circles = [Circle((float(x), float(y)), float(r)) for x, y, r in zip(d["x"], d["y"], d["radius"])]
        ax.add_collection(PatchCollection(circles, facecolor="none", edgecolor="black", linewidth=0.8, zorder=2))
        # the rotation marker: a radius drawn at the disc's rotation angle (BALL's 'radius vector')
        ends = np.stack([d["x"] + d["radius"] * np.cos(d["rotation"]), d["y"] + d["radius"] * np.sin(d["rotation"])], 1)
        ax.add_collection(LineCollection(
            [[(float(x), float(y)), (float(ex), float(ey))] for x, y, (ex, ey) in zip(d["x"], d["y"], ends)],
            colors="0.6", linewidths=0.5, zorder=2))
        if numbers:
            # character size scaled to the plot (fig 7.5): about 0.8 of a radius in points
            bbox = ax.get_position()
            inches_per_unit = bbox.width * fig.get_figwidth() / (xu - xl)
            size = float(np.clip(0.8 * float(d["radius"].min()) * inches_per_unit * 72.0, 2.0, 12.0))
            inside = (d["x"] >= xl) & (d["x"] <= xu) & (d["y"] >= yl) & (d["y"] <= yu)
            for rec in d[inside]:
                ax.text(float(rec["x"]), float(rec["y"]), str(int(rec["number"])), ha="center", va="center",
                        fontsize=size, zorder=3, clip_on=True)
    if contact_forces:
        c = model.contacts
        if c.size and periodic:  # along the branch vector, from both ends across the edge (module docstring)
            i, j = c["disc1"] - 1, c["disc2"] - 1
            segs, row = _both_ends(np.c_[d["x"][i], d["y"][i]], np.c_[d["x"][j], d["y"][j]], np.c_[c["lx"], c["ly"]])
            fmax = float(np.abs(c["fn"]).max()) or 1.0
            ax.add_collection(LineCollection(segs, colors="tab:red",
                                             linewidths=0.3 + 3.0 * np.abs(c["fn"][row]) / fmax, zorder=1))
        elif c.size:
            pos = {int(n): (float(x), float(y)) for n, x, y in zip(d["number"], d["x"], d["y"])}
            segs = [[pos[int(a)], pos[int(b)]] for a, b in zip(c["disc1"], c["disc2"])]
            fmax = float(np.abs(c["fn"]).max()) or 1.0
            ax.add_collection(LineCollection(segs, colors="tab:red", linewidths=0.3 + 3.0 * np.abs(c["fn"]) / fmax,
                                             zorder=1))
    if force_chains:  # True: Peters et al. (2005) with the defaults; or a ForceChains already found
        from balldem.measure.force_chains import force_chains as find_chains

        fc = find_chains(model) if force_chains is True else force_chains
        if fc.links.size and periodic:
            segs, _ = _link_segments(model, fc.links)
            ax.add_collection(LineCollection(segs, colors="tab:purple", linewidths=4.0, alpha=0.5,
                                             capstyle="round", zorder=1.5))
        elif fc.links.size:
            i, j = fc.links[:, 0] - 1, fc.links[:, 1] - 1
            ax.add_collection(LineCollection(np.stack([np.c_[d["x"][i], d["y"][i]], np.c_[d["x"][j], d["y"][j]]], 1),
                                             colors="tab:purple", linewidths=4.0, alpha=0.5, capstyle="round",
                                             zorder=1.5))
    walls = model.walls
    if walls.size:
        segs = [[(float(w["x1"]), float(w["y1"])), (float(w["x2"]), float(w["y2"]))] for w in walls]
        ax.add_collection(LineCollection(segs, colors="tab:blue", linewidths=2.0, zorder=4))
        for w in walls:
            ax.text(float(w["x2"]), float(w["y2"]), " " + str(w["name"]), color="tab:blue", fontsize=7,
                    ha="left", va="center", clip_on=True, zorder=4)
    if title is None:
        title = f"cycle {model.cycles}"
        if heading:
            import textwrap

            title = "\n".join(textwrap.wrap(str(heading), 60)[:3] + [title])
    ax.set_title(title, fontsize=10)
    return fig


def save_assembly_picture(model, path, *, format=None, **kwargs):
    """Draw ``model`` (see :func:`draw_assembly`) into the file ``path``; ``format``
    (png, pdf, svg) defaults to the file's suffix.  Returns the path."""
    path = Path(path)
    fmt = (format or path.suffix.lstrip(".") or "png").lower()
    if fmt not in FORMATS:
        raise InputError(f"picture format must be one of {', '.join(FORMATS)}, got {fmt!r}")
    fig = draw_assembly(model, **kwargs)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, format=fmt)
    return path


def png_bytes(fig, dpi=80):
    """A figure as PNG bytes (what Jupyter's ``_repr_png_`` returns)."""
    import io

    buf = io.BytesIO()
    FigureCanvasAgg(fig)
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


def assembly_png(model, **kwargs):
    """The assembly picture of ``model`` as PNG bytes (disc numbers only for small
    packings); :meth:`balldem.Model._repr_png_` shows it in a notebook."""
    kwargs.setdefault("numbers", model.n <= 200)
    kwargs.setdefault("figsize", (5.0, 5.0))
    return png_bytes(draw_assembly(model, **kwargs))
