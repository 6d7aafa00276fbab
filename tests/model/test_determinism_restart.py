"""Same input, bit-identical output; checkpoints continue exactly (issue 2 item 7)."""

import numpy as np
import pytest

from balldem import Model, RestartError
from balldem.io.checkpoint import FORMAT_VERSION, read_checkpoint
from tests.model.gas import gas_model


def state_arrays(m):
    return {k: v for k, v in m.state_dict()[0].items()}


def assert_identical(a, b):
    sa, sb = state_arrays(a), state_arrays(b)
    assert sa.keys() == sb.keys()
    for k in sa:
        assert np.array_equal(sa[k], sb[k]), k
    assert a.time == b.time and a.cycles == b.cycles


@pytest.mark.parametrize("threads", [1, 2])
def test_same_input_bit_identical(threads):
    runs = []
    for _ in range(2):
        m = gas_model(n_side=7, walls=True, friction=0.3, threads=threads, radius_ratio=2.0)
        m.set_damping(0.1, 2.0, 0, 0)
        m.set_gravity(0, -3.0)
        m.cycle(3000)
        runs.append(m)
    assert_identical(*runs)


def test_checkpoint_restart_continues_exactly(tmp_path):
    a = gas_model(n_side=7, walls=True, friction=0.3, threads=2, radius_ratio=2.0)
    a.set_gravity(0, -3.0)
    a.alter_wall("TOP", vy=-0.1)
    a.cycle(1500)
    path = tmp_path / "run.restart.npz"
    a.save(path)
    b = Model.load(path)
    a.cycle(2500)
    b.cycle(2500)
    assert_identical(a, b)


def test_checkpoint_version_refused(tmp_path):
    import json

    m = gas_model(n_side=3)
    path = tmp_path / "x.npz"
    m.save(path)
    with np.load(path) as z:
        data = dict(z)
    header = json.loads(bytes(data["header"]).decode())
    header["format_version"] = FORMAT_VERSION + 1
    data["header"] = np.frombuffer(json.dumps(header).encode(), np.uint8)
    np.savez(path, **data)
    with pytest.raises(RestartError, match="format version"):
        read_checkpoint(path)


def test_checkpoint_write_is_atomic(tmp_path, monkeypatch):
    m = gas_model(n_side=3)
    path = tmp_path / "x.npz"
    m.save(path)
    before = path.read_bytes()

    def broken(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(np, "savez", broken)
    m.cycle(10)
    with pytest.raises(OSError):
        m.save(path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["x.npz"]  # no temporary left behind


def test_garbage_file_refused(tmp_path):
    p = tmp_path / "junk.npz"
    p.write_text("not a checkpoint")
    with pytest.raises(RestartError, match="not a readable"):
        Model.load(p)


def test_checkpoint_has_the_mode_of_other_outputs(tmp_path):
    """Model.save's file gets 0666 less the umask, as files opened normally do (issue 9:
    restart.npz was 0600 while other outputs were 0644)."""
    import os

    from tests.model.gas import gas_model

    m = gas_model()
    m.save(tmp_path / "a.npz")
    (tmp_path / "b.txt").write_text("x")
    assert os.stat(tmp_path / "a.npz").st_mode & 0o777 == os.stat(tmp_path / "b.txt").st_mode & 0o777
