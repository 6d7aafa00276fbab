"""The example decks parse and the 18-disc one runs (shortened); the command reference is up to date."""

import csv
from pathlib import Path

import pytest

from balldem.deck import parse_deck, run_deck
from balldem.deck.commands import COMMANDS
from balldem.deck.reference import default_path, render

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted((ROOT / "examples").glob("*.ball"))


def test_there_are_the_two_thesis_examples():
    names = {p.name for p in EXAMPLES}
    assert {"validation_18_discs.ball", "biaxial_124_discs.ball"} <= names


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_examples_parse(path):
    deck = parse_deck(path)
    assert deck.statements[0].name == "START"
    assert deck.statements[-1].name == "STOP"
    if not path.name.startswith(("periodic_", "generate_")):  # those of issue 12 have no platens
        assert "PLATTEN" in [s.name for s in deck.statements]


def shortened(text, go_cycles):
    """The deck with every GO run for ``go_cycles`` cycles only (the rest as it stands)."""
    lines = text.splitlines()
    for k, ln in enumerate(lines):
        if ln.strip().upper() == "GO":
            vals = lines[k + 1].split()
            lines[k + 1] = " ".join([str(go_cycles)] + vals[1:])
    return "\n".join(lines) + "\n"


def test_18_disc_example_runs(tmp_path):
    text = (ROOT / "examples" / "validation_18_discs.ball").read_text()
    short = shortened(text, 10).replace("GO\n10 4000.0 4000.0", "GO\n150 4000.0 4000.0")
    result = run_deck(short, out=tmp_path / "run")
    assert result.status == "stopped" and result.model.n == 18
    with open(tmp_path / "run" / "summary.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 25
    assert float(rows[-1]["axial_strain_pct"]) > 0
    assert sorted(p.suffix for p in (tmp_path / "run" / "plots").iterdir()) == [".png"] * 2  # at PLOT and at the last PLOT
    assert result.model.cycles == 240


def test_command_reference_up_to_date():
    assert default_path().read_text(encoding="utf-8") == render(), \
        "docs/deck/commands.md is out of date: run `python -m balldem.deck.reference`"


def test_reference_has_every_command_with_syntax_section_and_example():
    text = render()
    for c in COMMANDS:
        assert f"\n### {c.name}\n" in text
        assert c.section and c.summary and c.example, c.name


def test_outputs_doc_names_every_column():
    from balldem.deck import outputs

    doc = (ROOT / "docs" / "deck" / "outputs.md").read_text()
    for col in set(outputs.CONTACT_COLUMNS + outputs.HISTORY_COLUMNS + outputs.SUMMARY_COLUMNS):
        assert col in doc, col
