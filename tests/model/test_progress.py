"""Progress of long runs (issue 11 point 6): a bar when asked or when someone watches,
silence otherwise, and no effect on the run."""

import io
import sys

import numpy as np

from balldem.model.progress import Progress, interactive
from tests.model.gas import gas_model


def test_bar_when_asked():
    out = io.StringIO()
    p = Progress(1000, 50, enabled=True, stream=out)
    for done in (250, 500, 1000):
        p.update(done)
    p.finish()
    text = out.getvalue()
    assert "cycles" in text and "/1000" in text


def test_quiet_where_nobody_watches(monkeypatch):
    monkeypatch.delitem(sys.modules, "ipykernel", raising=False)
    out = io.StringIO()  # not a terminal
    assert not interactive(out)
    p = Progress(1000, 50, stream=out)
    p.update(1000)
    p.finish()
    assert out.getvalue() == "" and p.chunk == 1000


def test_in_a_jupyter_kernel_it_is_on(monkeypatch):
    monkeypatch.setitem(sys.modules, "ipykernel", object())
    assert interactive(io.StringIO())


def test_progress_does_not_change_the_run(capsys):
    a, b = gas_model(), gas_model()
    a.cycle(3000, progress=True)
    b.cycle(3000, progress=False)
    assert "cycles" in capsys.readouterr().err
    np.testing.assert_array_equal(a.discs["x"], b.discs["x"])
