"""The deck commands of issue 12 (point 8): PERIODIC, CELL, REACH, GENERATE, COMPACT and
FABRIC, each against the Python API it is (bit for bit) and against physics (a held
cell stress reached within its tolerance, the isotropic fabric of a hexagonal lattice),
and their refusals (file, line, what was given, what was expected)."""

import csv
import math
import subprocess
import sys

import numpy as np
import pytest

import balldem
from balldem import measure
from balldem.deck import parse_deck, run_deck
from balldem.errors import DeckError
from balldem.generate import UniformArea, UniformRadius, LogNormal, expand_radii, random_placement

R = 1.0
NC, NR = 6, 6  # a periodic hexagonal lattice of NC x NR discs (NR even)
W, H = 2 * R * NC, math.sqrt(3) * R * NR
MATERIAL = "DENSITY\n1.0 1\nNORMALSTIFFNESS\n1.0E6 1\nSHEARSTIFFNESS\n1.0E6 1\nFRICTION\n0.3 1\n"


def lattice():
    """Centres of the periodic hexagonal lattice: rows √3 R apart, alternate rows shifted by R."""
    x = np.array([(R + 2 * R * i + (R if j % 2 else 0.0)) % W for j in range(NR) for i in range(NC)])
    y = np.array([0.5 * math.sqrt(3) * R + j * math.sqrt(3) * R for j in range(NR) for i in range(NC)])
    return x, y


def lattice_deck(body, periodic=True):
    x, y = lattice()
    creates = "".join(f"CREATE\n{float(a)!r} {float(b)!r} 1\n" for a, b in zip(x, y))
    return (f"START\n{W!r} {H!r} 0 100 0\nLATTICE IN A PERIODIC CELL\n" + ("PERIODIC\n" if periodic else "") +
            f"RADIUS\n{R!r} 1\n" + MATERIAL + creates + body)


def lattice_model():
    m = balldem.Model(W, H, max_discs=100, max_walls=0, threads=1, periodic=True)
    m.set_type(1, radius=R)
    m.set_type(1, density=1.0)
    m.set_type(1, normal_stiffness=1e6)
    m.set_type(1, shear_stiffness=1e6)
    m.set_type(1, friction=0.3)
    for a, b in zip(*lattice()):
        m.create_disc(a, b, 1)
    return m


def reach(m, nmax, ncheck=100):
    """REACH NMAX NCHECK in Python."""
    done = 0
    while not m.cell_reached and done < nmax:
        k = min(ncheck, nmax - done)
        m.cycle(k)
        done += k
    return done


def same_state(a, b):
    sa, sb = a.state_dict()[0], b.state_dict()[0]
    assert sa.keys() == sb.keys()
    for key in sa:
        assert np.array_equal(sa[key], sb[key]), key
    assert a.cycles == b.cycles and a.time == b.time


def rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def run(text, tmp_path, name="run"):
    return run_deck(text, out=tmp_path / name, threads=1, progress=False, handle_signals=False)


# ----------------------------------------------------------------------------- PERIODIC, CELL, REACH

CONSOLIDATE = "CELL\nSTRESS 4000.0 STRESS 4000.0\nREACH\n20000 50\n"
COMPRESS = "CELL\nSTRESS 4000.0 RATE 1.0E-2 RATE 0.0 0.4 1.0E-3 50\nCYCLE\n300\n"


def test_periodic_cell_deck_is_the_script_bit_for_bit(tmp_path):
    d = run(lattice_deck(CONSOLIDATE + COMPRESS + "STOP\n"), tmp_path)
    m = lattice_model()
    m.set_cell_control(stress={"xx": 4000.0, "yy": 4000.0})
    reach(m, 20000, 50)
    m.set_cell_control(stress={"xx": 4000.0}, strain_rate={"yy": 1e-2, "xy": 0.0}, gain=0.4, tolerance=1e-3,
                       window=50)
    m.cycle(300)
    assert d.model.periodic
    same_state(d.model, m)
    assert np.array_equal(d.model.cell_matrix, m.cell_matrix)


def test_cell_consolidation_reaches_its_target_within_the_tolerance(tmp_path):
    d = run(lattice_deck(CONSOLIDATE + "STOP\n"), tmp_path)
    m = d.model
    assert m.cell_reached
    s = measure.stress_tensor(m)  # over the cell
    assert abs(s[0, 0] - 4000.0) <= 1e-3 * 4000.0 and abs(s[1, 1] - 4000.0) <= 1e-3 * 4000.0
    row = rows(tmp_path / "run" / "cell.csv")[-1]
    assert row["source"] == "REACH" and row["reached"] == "1"
    assert float(row["sigma_xx"]) == s[0, 0] and float(row["sigma_yy"]) == s[1, 1]
    e = m.cell_strain()
    assert float(row["volumetric_strain_pct"]) == 100.0 * e["volumetric"] > 0  # the cell shrank to carry it
    assert float(row["h11"]) * float(row["h22"]) == pytest.approx(W * H * (1 - e["volumetric"]), rel=1e-12)
    log = (tmp_path / "run" / "log.txt").read_text()
    assert "the cell's held stresses reached their targets after" in log


def test_constant_lateral_stress_compression_raises_the_stress_ratio(tmp_path):
    d = run(lattice_deck(CONSOLIDATE + COMPRESS + "RECORD\n100\nCYCLE\n300\nSTOP\n"), tmp_path)
    rec = rows(tmp_path / "run" / "cell.csv")
    assert [r["source"] for r in rec][-4:] == ["RECORD", "RECORD", "RECORD", "CYCLE"]
    last = rec[-1]
    assert float(last["strain_yy_pct"]) > float(rec[1]["strain_yy_pct"])  # compressed along y
    assert float(last["stress_ratio"]) > 1.05  # σyy/σxx grows under axial compression
    assert abs(float(last["sigma_xx"]) - 4000.0) < 0.05 * 4000.0  # the lateral stress held
    assert d.model.cycles == int(last["cycle"])


def test_reach_runs_nothing_when_reached_and_reports_a_miss(tmp_path):
    text = lattice_deck("REACH\n1000\n" + CONSOLIDATE + "REACH\n1000\nCELL\nSTRESS 8000.0 STRESS 8000.0\nREACH\n30 10\nSTOP\n")
    d = run(text, tmp_path)
    log = (tmp_path / "run" / "log.txt").read_text()
    assert "the cell holds no stress (every component of CELL is a strain rate, or there was no CELL)" in log
    assert "reached their targets after 0 cycles" in log
    assert "did NOT reach their targets after 30 cycles" in log and "(at most NMAX = 30 cycles)" in log
    assert not d.model.cell_reached


def test_periodic_deck_restarts_exactly(tmp_path):
    body = CONSOLIDATE + "CELL\nSTRESS 4000.0 RATE 1.0E-2\nCYCLE\n200\n"
    whole = run(lattice_deck(body + "CYCLE\n200\nSTOP\n"), tmp_path, "whole").model
    run(lattice_deck(body + "STOP\n"), tmp_path, "part")
    cont = run_deck("RESTART\nCYCLE\n200\nSTOP\n", out=tmp_path / "part", threads=1, progress=False,
                    handle_signals=False).model
    assert cont.periodic
    same_state(whole, cont)
    assert [r["source"] for r in rows(tmp_path / "part" / "cell.csv")] == ["REACH", "CYCLE", "CYCLE"]


# ----------------------------------------------------------------------------- FABRIC

def test_fabric_of_a_hexagonal_lattice_is_isotropic(tmp_path):
    run(lattice_deck(CONSOLIDATE + "FABRIC\nSTOP\n"), tmp_path)
    (row,) = rows(tmp_path / "run" / "fabric.csv")
    assert int(row["contacts"]) == 3 * NC * NR  # three contacts a disc, each counted once
    assert float(row["coordination"]) == 6.0 and float(row["mechanical_coordination"]) == 6.0
    assert int(row["rattlers"]) == 0 and float(row["sliding_fraction"]) == 0.0
    assert float(row["phi_xx"]) == pytest.approx(0.5, abs=1e-14)
    assert float(row["phi_yy"]) == pytest.approx(0.5, abs=1e-14)
    assert abs(float(row["phi_xy"])) < 1e-14
    assert abs(float(row["anisotropy"])) < 1e-12 and abs(float(row["weighted_anisotropy"])) < 1e-12
    assert abs(float(row["a_n"])) < 1e-9 and abs(float(row["stress_ratio_estimate"])) < 1e-9
    log = (tmp_path / "run" / "log.txt").read_text()
    assert "fabric at cycle" in log and "108 disc-disc contacts carrying force, coordination 6" in log


def test_rose_pictures(tmp_path):
    run(lattice_deck(CONSOLIDATE + "ROSE\n1\nROSE\nSVG 1 0\nSTOP\n"), tmp_path)
    plots = sorted(p.name for p in (tmp_path / "run" / "plots").iterdir())
    cycle = rows(tmp_path / "run" / "cell.csv")[-1]["cycle"]
    assert plots == [f"rose-0001-c{int(cycle):07d}.png", f"rose-0002-c{int(cycle):07d}.svg"]
    assert (tmp_path / "run" / "plots" / plots[0]).read_bytes()[:4] == b"\x89PNG"
    assert "rose diagram plots/rose-0002" in (tmp_path / "run" / "log.txt").read_text()


def test_fabric_row_is_the_measure_functions(tmp_path):
    d = run(lattice_deck(CONSOLIDATE + COMPRESS + "FABRIC\nFABRIC 1\nSTOP\n"), tmp_path)
    m = d.model
    ms = measure.fabric.microstructure(m)
    fw = measure.fabric_tensor(m, weighted=True)
    a, b = rows(tmp_path / "run" / "fabric.csv")
    assert (a["walls"], b["walls"]) == ("0", "1")
    assert float(a["anisotropy"]) == ms.fabric.anisotropy and float(a["weighted_anisotropy"]) == fw.anisotropy
    assert float(a["mechanical_coordination"]) == ms.mechanical_coordination
    assert float(a["a_t"]) == ms.forces.a_t and int(a["force_chains"]) == ms.force_chains
    assert ms.fabric.anisotropy > 1e-6  # compressed: the normals turn toward y


# ----------------------------------------------------------------------------- GENERATE, COMPACT

GEN_HEAD = "START\n16.0 16.0 0 5000 4\nPOLYDISPERSE BOX\n" + MATERIAL


@pytest.mark.parametrize("words,dist,amount", [
    ("AREA 0.25 0.5 0.45 7 1", UniformArea(0.25, 0.5), {"solid_fraction": 0.45}),
    ("UNIFORM 0.3 0.6 90 3 1 2.0 14.0 1.0 15.0 500", UniformRadius(0.3, 0.6), {"n": 90}),
    ("LOGNORMAL 0.4 0.2 120.0 11 1", LogNormal(0.4, 0.2), {"n": 120}),
])
def test_generate_is_random_placement_and_deterministic(tmp_path, words, dist, amount):
    text = GEN_HEAD + "GENERATE\n" + words + "\nSTOP\n"
    d = run(text, tmp_path, "a").model
    again = run(text, tmp_path, "b").model
    assert d.discs.tobytes() == again.discs.tobytes()
    m = balldem.Model(16.0, 16.0, max_discs=5000, max_walls=4, threads=1)
    for k, v in (("density", 1.0), ("normal_stiffness", 1e6), ("shear_stiffness", 1e6), ("friction", 0.3)):
        m.set_type(1, **{k: v})
    vals = words.split()
    kw = {"seed": int(vals[4]), "type": 1}
    if len(vals) > 6:
        kw["box"] = (float(vals[6]), float(vals[8]), float(vals[7]), float(vals[9]))
        kw["max_tries"] = int(vals[10])
    p = random_placement(m, dist, **amount, **kw)
    same_state(d, m)
    assert d.n == p.n and (amount.get("n") is None or d.n == amount["n"])
    assert d.types.get(1).radius == p.r.min()


def test_generate_in_a_box_then_compact_is_expand_radii(tmp_path):
    walls = ("DEFWALL\nBOTT 8.0 0.0 0.0 9.6 9.6 0.0 0.0 0.0 2\nDEFWALL\nRIGH 16.0 8.0 90.0 9.6 9.6 0.0 0.0 0.0 2\n"
             "DEFWALL\nTOP 8.0 16.0 0.0 9.6 9.6 0.0 0.0 0.0 2\nDEFWALL\nLEFT 0.0 8.0 90.0 9.6 9.6 0.0 0.0 0.0 2\n")
    mat2 = "NORMALSTIFFNESS\n1.0E6 2\nSHEARSTIFFNESS\n1.0E6 2\nFRICTION\n0.0 2\nFRACTION\n0.2\n"
    text = GEN_HEAD + mat2 + "GENERATE\nAREA 0.25 0.5 0.45 7 1\n" + walls + "COMPACT\nFRACTION 0.78 0.1 50\nSTOP\n"
    d = run(text, tmp_path).model
    m = balldem.Model(16.0, 16.0, max_discs=5000, max_walls=4, threads=1)
    for k, v in (("density", 1.0), ("normal_stiffness", 1e6), ("shear_stiffness", 1e6), ("friction", 0.3)):
        m.set_type(1, **{k: v})
    for k, v in (("normal_stiffness", 1e6), ("shear_stiffness", 1e6), ("friction", 0.0)):
        m.set_type(2, **{k: v})
    m.fraction = 0.2
    random_placement(m, UniformArea(0.25, 0.5), solid_fraction=0.45, seed=7, type=1)
    for name, xc, yc, ang in (("BOTT", 8.0, 0.0, 0.0), ("RIGH", 16.0, 8.0, 90.0), ("TOP", 8.0, 16.0, 0.0),
                              ("LEFT", 0.0, 8.0, 90.0)):
        m.define_wall(name, xc, yc, ang, 9.6, 9.6, 0.0, 0.0, 0.0, 2)
    res = expand_radii(m, target_solid_fraction=0.78, compaction_friction=0.1, relax_cycles=50)
    same_state(d, m)
    assert res.reached and abs(res.solid_fraction - 0.78) <= 1e-4
    assert d.types.get(1).friction == 0.3  # restored
    log = (tmp_path / "run" / "log.txt").read_text()
    assert "solid fraction 0.78 reached (target 0.78)" in log


def test_compact_in_a_periodic_cell_to_a_stress(tmp_path):
    text = ("START\n12.0 12.0 0 1000 0\nPOLYDISPERSE CELL\nPERIODIC\n" + MATERIAL + "FRACTION\n0.2\n"
            "GENERATE\nAREA 0.25 0.5 0.5 5 1\nCOMPACT\nSTRESS 500.0 0.0 50\nFABRIC\nSTOP\n")
    d = run(text, tmp_path).model
    p = 0.5 * np.trace(measure.stress_tensor(d))  # over the cell
    assert abs(p - 500.0) <= 0.02 * 500.0
    (row,) = rows(tmp_path / "run" / "fabric.csv")
    assert float(row["coordination"]) > 3.0 and float(row["anisotropy"]) < 0.2


def test_reach_with_servo_walls(tmp_path):
    walls = ("DEFWALL\nBOT 8.0 0.0 0.0 9.6 9.6 0.0 0.0 0.0 2\nDEFWALL\nRIGHT 16.0 8.0 90.0 9.6 9.6 0.0 0.0 0.0 2\n"
             "DEFWALL\nTOP 8.0 16.0 0.0 9.6 9.6 0.0 0.0 0.0 2\nDEFWALL\nLEFT 0.0 8.0 90.0 9.6 9.6 0.0 0.0 0.0 2\n")
    mat2 = "NORMALSTIFFNESS\n1.0E6 2\nSHEARSTIFFNESS\n1.0E6 2\nFRICTION\n0.0 2\nFRACTION\n0.2\n"
    text = (GEN_HEAD + mat2 + "GENERATE\nAREA 0.3 0.6 0.6 7 1\n" + walls +
            "DAMPING\n0.5 0.5 0 1\nSERVO\n1000.0 1000.0\nREACH\n200000 200\nSTOP\n")
    d = run(text, tmp_path).model
    assert d.servo_reached()
    assert all(abs(s - 1000.0) <= 5e-3 * 1000.0 for s in d.servo_stress().values())
    log = (tmp_path / "run" / "log.txt").read_text()
    assert "the servo walls' stresses reached their targets after" in log and "servo walls: LEFT" in log


# ----------------------------------------------------------------------------- refusals

def refused(text):
    with pytest.raises(DeckError) as e:
        parse_deck(text)
    return str(e.value)


PER = "START\n10 10 0 100 4\nheading\nPERIODIC\nRADIUS\n0.5 1\nDENSITY\n1.0 1\n"


@pytest.mark.parametrize("text,message", [
    ("START\n10 10 0 100 4\nheading\nRADIUS\n0.5 1\nPERIODIC\n",
     "<deck>:6: PERIODIC: must follow START directly (the cell is decided before anything is in it); it follows "
     "RADIUS"),
    (PER + "DEFWALL\nA 5 1 0 1 1 0 0 0 1\n", "<deck>:9: DEFWALL: a periodic cell has no walls (PERIODIC)"),
    (PER + "YGRAVITY\n-9.81\n", "<deck>:9: YGRAVITY: a periodic cell has no gravity"),
    (PER + "SERVO\n1000 1000\n", "<deck>:9: SERVO: a periodic cell has no servo-controlled walls"),
    (PER + "HORIZONTALLY CONSTRAINED DISCS\n1 1\n", "<deck>:9: HORIZONTALLY: a periodic cell has no stress-controlled"),
    ("START\n10 10 0 100 4\nheading\nCELL\nSTRESS 100 STRESS 100\n",
     "<deck>:4: CELL: there is no periodic cell to control: CELL needs PERIODIC directly after START"),
    ("START\n10 10 0 100 4\nheading\nREACH\n100\n",
     "<deck>:4: REACH: there is no control with a target to reach: REACH needs CELL"),
    (PER + "CELL\nSTRESS 0 RATE 1E-3\n", "<deck>:9: CELL: every held stress is 0: give SCALE"),
    (PER + "CELL\nSTRESS 100 STRAIN 1E-3\n", "<deck>:10: CELL: CYY must be STRESS or RATE, got 'STRAIN'"),
    (PER + "CELL\nSTRESS 100 STRESS 100 RATE\n", "<deck>:9: CELL: expects CXX XX CYY YY [CXY XY GAIN TOLERANCE "
                                                 "NWINDOW EMAX SCALE], got 5 values (give 4 or 6 or 7"),
    (PER + "CELL\nSTRESS 100 STRESS 100 RATE 0 1.5\n", "<deck>:10: CELL: GAIN must be between 0 and 1"),
    (PER + "GENERATE\nAREA 0.5 0.25 0.5 7 1\n", "<deck>:9: GENERATE: AREA: B (the largest radius) must be greater "
                                                "than A (the smallest), got A = 0.5, B = 0.25"),
    (PER + "GENERATE\nAREA 0.25 0.5 2.5 7 1\n", "<deck>:9: GENERATE: AMOUNT must be a whole number of discs"),
    (PER + "GENERATE\nPOISSON 0.25 0.5 20 7 1\n", "<deck>:10: GENERATE: DIST must be UNIFORM or AREA or LOGNORMAL or GRADING, "
                                                  "got 'POISSON'"),
    (PER + "GENERATE\nAREA 0.25 0.5 200 7 1\n", "<deck>:9: GENERATE: cannot create 200 more disc(s): the limit "
                                                "NBALL = 100"),
    (PER + "GENERATE\nAREA 0.25 0.5 20 7 2\n", "<deck>:9: GENERATE: type 2 is not defined"),
    (PER + "CREATE\n5 5 1\nGENERATE\nAREA 0.25 0.5 20 7 1\n", "<deck>:11: GENERATE: type 1 has discs already"),
    (PER + "GENERATE\nAREA 0.25 0.5 20 7 1 0 12 0 10\n", "<deck>:9: GENERATE: the region 0.0 <= x <= 12.0"),
    (PER + "GENERATE\nAREA 0.25 0.5 20 7 1\nCOMPACT\nFRACTION 1.2\n",
     "<deck>:11: COMPACT: a solid fraction must be below 1, got VALUE = 1.2"),
    (PER + "GENERATE\nAREA 0.25 0.5 20 7 1\nCOMPACT\nSTRESS 100 0 50\n",
     "<deck>:11: COMPACT: type 1 (used by a disc) has no normal_stiffness, shear_stiffness defined"),
    (PER + "FABRIC 2\n", "<deck>:9: FABRIC: IWALL must be 0 or 1, got 2"),
])
def test_refusals_name_file_line_given_and_expected(text, message):
    assert refused(text).startswith(message)


def test_placement_shortfall_stops_the_run_with_a_message(tmp_path):
    text = ("START\n10 10 0 1000 0\nheading\nPERIODIC\n" + MATERIAL + "GENERATE\nUNIFORM 0.5 0.6 0.7 1 1 0 10 0 10 "
            "50\n")
    with pytest.raises(DeckError) as e:
        run(text, tmp_path)
    msg = str(e.value)
    assert msg.startswith("<deck>:13: GENERATE: random placement stopped: disc ")
    assert "found no room in NTRY = 50 tries" in msg and "nothing was created" in msg
    assert "ERROR: <deck>:13: GENERATE" in (tmp_path / "run" / "log.txt").read_text()


def test_discs_too_small_for_the_placement_grid(tmp_path):
    text = "START\n10 10 0 100 0\nheading\nPERIODIC\n" + MATERIAL + "GENERATE\nUNIFORM 1E-9 2E-9 10 1 1\n"
    with pytest.raises(DeckError) as e:
        run(text, tmp_path)
    assert str(e.value).startswith("<deck>:13: GENERATE: the discs (radii 1e-09 to 2e-09) are too small for the "
                                   "region")


def test_cli_refusal_exit_status_and_no_traceback(tmp_path):
    deck = tmp_path / "bad.ball"
    deck.write_text("START\n10 10 0 100 4\nheading\nRADIUS\n0.5 1\nPERIODIC\n")
    proc = subprocess.run([sys.executable, "-m", "balldem", "run", str(deck), "--out", str(tmp_path / "o"), "-q"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert f"{deck}:6: PERIODIC: must follow START directly" in proc.stderr and "Traceback" not in proc.stderr
    assert not (tmp_path / "o").exists()


# ----------------------------------------------------------------------------- examples and docs

EXAMPLES = __import__("pathlib").Path(__file__).resolve().parents[2] / "examples"


def test_outputs_doc_names_the_cell_and_fabric_columns():
    from balldem.deck import outputs

    doc = (EXAMPLES.parent / "docs" / "deck" / "outputs.md").read_text()
    assert "## cell.csv" in doc and "## fabric.csv" in doc
    for col in outputs.CELL_COLUMNS + outputs.FABRIC_COLUMNS:
        assert col in doc, col


def test_generate_servo_box_example_runs(tmp_path):
    d = run((EXAMPLES / "generate_servo_box.ball").read_text(), tmp_path).model
    assert d.servo_reached() and d.n > 400
    assert all(abs(s - 1000.0) <= 5e-3 * 1000.0 for s in d.servo_stress().values())
    (row,) = rows(tmp_path / "run" / "fabric.csv")
    assert row["walls"] == "1" and float(row["anisotropy"]) < 0.1  # isotropic consolidation: nearly isotropic
    assert len(list((tmp_path / "run" / "plots").iterdir())) == 1


def test_periodic_biaxial_example_runs_shortened(tmp_path):
    text = (EXAMPLES / "periodic_biaxial.ball").read_text().replace("CYCLE\n30000\n", "CYCLE\n3000\n")
    d = run(text, tmp_path).model
    assert d.periodic and d.n > 700
    cell = rows(tmp_path / "run" / "cell.csv")
    consolidated = next(r for r in cell if r["source"] == "REACH")
    assert consolidated["reached"] == "1"
    assert abs(float(consolidated["sigma_xx"]) - 1000.0) <= 1.0 and abs(float(consolidated["sigma_yy"]) - 1000.0) <= 1.0
    last = cell[-1]
    f0 = 1 - float(consolidated["strain_yy_pct"]) / 100  # F_yy after the consolidation
    steps = int(last["cycle"]) - int(consolidated["cycle"])
    # ε̇ = −L: each step multiplies h_yy by (1 − ε̇Δt) exactly (h ← h + L·h·Δt, kernels.cell2d.advance_cell), which
    # is exp(−ε̇t) to first order
    assert float(last["strain_yy_pct"]) == pytest.approx(100 * (1 - f0 * (1 - 1e-2 * d.timestep) ** steps), rel=1e-9)
    t = d.time - float(consolidated["time"])
    assert float(last["strain_yy_pct"]) == pytest.approx(100 * (1 - f0 * math.exp(-1e-2 * t)), rel=1e-4)
    assert float(last["stress_ratio"]) > 1.5 and abs(float(last["sigma_xx"]) - 1000.0) < 10.0
    a, b, c = rows(tmp_path / "run" / "fabric.csv")
    assert float(b["anisotropy"]) > float(a["anisotropy"])  # the normals turn toward the loading axis
    assert abs(float(b["direction_deg"])) > 60.0


def test_generate_in_a_deformed_cell_is_random_placement(tmp_path):
    """GENERATE after the cell has been sheared and compressed places through the present
    (slanted) cell's images, as ``random_placement`` does: bit for bit the script."""
    head = ("START\n12.0 12.0 0 1000 0\nPOLYDISPERSE IN A SHEARED CELL\nPERIODIC\n" + MATERIAL
            + MATERIAL.replace(" 1\n", " 2\n") + "FRACTION\n0.2\n")
    text = (head + "GENERATE\nAREA 0.25 0.5 60 5 1\nCELL\nRATE 0.05 RATE 0.02 RATE 0.2\nCYCLE\n400\n"
            "CELL\nRATE 0.0 RATE 0.0 RATE 0.0\nGENERATE\nAREA 0.25 0.5 30 6 2\nSTOP\n")
    d = run(text, tmp_path).model
    m = balldem.Model(12.0, 12.0, max_discs=1000, max_walls=0, threads=1, periodic=True)
    for k, v in (("density", 1.0), ("normal_stiffness", 1e6), ("shear_stiffness", 1e6), ("friction", 0.3)):
        m.set_type(1, **{k: v})
        m.set_type(2, **{k: v})
    m.fraction = 0.2
    random_placement(m, UniformArea(0.25, 0.5), n=60, seed=5, type=1)
    m.set_cell_control(strain_rate={"xx": 0.05, "yy": 0.02, "xy": 0.2})
    m.cycle(400)
    h = m.cell_matrix
    assert abs(h[0, 1]) > 0.01 * h[1, 1] and h[0, 0] < 12.0  # slanted and shortened
    m.set_cell_control(strain_rate={"xx": 0.0, "yy": 0.0, "xy": 0.0})
    p = random_placement(m, UniformArea(0.25, 0.5), n=30, seed=6, type=2)
    assert d.n == m.n == 90 and p.cell is not None
    same_state(d, m)
