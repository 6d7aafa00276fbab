"""VTK output of a sphere model for ParaView, in the project's style
(:mod:`balldem.io.vtk`: XML PolyData written by VTK's own writer, compressed, with a
``.vtm`` index naming the parts):

spheres
    points = centres, one vertex cell each; point data ``number``, ``type``, ``radius``
    (ParaView's Glyph filter scales spheres by it), the 3-vectors ``velocity``, ``spin``
    and ``force`` (out-of-balance force of the last cycle).
contacts
    sphere–sphere contacts carrying force as lines between the centres (the second
    centre at its nearest image, so a contact across a periodic face is a short line);
    cell data ``sphere1``, ``sphere2``, ``normal_force``, ``shear_force`` (its size),
    ``overlap``, ``sliding`` and the 3-vectors ``normal`` and ``force`` (on sphere2).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from balldem.io.vtk import write_multiblock_index, write_polydata


def write_sphere_vtk(model, path, *, compression="zlib"):
    """Write ``<path>_spheres.vtp``, ``<path>_contacts.vtp`` and the index ``<path>.vtm``;
    returns the index's path."""
    path = Path(path)
    stem = path.with_suffix("") if path.suffix == ".vtm" else path
    s = model.spheres
    centres = np.stack([s["x"], s["y"], s["z"]], axis=1)
    field = {"time": np.array([model.time]), "cycle": np.array([model.cycles]), "TimeValue": np.array([model.time])}
    sph = write_polydata(
        f"{stem}_spheres.vtp", centres, verts=np.arange(len(s)),
        point_data={"number": s["number"], "type": s["type"], "radius": s["radius"],
                    "velocity": np.stack([s["vx"], s["vy"], s["vz"]], axis=1),
                    "spin": np.stack([s["wx"], s["wy"], s["wz"]], axis=1),
                    "force": np.stack([s["fx"], s["fy"], s["fz"]], axis=1)},
        field_data=field, compression=compression)
    c = model.contacts
    i = c["sphere1"] - 1
    a = centres[i]
    b = a + np.stack([c["dx"], c["dy"], c["dz"]], axis=1)
    pts = np.concatenate([a, b]) if len(c) else np.zeros((0, 3))
    k = np.arange(len(c))
    nrm = np.stack([c["nx"], c["ny"], c["nz"]], axis=1)
    fs = np.stack([c["fsx"], c["fsy"], c["fsz"]], axis=1)
    con = write_polydata(
        f"{stem}_contacts.vtp", pts, lines=np.stack([k, k + len(c)], axis=1) if len(c) else np.zeros((0, 2), int),
        cell_data={"sphere1": c["sphere1"], "sphere2": c["sphere2"], "normal_force": c["fn"],
                   "shear_force": np.sqrt((fs ** 2).sum(axis=1)), "overlap": c["overlap"],
                   "sliding": c["sliding"], "normal": nrm, "force": c["fn"][:, None] * nrm + fs},
        field_data=field, compression=compression)
    return write_multiblock_index(f"{stem}.vtm", {"spheres": sph, "contacts": con})
