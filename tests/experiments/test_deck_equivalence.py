"""Deck against script (issue 5, "the equivalent deck"): examples/biaxial_124_discs_8_3.ball
says what balldem.experiments.biaxial() does with its defaults, so both routes give
bit-identical states."""

import re
from pathlib import Path

import numpy as np

from balldem.deck import run_deck
from balldem.experiments.biaxial import BiaxialParameters, BiaxialTest

DECK = Path(__file__).resolve().parents[2] / "examples" / "biaxial_124_discs_8_3.ball"
SHEAR_CYCLES = 3000


def test_deck_and_biaxial_protocol_bit_identical(tmp_path):
    # the protocol of biaxial(), stage by stage, for SHEAR_CYCLES of shearing
    t = BiaxialTest(BiaxialParameters())
    t.build()
    t.consolidate()
    assert t.m.cycles == 2500  # what the deck's consolidation GO assumes
    t.introduce_platens()
    t.set_platen_speed(t.p.platen_velocity)
    t.m.cycle(SHEAR_CYCLES)

    # the deck, its shearing cut to the same number of cycles
    text = DECK.read_text()
    head = text[: text.index("GO\n5000")]
    text = head + f"GO\n{SHEAR_CYCLES} 4000.0 0.0 1 7 124 118\nSTOP\n"
    assert re.search(r"BOT 0.0 0.20343678263145065", text)
    run = run_deck(text, out=tmp_path / "deck", threads=1, progress=False)
    d = run.model

    # the deck's velocity is the repr of biaxial's 0.001 / dt
    assert t.m.walls["vy"][0] == d.walls["vy"][0] == 0.001 / t.m.timestep
    a, b = t.m.state_dict()[0], d.state_dict()[0]
    for key in ("discs_D", "contacts_pfs", "contacts_pfn", "contacts_wall_fs", "contacts_wall_fn", "walls"):
        assert np.array_equal(a[key], b[key]), key
    assert t.m.cycles == d.cycles and t.m.time == d.time


RECORD_SHARED = ("cycle", "time", "axial_strain_pct", "lateral_strain_pct", "volumetric_strain_pct", "sigma_x",
                 "sigma_y", "stress_ratio", "contacts", "kinetic_energy")


def test_deck_and_biaxial_records_identical(tmp_path):
    """The same test by both routes gives the same record columns, bit for bit: both
    call balldem.measure.sample_row (issue 8)."""
    import csv

    from balldem.experiments.biaxial import biaxial

    r = biaxial(BiaxialParameters(max_axial_strain=0.15, record_every=100))
    text = DECK.read_text()
    head = text[: text.index("GO\n5000")]
    cycles = int(r.record["cycle"][-1])
    text = head + f"GO\n{cycles} 4000.0 0.0 1 7 124 118\nSTOP\n"
    run_deck(text, out=tmp_path / "deck", threads=1, progress=False)
    with open(tmp_path / "deck" / "record.csv", newline="") as fh:
        deck = list(csv.DictReader(fh))
    assert len(deck) == cycles // 100 >= 5
    script = {int(row["cycle"]): row for row in r.record}
    for row in deck:
        mine = script[int(row["cycle"])]
        for col in RECORD_SHARED:
            value = float(row[col]) if col not in ("cycle", "contacts") else int(row[col])
            assert value == mine[col], (row["cycle"], col, value, mine[col])
    # and the record's definitions are written beside it
    assert (tmp_path / "deck" / "record.columns.json").is_file()
