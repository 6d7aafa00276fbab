"""``balldem reproduce chapter4``: the series' results and index.html with its pictures
(issue 13, point 5).  The whole ``--quick`` series on Dask takes about 20 s on 2 idle
cores (40 s on loaded ones): marked slow; a smoke test of three runs in this process
stays in the default suite."""

import json

import pytest

from balldem.cli.main import main
from balldem.experiments import chapter4


def _check(out, names):
    index = (out / "index.html").read_text()
    for name in names:
        assert (out / name).stat().st_size > 1000
        assert name in index
    assert index.count("data:image/png;base64,") == len(names)  # self-contained
    data = json.loads((out / "results.json").read_text())
    assert all(r["status"] == "ok" for r in data["results"])
    probes = [r for r in data["results"] if r["task"]["part"] == "probe"]
    assert probes and all(abs(r["theory"]["difference"]) < 0.01 for r in probes)
    return data


def test_chapter4_smoke_in_process(tmp_path, monkeypatch):
    full = chapter4.tasks(quick=True)
    pick = [t for t in full if chapter4.task_id(t) in
            ("strength-bcc-axisymmetric-mu0.3", "probe-bcc-w30", "softening-bct1.0-axisymmetric-mu0.3",
             "finite-fcc-mu0.3-spins-held")]
    assert len(pick) == 4
    for t in pick:
        t["rate_check"] = False
    monkeypatch.setattr(chapter4, "tasks", lambda quick=False: pick)
    chapter4.run_series(tmp_path, quick=True, local=True, log=lambda *a: None)
    data = _check(tmp_path, ("locus_bcc.png", "flow_bcc.png", "softening.png"))
    st = [r for r in data["results"] if r["task"]["part"] == "strength"][0]
    assert "sliding mechanism" in st["note"]
    assert "1.80" in (tmp_path / "index.html").read_text()  # the bcc peak, 4.25: 1.8077
    fin = [r for r in data["results"] if r["task"]["part"] == "finite"][0]  # Rowe's sample, spins held
    assert fin["theory"] == pytest.approx(2 * 1.3 / 0.7) and abs(fin["difference"]) < 0.005
    assert "A finite sample like Rowe" in (tmp_path / "index.html").read_text()


@pytest.mark.slow
def test_reproduce_chapter4_quick(tmp_path):
    out = tmp_path / "c4"
    assert main(["reproduce", "chapter4", "--quick", "--out", str(out)]) == 0
    _check(out, ("locus_fcc.png", "locus_bcc.png", "flow_fcc.png", "flow_bcc.png", "softening.png"))
