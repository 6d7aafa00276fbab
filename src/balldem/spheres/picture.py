"""Pictures of a sphere model (matplotlib): a projection of the spheres onto a
coordinate plane, coloured by a per-sphere quantity, with the contact-force network
drawn over it (lines between the centres, width ∝ normal force, as the 2-D force-chain
pictures, :mod:`balldem.plot.assembly`), optionally only a slab (a section) of it."""

from __future__ import annotations

import numpy as np

from balldem.errors import InputError

_AXES = {"x": (1, 2), "y": (0, 2), "z": (0, 1)}
_NAMES = "xyz"


def sphere_picture(model, path, *, view="y", colour="speed", section=None, forces=True, dpi=120):
    """Write a PNG of ``model`` seen along ``view`` ("x", "y" or "z"): the spheres as
    discs of their radius coloured by ``colour`` ("speed", "spin", "z", "x", "y" or
    "force": the out-of-balance force's size), the contacts as lines of width ∝ the
    normal force; ``section=(lo, hi)`` keeps only centres with lo ≤ coordinate along
    ``view`` ≤ hi.  Returns the path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection, PatchCollection
    from matplotlib.patches import Circle

    if view not in _AXES:
        raise InputError(argument="view", reason=f"must be 'x', 'y' or 'z', got {view!r}")
    a, b = _AXES[view]
    s = model.spheres
    xyz = np.stack([s["x"], s["y"], s["z"]], axis=1)
    values = {"speed": np.sqrt(s["vx"] ** 2 + s["vy"] ** 2 + s["vz"] ** 2),
              "spin": np.sqrt(s["wx"] ** 2 + s["wy"] ** 2 + s["wz"] ** 2),
              "force": np.sqrt(s["fx"] ** 2 + s["fy"] ** 2 + s["fz"] ** 2),
              "x": s["x"], "y": s["y"], "z": s["z"]}
    if colour not in values:
        raise InputError(argument="colour", reason=f"must be one of {', '.join(values)}, got {colour!r}")
    depth = xyz[:, _NAMES.index(view)]
    keep = np.ones(len(s), bool) if section is None else (depth >= section[0]) & (depth <= section[1])
    fig, ax = plt.subplots(figsize=(6, 6))
    patches = [Circle((xyz[k, a], xyz[k, b]), s["radius"][k]) for k in np.nonzero(keep)[0]]
    pc = PatchCollection(patches, cmap="viridis", alpha=0.6, linewidths=0)
    pc.set_array(values[colour][keep])
    ax.add_collection(pc)
    fig.colorbar(pc, ax=ax, label=colour)
    if forces:
        c = model.contacts
        i = c["sphere1"] - 1
        inside = keep[i] & keep[c["sphere2"] - 1]
        p = xyz[i[inside]]
        q = p + np.stack([c["dx"], c["dy"], c["dz"]], axis=1)[inside]
        fn = c["fn"][inside]
        if fn.size:
            segs = np.stack([p[:, [a, b]], q[:, [a, b]]], axis=1)
            ax.add_collection(LineCollection(segs, linewidths=0.3 + 3.0 * fn / fn.max(), colors="k"))
    lengths = (model.lx, model.ly, model.lz)
    ax.set_xlim(0, lengths[a])
    ax.set_ylim(0, lengths[b])
    ax.set_aspect("equal")
    ax.set_xlabel(_NAMES[a])
    ax.set_ylabel(_NAMES[b])
    ax.set_title(f"{model.n} spheres, cycle {model.cycles}, seen along {view}")
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path
