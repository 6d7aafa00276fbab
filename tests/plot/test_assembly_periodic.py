"""Pictures of a periodic model (issue 12, point 1): the cell's outline, the discs'
periodic images (faded) in a margin around the cell, and contact-force and
force-chain lines along the branch vectors, never across the cell.  The artists
are checked, not the pixels."""

import numpy as np
import pytest
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.patches import Polygon

from balldem.errors import InputError
from balldem.measure.force_chains import force_chains
from balldem.plot.assembly import (
    CELL_LABEL, IMAGES_LABEL, assembly_png, draw_assembly, image_shifts, periodic_window, save_assembly_picture,
)
from tests.measure.test_measure_periodic import ROW, SPACING, crossing, periodic_lattice


@pytest.fixture(scope="module")
def model():
    """Three radii over a translated lattice, compressed axially (force chains), then sheared."""
    return periodic_lattice(shift=(0.37 * 10 * SPACING, 0.41 * 12 * ROW), radii=(1.0, 0.996, 1.004), axial=400,
                            shear=300)


def labelled(ax, label):
    return [a for a in ax.get_children() if a.get_label() == label]


def segments(ax, colour):
    from matplotlib.colors import to_rgba

    out = []
    for coll in ax.collections:
        if isinstance(coll, LineCollection) and len(coll.get_segments()) and \
                np.allclose(coll.get_colors()[0][:3], to_rgba(colour)[:3], atol=1e-6):
            out += [np.asarray(s) for s in coll.get_segments()]
    return out


def test_the_cell_and_the_images_are_drawn(model):
    fig = draw_assembly(model, numbers=False)
    ax = fig.axes[0]
    (cell,) = labelled(ax, CELL_LABEL)
    assert isinstance(cell, Polygon) and cell.get_closed()
    h = model.cell_matrix
    assert abs(h[0, 1]) > 0.1
    np.testing.assert_allclose(cell.get_xy()[:4], [[0, 0], h[:, 0], h[:, 0] + h[:, 1], h[:, 1]])
    (ghosts,) = labelled(ax, IMAGES_LABEL)
    assert isinstance(ghosts, PatchCollection) and 0 < ghosts.get_alpha() < 1
    # the default window: the cell's bounding box and two radii around it
    xl, xu, yl, yu = periodic_window(model)
    assert ax.get_xlim() == (xl, xu) and ax.get_ylim() == (yl, yu)
    assert xl < min(0.0, h[0, 1]) - 1.9 and xu > max(h[0, 0], h[0, 0] + h[0, 1]) + 1.9
    d = model.discs
    k, shift = image_shifts(h, d["x"], d["y"], d["radius"], (xl, xu, yl, yu))
    assert len(ghosts.get_paths()) == k.size > 2 * (10 + 12)  # a ring of images around the cell
    # every image shown is a copy h·k of its disc, and reaches into the window
    kk = np.rint(shift @ np.linalg.inv(h).T)
    np.testing.assert_allclose(kk @ h.T, shift, atol=1e-9)
    assert np.all(np.any(kk != 0, axis=1))
    x, y, r = d["x"][k] + shift[:, 0], d["y"][k] + shift[:, 1], d["radius"][k]
    assert np.all((x + r > xl) & (x - r < xu) & (y + r > yl) & (y - r < yu))


def test_no_images_on_request_and_none_for_a_bounded_model(model):
    ax = draw_assembly(model, images=False, numbers=False).axes[0]
    assert labelled(ax, IMAGES_LABEL) == [] and len(labelled(ax, CELL_LABEL)) == 1
    from tests.io.test_vtk import boxed_model

    bounded = boxed_model()
    ax = draw_assembly(bounded, numbers=False).axes[0]
    assert labelled(ax, CELL_LABEL) == [] and labelled(ax, IMAGES_LABEL) == []
    assert ax.get_xlim() == (0.0, bounded.width)
    with pytest.raises(InputError, match="bounded"):
        draw_assembly(bounded, images=True)
    with pytest.raises(InputError, match="image_margin"):
        draw_assembly(model, image_margin=-1.0)
    with pytest.raises(InputError, match="images"):
        draw_assembly(model, images="yes")


def test_a_wider_margin_shows_more_images(model):
    ax1 = draw_assembly(model, numbers=False).axes[0]
    ax2 = draw_assembly(model, numbers=False, image_margin=12.0).axes[0]
    n1, n2 = (len(labelled(a, IMAGES_LABEL)[0].get_paths()) for a in (ax1, ax2))
    assert n2 > n1
    # a window larger than the cell shows whole copies of the assembly
    h = model.cell_matrix
    ax3 = draw_assembly(model, numbers=False, window=(-30.0, 50.0, -30.0, 50.0)).axes[0]
    assert len(labelled(ax3, IMAGES_LABEL)[0].get_paths()) >= 8 * model.n
    assert ax3.get_xlim() == (-30.0, 50.0) and h[0, 0] < 50


def test_contact_forces_and_chains_follow_the_branch_vectors(model):
    c = model.contacts
    cross = crossing(model)
    assert cross.sum() >= 20
    fc = force_chains(model)
    assert len(fc.chains) >= 1
    ax = draw_assembly(model, numbers=False, contact_forces=True, force_chains=fc).axes[0]
    forces = segments(ax, "tab:red")
    assert len(forces) == c.size + cross.sum()  # the contacts across the edge at both of their discs
    lengths = np.array([np.hypot(*(s[1] - s[0])) for s in forces])
    np.testing.assert_allclose(np.sort(lengths), np.sort(np.r_[np.hypot(c["lx"], c["ly"]),
                                                               np.hypot(c["lx"], c["ly"])[cross]]), rtol=1e-12)
    assert lengths.max() < 2.1  # never across the cell
    d = model.discs
    ends = {(round(float(x), 9), round(float(y), 9)) for s in forces for x, y in s}
    for disc in c["disc1"][cross][:5].tolist() + c["disc2"][cross][:5].tolist():
        assert (round(float(d["x"][disc - 1]), 9), round(float(d["y"][disc - 1]), 9)) in ends
    chains = segments(ax, "tab:purple")
    assert len(chains) >= fc.links.shape[0]
    assert max(np.hypot(*(s[1] - s[0])) for s in chains) < 2.1


def test_pictures_render_to_files(model, tmp_path):
    path = save_assembly_picture(model, tmp_path / "cell.png", contact_forces=True, grid=(3, 4))
    assert path.stat().st_size > 1000
    assert assembly_png(model)[:8] == b"\x89PNG\r\n\x1a\n"
    ax = draw_assembly(model, grid=(3, 4), numbers=False).axes[0]
    grid = segments(ax, "tab:green")
    assert len(grid) == 4 + 5
    h = model.cell_matrix
    np.testing.assert_allclose(grid[0], [[0, 0], h[:, 1]], atol=1e-12)  # along the cell vectors
