"""Memory layout of the three-dimensional sphere state (structure of arrays), the
sibling of :mod:`balldem.kernels.layout`.

Every per-sphere float quantity is one row of a ``(NFIELDS, capacity)`` float64
array, so that a kernel streams each quantity contiguously; the row indices are
module constants that numba folds at compile time.  Integer quantities (type, fixity)
are separate arrays.

Spheres carry no orientation: the contact law of a sphere needs only its spin, and an
orientation (a quaternion) can be added as four more rows when something needs it.
"""

(X, Y, Z, VX, VY, VZ, WX, WY, WZ, FX, FY, FZ, MX, MY, MZ, AFX, AFY, AFZ,
 RADIUS, INV_MASS, INV_INERTIA, X_REF, Y_REF, Z_REF) = range(24)
NFIELDS = 24

# fixity flags: the velocity component (or the whole spin) held at zero
FIX_X = 1
FIX_Y = 2
FIX_Z = 4
FIX_SPIN = 8

# plane walls, shape (NWALL_FIELDS, nwalls): a point on the plane, its unit normal
# (towards the side the spheres are on), its velocity, the force on it (last cycle),
# and the point at the last neighbour build
(W_PX, W_PY, W_PZ, W_NX, W_NY, W_NZ, W_VX, W_VY, W_VZ, W_FX, W_FY, W_FZ,
 W_PX_REF, W_PY_REF, W_PZ_REF) = range(15)
NWALL_FIELDS = 15

# per-pair float records, shape (NPAIR, pairs), a row per quantity as for the spheres
# (measured 25 % faster in the pair kernel than a record per pair): the shear force
# vector on the higher slot (kept in the contact plane) and the elastic normal force
P_FSX, P_FSY, P_FSZ, P_FN = range(4)
NPAIR = 4

# energy accumulators (per thread); E_CELL_WORK: the work −V σ:L Δt the deforming periodic
# cell does on the spheres (:mod:`balldem.spheres.cellkernels`)
E_FRICTION, E_CONTACT_DAMPING, E_GLOBAL_DAMPING, E_WALL_WORK, E_CELL_WORK = range(5)
NENERGY = 5

# image codes of a pair in a periodic box: code = 9(sx+1) + 3(sy+1) + (sz+1), the
# higher slot's image shifted by (sx lx, sy ly, sz lz) in a box periodic in some directions,
# by h·(sx, sy, sz) in the periodic cell (cell matrix h); 13 is no shift
NO_SHIFT = 13

# status codes of the cycle driver (the values of the 2-D engine's)
OK, NEEDS_REBUILD, OVERLAP_TOO_LARGE, NOT_FINITE, TOO_FAST, OUTSIDE = 0, 1, 2, 3, 4, 6
