"""The chapter-8 report's template (balldem.experiments.report): every test gets
its row, every value is HTML-escaped, the markup is balanced, and the links point at
files that exist.  The test folders are written by hand (no simulation): one
finished, one failed, one not run."""

import json
from dataclasses import replace
from html.parser import HTMLParser

import pytest

from balldem.experiments import chapter8 as c8
from balldem.experiments import report, series

VOID = {"meta", "img", "br", "hr", "link", "input"}


class _Balance(HTMLParser):
    """The open elements left and the closing tags that matched nothing."""

    def __init__(self):
        super().__init__()
        self.stack, self.stray = [], []

    def handle_starttag(self, tag, attrs):
        if tag not in VOID:
            self.stack.append(tag)

    def handle_endtag(self, tag):
        if self.stack and self.stack[-1] == tag:
            self.stack.pop()
        else:
            self.stray.append(tag)


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    by = {t.id: t for t in c8.chapter8_series()}
    done = replace(by["size-18"], title="18 discs <script>alert(1)</script> & co", note="r < 1 <i>")
    failed, missing = by["relax-18"], by["end-smooth"]
    d = series.test_dir(out, done.id)
    d.mkdir(parents=True)
    for name in ("record.csv", "result.npz", "curves.png"):
        (d / name).write_bytes(b"")
    series.write_json(d / series.SUMMARY, {
        "id": done.id, "status": "ok", "key": done.key(), "seconds": 1.25, "cycles": 3000, "rows": 1500,
        "peak_stress_ratio": 2.0351, "peak_strain_pct": 1.46, "max_inertial_number": 2.1e-4,
        "full_record_rows": 0, "shear_bands": {"initiation_strain_pct": 0.5, "path_strain_pct": None},
        "pictures": {"curves": "curves.png"}, "gaps": ["fig 8.10 not drawn: <none>"]})
    series.record_failure(out, failed, "InputError: nrows <b>must</b> be odd", "Traceback ...")
    tests = [done, failed, missing]
    path, verdicts = report.write_report(out, tests, title="Report <for> tests & co", command="balldem <cmd>",
                                         series_info={"wall_s": 1.5, "mode": "in-process", "workers": 1,
                                                      "cpu_count": 2, "finished": "now", "tests": {}})
    text = " ".join(path.read_text(encoding="utf-8").split())  # the template breaks lines freely
    return out, tests, path, text, verdicts


def test_every_test_has_its_row_and_parameters(written):
    out, tests, path, text, _ = written
    for t in tests:
        assert text.count(f"id='test-{t.id}'") == 1, t.id
    assert text.count("<th>discs</th>") == len(tests)  # one parameter table per test
    assert "FAILED: InputError: nrows &lt;b&gt;must&lt;/b&gt; be odd" in text
    assert "<p class='gap'>not run</p>" in text
    assert "1.2 s, 3000 cycles, 1500 rows recorded; peak stress ratio 2.035 at 1.46 %" in text
    assert "first gap at 0.5 %, platen-to-platen band at none" in text
    assert "tests: 3 in this series, 1 finished, 1 failed, 1 not run" in text


def test_values_are_escaped(written):
    *_, text, _ = written
    assert "<script>" not in text and "<cmd>" not in text and "<for>" not in text
    assert "<title>Report &lt;for&gt; tests &amp; co</title>" in text
    assert "<h1>Report &lt;for&gt; tests &amp; co</h1>" in text
    assert "18 discs &lt;script&gt;alert(1)&lt;/script&gt; &amp; co" in text
    assert "Our choice: r &lt; 1 &lt;i&gt;" in text
    assert "size-18: fig 8.10 not drawn: &lt;none&gt;" in text


def test_markup_is_balanced(written):
    *_, text, _ = written
    parser = _Balance()
    parser.feed(text)
    assert parser.stack == [] and parser.stray == []


def test_links_exist_and_observations_have_verdicts(written):
    out, tests, path, text, verdicts = written
    links = report.linked_files(path)
    assert "tests/size-18/curves.png" in links and "tests/relax-18/failed.json" in links
    for link in links:
        assert (out / link).is_file(), link
    assert set(verdicts) == {o.id for o in c8.chapter8_observations()}
    assert all(v.verdict == c8.NOT_MEASURED for v in verdicts.values())  # nothing loadable was run
    shown = json.loads((out / "observations.json").read_text())
    assert shown and all(f"<td>{o}</td>" in text for o in shown)
