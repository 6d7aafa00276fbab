"""VTK writers compared at 10⁴ and 10⁶ discs (issue 8 point 6; results in docs/performance.md).

Usage::

    .venv/bin/python benchmarks/bench_vtk.py [--sizes 10000 1000000] [--repeat 3] [--only PREFIX ...]
                                             [--json FILE] [--out DIR]

(the table in docs/performance.md: ``--sizes 10000 1000000 --repeat 3``, about 10 minutes of which
LZMA takes half; ``--only a b c "d vtk zlib" e`` picks candidates by the start of their names)

needs ``vtk`` (the reader used for the check, and candidate d); meshio and pyevtk are measured
when installed (``.venv/bin/pip install meshio pyevtk``) and skipped otherwise.

One frame of N discs on a perturbed triangular lattice (two radii) and its ≈3N contacts:

- discs: points (centres, z = 0), one vertex cell each, point data ``number`` (int32),
  ``radius``, ``rotation`` (float64), ``velocity`` and ``displacement`` (float64 3-vectors);
- contacts: the same points, one line cell per contact, cell data ``normal_force`` (float64).

Candidates (each writes the two parts as two files):

a. ``ascii``: the hand-written ASCII .vtp writer of balldem.io.vtk as of commit ba275d2 (copied
   below, so that this benchmark still measures it after the module moved to a library);
b. ``meshio``: ``meshio.write(..., binary=True, compression=...)``, .vtu (it has no .vtp writer);
   zlib (its default) and uncompressed;
c. ``pyevtk``: ``unstructuredGridToVTK``, .vtu, raw appended binary (pyevtk does not compress);
d. ``vtk``: ``vtkXMLPolyDataWriter``, .vtp, appended raw binary, zlib (VTK's default level 5, and
   level 1) / LZ4 / LZMA / no compression;
e. ``balldem``: the module as it is now (``balldem.io.vtk``), for the record.

For each: the best of ``--repeat`` wall-clock write times (and of the process CPU times, steadier
on a shared machine), the bytes on disk, and whether VTK's own XML reader (``vtkXMLPolyDataReader``
/ ``vtkXMLUnstructuredGridReader``, the readers ParaView uses) reads every array back equal to what
was written (counts, points, connectivity, values): ``exact``, ``rtol 1e-11`` or the difference.
The files are written to a temporary folder (or ``--out``) and deleted after each candidate.
"""

from __future__ import annotations

import argparse
import json
import platform
import shutil
import sys
import tempfile
import time
import xml.sax.saxutils as su
from pathlib import Path

import numpy as np


# ---------------------------------------------------------------------- data
def frame(n, seed=1):
    """Discs and contacts of a perturbed triangular packing of about ``n`` discs."""
    rng = np.random.default_rng(seed)
    ncols = int(np.sqrt(n))
    nrows = -(-n // ncols)
    k = np.arange(n)
    row, col = k // ncols, k % ncols
    x = 2.0 * col + (row % 2) + rng.normal(0, 0.01, n)
    y = np.sqrt(3.0) * row + rng.normal(0, 0.01, n)
    pts = np.stack([x, y, np.zeros(n)], 1)
    radius = np.where(rng.random(n) < 0.5, 1.0, 0.95)
    rot = rng.normal(0, 0.05, n)
    vel = np.zeros((n, 3))
    vel[:, :2] = rng.normal(0, 1e-3, (n, 2))
    disp = np.zeros((n, 3))
    disp[:, :2] = rng.normal(0, 0.1, (n, 2))
    # neighbours right, up-right and up-left on the lattice: ≈3 contacts per disc
    right = np.c_[k, k + 1][(col < ncols - 1) & (k + 1 < n)]
    up_a = np.where(row % 2 == 0, k + ncols - 1, k + ncols)  # up-left
    up_b = up_a + 1  # up-right
    ok_a = (up_a < n) & ((row % 2 == 1) | (col > 0)) & (row < nrows - 1)
    ok_b = (up_b < n) & ((row % 2 == 0) | (col < ncols - 1)) & (row < nrows - 1)
    lines = np.concatenate([right, np.c_[k, up_a][ok_a], np.c_[k, up_b][ok_b]]).astype(np.int64)
    fn = rng.exponential(1.0, lines.shape[0])
    return dict(points=pts, number=np.arange(1, n + 1, dtype=np.int32), radius=radius, rotation=rot,
                velocity=vel, displacement=disp, lines=lines, normal_force=fn)


POINT_ARRAYS = ("number", "radius", "rotation", "velocity", "displacement")


# ---------------------------------------------------------------------- (a) hand-written ASCII (ba275d2)
def _fmt(values, kind):
    a = np.asarray(values).ravel()
    if kind == "Float64":
        return " ".join(f"{v:.12g}" for v in a.astype(float).tolist())
    return " ".join(str(int(v)) for v in a.tolist())


def _data_array(name, values, kind, components=1):
    attr = f' Name="{su.escape(name)}"' if name else ""
    comp = f' NumberOfComponents="{components}"' if components != 1 else ""
    return (f'        <DataArray type="{kind}"{attr}{comp} format="ascii">\n'
            f'          {_fmt(values, kind)}\n        </DataArray>\n')


def _polydata(points, *, verts=None, lines=None, point_data=(), cell_data=()):
    points = np.asarray(points, float).reshape(-1, 3)
    nv = 0 if verts is None else len(verts)
    nl = 0 if lines is None else len(lines)
    out = ['<?xml version="1.0"?>\n',
           '<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" header_type="UInt64">\n',
           '  <PolyData>\n',
           f'    <Piece NumberOfPoints="{points.shape[0]}" NumberOfVerts="{nv}" NumberOfLines="{nl}" '
           'NumberOfStrips="0" NumberOfPolys="0">\n']
    out.append("      <PointData>\n")
    out += [_data_array(*d) for d in point_data]
    out.append("      </PointData>\n      <CellData>\n")
    out += [_data_array(*d) for d in cell_data]
    out.append("      </CellData>\n      <Points>\n")
    out.append(_data_array("Points", points, "Float64", 3))
    out.append("      </Points>\n")
    if nv:
        out.append("      <Verts>\n")
        out.append(_data_array("connectivity", np.asarray(verts, np.int64), "Int64"))
        out.append(_data_array("offsets", np.arange(1, nv + 1), "Int64"))
        out.append("      </Verts>\n")
    if nl:
        out.append("      <Lines>\n")
        out.append(_data_array("connectivity", np.asarray(lines, np.int64).ravel(), "Int64"))
        out.append(_data_array("offsets", 2 * np.arange(1, nl + 1), "Int64"))
        out.append("      </Lines>\n")
    out.append("    </Piece>\n  </PolyData>\n</VTKFile>\n")
    return "".join(out)


def write_ascii(f, folder):
    n = len(f["radius"])
    kind = {np.dtype(np.int32): "Int32", np.dtype(float): "Float64"}
    pdata = [(a, f[a], kind[f[a].dtype], 1 if f[a].ndim == 1 else f[a].shape[1]) for a in POINT_ARRAYS]
    discs, contacts = folder / "discs.vtp", folder / "contacts.vtp"
    discs.write_text(_polydata(f["points"], verts=np.arange(n), point_data=pdata))
    contacts.write_text(_polydata(f["points"], lines=f["lines"], point_data=pdata[:1],
                                  cell_data=[("normal_force", f["normal_force"], "Float64", 1)]))
    return [discs, contacts]


# ---------------------------------------------------------------------- (b) meshio
def write_meshio(f, folder, compression):
    import meshio

    n = len(f["radius"])
    discs, contacts = folder / "discs.vtu", folder / "contacts.vtu"
    meshio.write(discs, meshio.Mesh(f["points"], [("vertex", np.arange(n).reshape(-1, 1))],
                                    point_data={a: f[a] for a in POINT_ARRAYS}),
                 binary=True, compression=compression)
    meshio.write(contacts, meshio.Mesh(f["points"], [("line", f["lines"])], point_data={"number": f["number"]},
                                       cell_data={"normal_force": [f["normal_force"]]}),
                 binary=True, compression=compression)
    return [discs, contacts]


# ---------------------------------------------------------------------- (c) pyevtk
def write_pyevtk(f, folder):
    from pyevtk.hl import unstructuredGridToVTK
    from pyevtk.vtk import VtkLine, VtkVertex

    n = len(f["radius"])
    x, y, z = (np.ascontiguousarray(f["points"][:, i]) for i in range(3))

    def vec(a):
        return tuple(np.ascontiguousarray(a[:, i]) for i in range(3))

    pdata = {a: (vec(f[a]) if f[a].ndim == 2 else f[a]) for a in POINT_ARRAYS}
    unstructuredGridToVTK(str(folder / "discs"), x, y, z, connectivity=np.arange(n), offsets=np.arange(1, n + 1),
                          cell_types=np.full(n, VtkVertex.tid, np.uint8), pointData=pdata)
    nl = len(f["lines"])
    unstructuredGridToVTK(str(folder / "contacts"), x, y, z, connectivity=f["lines"].ravel(),
                          offsets=2 * np.arange(1, nl + 1), cell_types=np.full(nl, VtkLine.tid, np.uint8),
                          pointData={"number": f["number"]}, cellData={"normal_force": f["normal_force"]})
    return [folder / "discs.vtu", folder / "contacts.vtu"]


# ---------------------------------------------------------------------- (d) vtk
def write_vtk(f, folder, compressor, level=None):
    import vtk
    from vtk.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray

    def arr(name, a):
        v = numpy_to_vtk(np.ascontiguousarray(a), deep=False)
        v.SetName(name)
        return v

    def cells(conn, per):
        ca = vtk.vtkCellArray()
        offsets = np.arange(0, conn.size + 1, per, dtype=np.int64)
        ca.SetData(numpy_to_vtkIdTypeArray(offsets, deep=True),
                   numpy_to_vtkIdTypeArray(conn.astype(np.int64), deep=True))
        return ca

    n = len(f["radius"])
    pts = vtk.vtkPoints()
    pts.SetData(numpy_to_vtk(f["points"], deep=False))
    written = []
    for name, kind, conn, pd, cd in (("discs", "verts", np.arange(n), POINT_ARRAYS, ()),
                                      ("contacts", "lines", f["lines"].ravel(), ("number",), ("normal_force",))):
        poly = vtk.vtkPolyData()
        poly.SetPoints(pts)
        (poly.SetVerts if kind == "verts" else poly.SetLines)(cells(conn, 1 if kind == "verts" else 2))
        for a in pd:
            poly.GetPointData().AddArray(arr(a, f[a]))
        for a in cd:
            poly.GetCellData().AddArray(arr(a, f[a]))
        w = vtk.vtkXMLPolyDataWriter()
        path = folder / f"{name}.vtp"
        w.SetFileName(str(path))
        w.SetInputData(poly)
        w.SetDataModeToAppended()
        w.EncodeAppendedDataOff()
        w.SetHeaderTypeToUInt64()
        w.SetCompressorType({"zlib": w.ZLIB, "lz4": w.LZ4, "lzma": w.LZMA, None: w.NONE}[compressor])
        if level is not None:
            w.SetCompressionLevel(level)
        if w.Write() != 1:
            raise RuntimeError(f"vtkXMLPolyDataWriter failed on {path}")
        written.append(path)
    return written


# ---------------------------------------------------------------------- (e) the module as it is now
def write_balldem(f, folder):
    from balldem.io import vtk as bv

    n = len(f["radius"])
    discs, contacts = folder / "discs.vtp", folder / "contacts.vtp"
    bv.write_polydata(discs, f["points"], verts=np.arange(n), point_data={a: f[a] for a in POINT_ARRAYS})
    bv.write_polydata(contacts, f["points"], lines=f["lines"], point_data={"number": f["number"]},
                      cell_data={"normal_force": f["normal_force"]})
    return [discs, contacts]


# ---------------------------------------------------------------------- check
def read_back(paths, f):
    """"exact" when VTK's XML readers give back every array written bit for bit,
    "rtol 1e-11" when only to that tolerance (ASCII), else the reason."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    n, nl = len(f["radius"]), len(f["lines"])
    exact = True
    for path in paths:
        reader = vtk.vtkXMLPolyDataReader() if path.suffix == ".vtp" else vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(str(path))
        reader.Update()
        if reader.GetErrorCode() != 0:
            return f"{path.name}: reader error {reader.GetErrorCode()}"
        d = reader.GetOutput()
        if d.GetNumberOfPoints() != n:
            return f"{path.name}: {d.GetNumberOfPoints()} points, wrote {n}"
        got = vtk_to_numpy(d.GetPoints().GetData())
        if not np.allclose(got, f["points"], rtol=1e-11, atol=0):
            return f"{path.name}: points differ"
        exact &= np.array_equal(got, f["points"])
        contacts = "contacts" in path.name
        if d.GetNumberOfCells() != (nl if contacts else n):
            return f"{path.name}: {d.GetNumberOfCells()} cells"
        if contacts:
            if path.suffix == ".vtp":
                conn = vtk_to_numpy(d.GetLines().GetConnectivityArray())
            else:
                conn = vtk_to_numpy(d.GetCells().GetConnectivityArray())
            if not np.array_equal(conn.reshape(-1, 2), f["lines"]):
                return f"{path.name}: connectivity differs"
            got = vtk_to_numpy(d.GetCellData().GetArray("normal_force"))
            if not np.allclose(got, f["normal_force"], rtol=1e-11, atol=0):
                return f"{path.name}: normal_force differs"
            exact &= np.array_equal(got, f["normal_force"])
        else:
            for a in POINT_ARRAYS:
                arr = d.GetPointData().GetArray(a)
                if arr is None:
                    return f"{path.name}: no array {a!r}"
                got = vtk_to_numpy(arr).reshape(f[a].shape)
                if not np.allclose(got, f[a], rtol=1e-11, atol=1e-300):
                    return f"{path.name}: {a} differs"
                exact &= np.array_equal(got, f[a])
    return "exact" if exact else "rtol 1e-11"


# ---------------------------------------------------------------------- run
def candidates():
    out = {"a ascii (hand-written, ba275d2)": write_ascii}
    try:
        import meshio  # noqa: F401
        out["b meshio zlib (.vtu)"] = lambda f, d: write_meshio(f, d, "zlib")
        out["b meshio uncompressed (.vtu)"] = lambda f, d: write_meshio(f, d, None)
    except ImportError:
        print("meshio not installed: skipped", file=sys.stderr)
    try:
        import pyevtk  # noqa: F401
        out["c pyevtk raw (.vtu)"] = write_pyevtk
    except ImportError:
        print("pyevtk not installed: skipped", file=sys.stderr)
    out["d vtk zlib (.vtp)"] = lambda f, d: write_vtk(f, d, "zlib")
    out["d vtk zlib level 1 (.vtp)"] = lambda f, d: write_vtk(f, d, "zlib", 1)
    out["d vtk lz4 (.vtp)"] = lambda f, d: write_vtk(f, d, "lz4")
    out["d vtk lzma (.vtp)"] = lambda f, d: write_vtk(f, d, "lzma")
    out["d vtk uncompressed (.vtp)"] = lambda f, d: write_vtk(f, d, None)
    try:
        from balldem.io import vtk as bv
        if hasattr(bv, "write_polydata"):
            out["e balldem.io.vtk now"] = write_balldem
    except ImportError:
        pass
    return out


def versions():
    v = {"python": platform.python_version(), "numpy": np.__version__, "machine": platform.machine(),
         "cpus": __import__("os").cpu_count()}
    for mod in ("vtk", "meshio", "pyevtk"):
        try:
            m = __import__(mod)
            v[mod] = getattr(m, "__version__", None) or getattr(m.vtkVersion, "GetVTKVersion")()
        except Exception:  # noqa: BLE001
            try:
                from importlib.metadata import version
                v[mod] = version(mod)
            except Exception:  # noqa: BLE001
                v[mod] = None
    return v


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10_000, 1_000_000])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--only", nargs="*", help="candidate name prefixes (e.g. 'd vtk zlib')")
    ap.add_argument("--json", help="write the results to this file")
    ap.add_argument("--out", help="folder for the files (default: a temporary folder)")
    args = ap.parse_args(argv)
    info = versions()
    print(json.dumps(info))
    rows = []
    root = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="bench_vtk_"))
    try:
        for n in args.sizes:
            f = frame(n)
            for name, write in candidates().items():
                if args.only and not any(name.startswith(p) for p in args.only):
                    continue
                best = best_cpu = float("inf")
                for _ in range(args.repeat):
                    folder = root / f"{n}_{name.split()[0]}{name.split()[1]}"
                    shutil.rmtree(folder, ignore_errors=True)
                    folder.mkdir(parents=True)
                    t0, c0 = time.perf_counter(), time.process_time()
                    paths = write(f, folder)
                    best = min(best, time.perf_counter() - t0)
                    best_cpu = min(best_cpu, time.process_time() - c0)
                size = sum(p.stat().st_size for p in paths)
                t0 = time.perf_counter()
                ok = read_back(paths, f)
                t_read = time.perf_counter() - t0
                shutil.rmtree(folder, ignore_errors=True)
                row = dict(discs=n, contacts=len(f["lines"]), writer=name, write_s=best, cpu_s=best_cpu, bytes=size,
                           read_s=t_read, readable=ok)
                rows.append(row)
                print(f"{n:>9} {len(f['lines']):>9}  {name:34s} write {best:8.3f} s (cpu {best_cpu:7.3f} s)  "
                      f"{size / 1e6:9.2f} MB  "
                      f"read {t_read:6.2f} s  read back: {ok}", flush=True)
    finally:
        if not args.out:
            shutil.rmtree(root, ignore_errors=True)
    if args.json:
        Path(args.json).write_text(json.dumps({"versions": info, "rows": rows}, indent=1))


if __name__ == "__main__":
    main()
