"""The pinned results of issue 8 hold bit for bit (see pinned.py)."""

import numpy as np
import pytest

from tests.regression.pinned import PINS, cases

CASES = cases()


@pytest.mark.parametrize("name", sorted(CASES))
def test_pinned_result_bit_identical(name):
    path = PINS / f"{name}.npz"
    assert path.is_file(), f"missing pin {path}; write it with python -m tests.regression.pinned --write {name}"
    got = CASES[name]()
    with np.load(path) as pinned:
        assert sorted(got) == sorted(pinned.files)
        for key in pinned.files:
            a, b = pinned[key], np.asarray(got[key])
            assert a.shape == b.shape, key
            assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f"), key
