"""GENERATE GRADING (issue 12, point 4): a grading curve as a table on the lines after
the command, the same discs as the script with balldem.generate.Grading bit for bit
(radii or diameters, in a box and through the images of a periodic cell), and its
refusals naming the file, the line and the row."""

import numpy as np
import pytest

import balldem
from balldem.deck import parse_deck, run_deck
from balldem.errors import DeckError
from balldem.generate import Grading, check_no_overlap, random_placement

MATERIAL = "DENSITY\n1.0 1\nNORMALSTIFFNESS\n1.0E6 1\nSHEARSTIFFNESS\n1.0E6 1\nFRICTION\n0.3 1\n"
TABLE = ((0.25, 0.0), (0.3, 20.0), (0.4, 70.0), (0.5, 100.0))


def deck(values, table=TABLE, periodic=False):
    rows = "".join(f"{s!r} {p!r}\n" for s, p in table)
    return ("START\n16.0 16.0 0 5000 4\nGRADED SAMPLE\n" + ("PERIODIC\n" if periodic else "") + MATERIAL +
            f"GENERATE\nGRADING {values}\n" + rows + "STOP\n")


def script(periodic=False, **kw):
    m = balldem.Model(16.0, 16.0, max_discs=5000, max_walls=4, threads=1, periodic=periodic)
    for k, v in (("density", 1.0), ("normal_stiffness", 1e6), ("shear_stiffness", 1e6), ("friction", 0.3)):
        m.set_type(1, **{k: v})
    return m, random_placement(m, **kw)


def run(text, tmp_path, name="run"):
    return run_deck(text, out=tmp_path / name, threads=1, progress=False, handle_signals=False).model


def same_discs(a, b):
    assert a.n == b.n
    assert a.discs.tobytes() == b.discs.tobytes()
    assert a.timestep == b.timestep


@pytest.mark.parametrize("values, size, table, amount, periodic", [
    ("4 1 0.45 7 1", "radius", TABLE, {"solid_fraction": 0.45}, False),
    ("4 2 150 3 1 1.0 15.0 2.0 14.0 800", "diameter", tuple((2 * s, p) for s, p in TABLE), {"n": 150}, False),
    ("4 1 0.5 11 1", "radius", TABLE, {"solid_fraction": 0.5}, True),
])
def test_generate_grading_is_the_script_bit_for_bit(tmp_path, values, size, table, amount, periodic):
    d = run(deck(values, table, periodic), tmp_path)
    vals = values.split()
    kw = {"seed": int(vals[3]), "type": 1}
    if len(vals) > 5:
        kw["box"] = (float(vals[5]), float(vals[7]), float(vals[6]), float(vals[8]))
        kw["max_tries"] = int(vals[9])
    dist = Grading([s for s, _ in table], [p for _, p in table], size=size, percent=True)
    m, p = script(periodic, distribution=dist, **amount, **kw)
    same_discs(d, m)
    r = d.discs["radius"]
    assert r.min() >= 0.25 and r.max() <= 0.5
    # the sample follows its table: about 70 % of the area in discs below radius 0.4
    below = np.sum(r[r < 0.4] ** 2) / np.sum(r ** 2)
    assert abs(below - 0.70) < 0.08
    if periodic:
        assert p.cell is not None
        assert check_no_overlap(d.discs["x"], d.discs["y"], r, cell=d.cell_matrix)[0] >= 0.0
        assert ((d.discs["x"] - r < 0) | (d.discs["x"] + r > 16.0)).any()  # across the cell's sides


def test_the_table_is_part_of_the_statement():
    st = [s for s in parse_deck(deck("4 1 0.45 7 1")).statements if s.name == "GENERATE"][0]
    assert st.table == list(TABLE) and st.table_line == 14 and st.last_line == 17


@pytest.mark.parametrize("change, message", [
    (lambda t: t.replace("0.4 70.0", "0.4 10.0"), "<deck>:12: GENERATE: GRADING table row 3 (line 16): PASSING must "
                                                  "not decrease down the table (a cumulative curve), got 10.0 after 20.0"),
    (lambda t: t.replace("0.3 20.0", "0.2 20.0"), "<deck>:12: GENERATE: GRADING table row 2 (line 15): SIZE must "
                                                  "increase strictly down the table, got 0.2 after 0.25"),
    (lambda t: t.replace("0.5 100.0", "0.5 90.0"), "<deck>:12: GENERATE: GRADING table (lines 14 to 17): PASSING must "
                                                   "run from 0 at the first row to 100 at the last"),
    (lambda t: t.replace("0.4 70.0", "0.4 170.0"), "<deck>:12: GENERATE: GRADING table row 3 (line 16): PASSING must "
                                                   "be a percentage from 0 to 100, got 170.0"),
    (lambda t: t.replace("0.5 100.0\n", ""), "<deck>:12: GENERATE: GRADING expects 4 rows of SIZE PASSING on the lines "
                                             "after, got 3 (line 17 is the command STOP)"),
    (lambda t: t.replace("0.3 20.0", "0.3 20.0 5"), "<deck>:15: GENERATE: table row 2 must be 2 numbers SIZE PASSING, "
                                                    "got 3 values"),
    (lambda t: t.replace("0.3 20.0", "0.3 twenty"), "<deck>:15: GENERATE: table row 2: PASSING must be a real number, "
                                                    "got 'twenty'"),
    (lambda t: t.replace("GRADING 4 1", "GRADING 4.5 1"), "<deck>:12: GENERATE: GRADING: A (the number of rows of the "
                                                          "table) must be a whole number from 2 to 10000, got 4.5"),
    (lambda t: t.replace("GRADING 4 1", "GRADING 4 3"), "<deck>:12: GENERATE: GRADING: B must be 1 (the table's sizes "
                                                        "are radii) or 2 (diameters), got 3.0"),
])
def test_bad_tables_are_refused_before_anything_runs(change, message):
    with pytest.raises(DeckError) as err:
        parse_deck(change(deck("4 1 0.45 7 1")))
    assert str(err.value).startswith(message), str(err.value)


def test_the_reference_documents_the_table():
    from balldem.deck.reference import render

    text = render()
    assert "GRADING" in text and "SIZE PASSING" in text and "periodic image" in text
