"""Memory layout of the two-dimensional disc state (structure of arrays).

The model keeps every per-disc float quantity in one ``(NFIELDS, capacity)`` float64
array; row ``k`` is a contiguous array over discs, so kernels stream through
memory.  Integer quantities (type, fixity flags) are separate arrays.  The row
indices below are module constants, which numba folds at compile time.

A three-dimensional sibling would add its own layout module (z, three spins) next
to this one; nothing here is imported by code that is dimension-independent.
"""

X, Y, ROT, VX, VY, SPIN, FX, FY, MOMENT, APPLIED_FX, APPLIED_FY, APPLIED_MOMENT, RADIUS, INV_MASS, INV_INERTIA, X_REF, Y_REF = range(17)
# In a periodic cell VX, VY are the fluctuations u about the mean field L·x (the convention the
# user reads, written out at the end of each cycle call); within the cycle the state is the total
# velocity u + L·x, here, which the contact pass reads, so that a pair inside the cell needs no
# mean-field term (kernels.cell2d).  Part of the state (checkpointed).  Unused in a box.
VX_TOTAL, VY_TOTAL = 17, 18
NFIELDS = 19
#: the rows of a version-1 state file (before VX_TOTAL, VY_TOTAL: refilled from VX, VY on loading's first cycle)
NFIELDS_V1 = 17

# Fixity flags (thesis 7.3.2: horizontally/vertically constrained and spin-constrained
# discs; here as plain kinematic fixity, velocity held at zero).
FIX_X = 1
FIX_Y = 2
FIX_SPIN = 4

# Wall float fields, shape (NWALL_FIELDS, nwalls).
W_XC, W_YC, W_ANGLE, W_H1, W_H2, W_VX, W_VY, W_SPIN, W_FX, W_FY, W_MOMENT, W_XC_REF, W_YC_REF, W_ANGLE_REF = range(14)
NWALL_FIELDS = 14

# Energy accumulators (per thread), see measure.energy for their meaning.
E_FRICTION, E_CONTACT_DAMPING, E_GLOBAL_DAMPING, E_WALL_WORK, E_APPLIED_WORK, E_GRAVITY_WORK, E_ROLLING, E_CELL_WORK = range(8)
NENERGY = 8

# Status codes returned by the cycle driver.
OK, NEEDS_REBUILD, OVERLAP_TOO_LARGE, NOT_FINITE, TOO_FAST, BOUNDARY_COLLAPSED, OUTSIDE = 0, 1, 2, 3, 4, 5, 6
